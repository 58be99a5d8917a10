#!/usr/bin/env bash
# The recipe's [render] table (src/recipe/render_look.h) as `vdbake recipe --json` prints it:
# the look's default by what a recipe bakes (fire, solid, gas), a table's values over its
# look's defaults, where each value is written, and bad values refused with file:line:col.
#   tests/cli_render_look.sh VDBAKE
set -euo pipefail
vdbake=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
base='[domain]
min = [0, 0, 0]
max = [1, 1, 1]
resolution = 8
[fields.n]
type = "fbm"
'
# look: prints "look density albedo anisotropy emission kelvin" of a recipe's render table.
look() {
  "$vdbake" recipe "$1" --json "${@:2}" | python3 -c '
import json, sys
r = json.load(sys.stdin)["render"]
print(r["look"]["value"], " ".join(str(float(r[k]["value"])) for k in ("density", "albedo", "anisotropy", "emission", "kelvin")))'
}
expect() {
  local what=$1 want=$2 got=$3
  if [[ $got == "$want" ]]; then echo "ok   $what: $got"; else echo "FAIL $what: got '$got', want '$want'"; fail=1; fi
}
printf '%s[grids.density]\nfield = "n"\n' "$base" >"$work/gas.toml"
printf '%s[grids.density]\nfield = "n"\n[grids.color]\nfield = "n"\nramp = [[0, "#000000"], [1, "#ffffff"]]\n' "$base" >"$work/solid.toml"
printf '%s[grids.density]\nfield = "n"\nthreshold = 0.1\n[grids.temperature]\nfield = "n"\nmask = "density"\n' "$base" >"$work/masked.toml"
printf '%s[grids.density]\nfield = "n"\n[grids.flame]\nfield = "n"\n' "$base" >"$work/fire.toml"
expect "density alone is a gas" "gas 10.0 0.9 0.0 0.0 2500.0" "$(look "$work/gas.toml")"
expect "a color grid is a solid" "solid 300.0 0.8 0.0 0.0 2500.0" "$(look "$work/solid.toml")"
expect "a flame grid is fire" "fire 1.0 0.3 0.0 20.0 2500.0" "$(look "$work/fire.toml")"
expect "temperature is fire, mask or not" "fire 1.0 0.3 0.0 20.0 2500.0" "$(look "$work/masked.toml")"
printf '%s[fields.v]\ntype = "fbm"\n[grids.density]\nfield = "n"\nthreshold = 0.1\n[grids.velocity]\nfields = ["v", "v", "v"]\nmask = "density"\n' "$base" >"$work/carved.toml"
expect "a masked grid is a solid (carved)" "solid 300.0 0.8 0.0 0.0 2500.0" "$(look "$work/carved.toml" 2>&1)"
printf '%s[grids.density]\nfield = "n"\n[render]\nlook = "solid"\ndensity = 120\nkelvin = 3000\n' "$base" >"$work/set.toml"
expect "a table's values over its look's defaults" "solid 120.0 0.8 0.0 0.0 3000.0" "$(look "$work/set.toml")"
loc=$("$vdbake" recipe "$work/set.toml" --json | python3 -c 'import json,sys; r=json.load(sys.stdin)["render"]; print(r["density"]["location"], r["albedo"]["location"])')
expect "locations of written values (null: default)" "11:11 None" "$loc"
# Bad input: one line with file:line:col, exit 2.
bad() {
  local what=$1 body=$2 needle=$3
  printf '%s[grids.density]\nfield = "n"\n[render]\n%s\n' "$base" "$body" >"$work/bad.toml"
  set +e
  "$vdbake" recipe "$work/bad.toml" --json >/dev/null 2>"$work/err"
  local rc=$?
  set -e
  if [[ $rc -eq 2 ]] && grep -q "bad.toml:10:" "$work/err" && grep -q "$needle" "$work/err" && [[ $(wc -l <"$work/err") -eq 1 ]]; then
    echo "ok   $what: $(cat "$work/err")"
  else
    echo "FAIL $what: exit $rc: $(cat "$work/err")"; fail=1
  fi
}
bad "an unknown look" 'look = "smoky"' "smoky"
bad "a negative density" 'density = -1' "render.density"
bad "albedo above 1" 'albedo = 2' "render.albedo"
bad "a misspelt key" 'densty = 3' "density"
exit $fail
