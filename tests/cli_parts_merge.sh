#!/usr/bin/env bash
# Farm parts end to end: for several recipes and every lever (culling and tiles, --no-cull,
# supersampling 2^3 and 3^3, band limits, seamless loops, half), the parts of a partition merge
# into a file identical, tile for tile, to the single bake, with its bake key (so `bake` finds
# it up to date); and merge refuses every bad set of parts with one message and exit 2.
set -euo pipefail
source "$(dirname "$0")/cli_checks.sh" "$@"  # $vdbake, $recipes, scratch $t, fail, refuse

# case NAME RECIPE PARTS ARGS...: single bake, parts, merge, compare.
case_() {
  local name="$1" recipe="$2" n="$3"; shift 3
  local d="$t/$name"
  "$vdbake" bake "$recipe" -o "$d/single" "$@" >"$d.log" 2>&1 || { fail "$name: single bake"; cat "$d.log"; return; }
  for i in $(seq 1 "$n"); do
    "$vdbake" bake "$recipe" -o "$d/parts" --parts "$n" --part "$i" "$@" >>"$d.log" 2>&1 || { fail "$name: part $i"; cat "$d.log"; return; }
  done
  for single in "$d"/single/*.vdb; do
    local file frame=""
    file="$(basename "$single")"
    [[ "$file" =~ _([0-9]+)\.vdb$ ]] && frame="--frame ${BASH_REMATCH[1]}"
    # shellcheck disable=SC2086
    "$vdbake" merge --dir "$d/parts" $frame >>"$d.log" 2>&1 || { fail "$name: merge $file"; cat "$d.log"; return; }
    "$vdbake" compare "$single" "$d/parts/$file" >>"$d.log" || { fail "$name: $file"; tail -n 1 "$d.log"; return; }
  done
  # The merged frames carry the single bake's key: baking into the parts' directory does nothing.
  # It must succeed and say "is up to date" for every frame and nothing else (a bake that fails,
  # or prints nothing, is no pass).
  local again frames up_to_date status=0
  again="$("$vdbake" bake "$recipe" -o "$d/parts" "$@" 2>&1)" || status=$?
  frames=$(find "$d/single" -name '*.vdb' | wc -l)
  up_to_date=$(grep -c "is up to date" <<<"$again" || true)
  if [[ $status -ne 0 || $up_to_date -ne $frames ]] || grep -vq "is up to date" <<<"$again"; then
    fail "$name: bake does not find the $frames merged frames up to date (exit $status): $again"; return
  fi
  echo "ok   $name ($n parts)"
}

small=(--set domain.voxel_size=0.04)
case_ flame_loop "$recipes/flame.toml" 4 --frames 1-2
case_ flame_final "$recipes/flame.toml" 4 --frames 3 --quality final
case_ clouds_tiles "$recipes/clouds.toml" 8 "${small[@]}"
case_ clouds_dense "$recipes/clouds.toml" 3 "${small[@]}" --no-cull
# 3^3 supersampling (no tiles: its averages need not reproduce a constant) from a [quality] table.
mkdir -p "$t/recipes" && { cat "$recipes/clouds.toml"; printf '\n[quality]\nsupersample = 3\n'; } >"$t/recipes/clouds3.toml"
case_ clouds_ss3 "$t/recipes/clouds3.toml" 4 "${small[@]}"
case_ marble_half "$recipes/marble.toml" 6 "${small[@]}" --half --quality draft
case_ cells "$recipes/cells.toml" 5 "${small[@]}"
case_ curl "$recipes/curl.toml" 4 "${small[@]}"
case_ bust "$recipes/marble_bust.toml" 4

# --- refusals: one line on stderr, exit 2, nothing written ---
p="$t/refuse"
mkdir -p "$p"
f="$recipes/flame.toml"
for i in 1 2 3 4; do "$vdbake" bake "$f" -o "$p" --frames 1 --parts 4 --part "$i" >/dev/null; done
parts=("$p"/flame.part0{1,2,3,4}of04_0001.vdb)
refuse "a missing part" "part 3 of 4 is missing" "$vdbake" merge "${parts[0]}" "${parts[1]}" "${parts[3]}" -o "$p/m.vdb"
refuse "a duplicated part" "is given twice" "$vdbake" merge "${parts[@]}" "${parts[1]}" -o "$p/m.vdb"
"$vdbake" bake "$f" -o "$p/other" --frames 1 --parts 4 --part 2 --set fields.fire.rim=0.06 >/dev/null
refuse "other overrides" "overrides" "$vdbake" merge "${parts[0]}" "$p/other/flame.part02of04_0001.vdb" "${parts[2]}" "${parts[3]}" -o "$p/m.vdb"
"$vdbake" bake "$f" -o "$p/final" --frames 1 --parts 4 --part 2 --quality final >/dev/null
refuse "another quality" "quality" "$vdbake" merge "${parts[0]}" "$p/final/flame.part02of04_0001.vdb" "${parts[2]}" "${parts[3]}" -o "$p/m.vdb"
sed 's/rim = 0.05/rim = 0.07/' "$f" >"$p/flame.toml"
"$vdbake" bake "$p/flame.toml" -o "$p/edited" --frames 1 --parts 4 --part 2 >/dev/null
refuse "another recipe hash" "recipe hash" "$vdbake" merge "${parts[0]}" "$p/edited/flame.part02of04_0001.vdb" "${parts[2]}" "${parts[3]}" -o "$p/m.vdb"
"$vdbake" bake "$f" -o "$p/two" --frames 1 --parts 2 --part 2 >/dev/null
refuse "another partition" "differs" "$vdbake" merge "${parts[0]}" "$p/two/flame.part02of02_0001.vdb" "${parts[2]}" "${parts[3]}" -o "$p/m.vdb"
"$vdbake" bake "$f" -o "$p/f2" --frames 2 --parts 4 --part 2 >/dev/null
refuse "another frame" "frame" "$vdbake" merge "${parts[0]}" "$p/f2/flame.part02of04_0002.vdb" "${parts[2]}" "${parts[3]}" -o "$p/m.vdb"
"$vdbake" bake "$f" -o "$p/whole" --frames 1 >/dev/null
refuse "a foreign file" "not a vdbake farm part" "$vdbake" merge "${parts[0]}" "$p/whole/flame_0001.vdb" "${parts[2]}" "${parts[3]}" -o "$p/m.vdb"
# Another program version: the part's vdbake:version string rewritten in place (same length).
python3 - "${parts[1]}" "$p/version.vdb" <<'PY'
import struct, sys
data = bytearray(open(sys.argv[1], "rb").read())
at = data.index(b"vdbake:version") + len(b"vdbake:version")
(type_len,) = struct.unpack_from("<i", data, at)
at += 4 + type_len
(value_len,) = struct.unpack_from("<i", data, at)
at += 4
data[at:at + value_len] = b"9" * value_len
open(sys.argv[2], "wb").write(data)
PY
refuse "another program version" "program version" "$vdbake" merge "${parts[0]}" "$p/version.vdb" "${parts[2]}" "${parts[3]}" -o "$p/m.vdb"
size=$(stat -c %s "${parts[1]}")
head -c $((size * 2 / 3)) "${parts[1]}" >"$p/truncated.vdb"
refuse "a truncated part" "truncated" "$vdbake" merge "${parts[0]}" "$p/truncated.vdb" "${parts[2]}" "${parts[3]}" -o "$p/m.vdb"
refuse "--parts with --region" "--region" "$vdbake" bake "$f" -o "$p/x" --parts 4 --part 1 --region 0,0,0,1,1,1
refuse "--part beyond --parts" "numbered 1 to 4" "$vdbake" bake "$f" -o "$p/x" --parts 4 --part 5
refuse "more parts than leaves" "cannot be split" "$vdbake" bake "$f" -o "$p/x" --parts 1000 --part 1
[[ -e "$p/m.vdb" ]] && fail "a refused merge left $p/m.vdb"

# --remove-parts deletes the parts once the merged file is written; previews come from the merge.
"$vdbake" merge --dir "$p" --frame 1 --remove-parts >/dev/null || fail "merge --remove-parts"
ls "$p"/flame.part*of04_0001.vdb >/dev/null 2>&1 && fail "--remove-parts left parts"
ls "$p"/flame_0001_slice*.png >/dev/null 2>&1 || fail "merge wrote no previews"
"$vdbake" compare "$p/flame_0001.vdb" "$p/whole/flame_0001.vdb" >/dev/null || fail "merged frame 1 differs from the single bake"
exit $failed
