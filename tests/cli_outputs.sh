#!/usr/bin/env bash
# NanoVDB and USD outputs end to end, read back by their real readers: `convert --nanovdb` (every
# codec) checked by nanovdb_validate and nanovdb_print, `convert --usd` opened by usd-core (Usd,
# UsdVol: prims, fields, extent, time samples, units), for a still, a half bake and a looping
# sequence; and every bad input (unknown codec, a grid type NanoVDB cannot hold, a missing frame,
# fpN without an error budget, an unknown codec on bake or farm, bad [output] units) refused with one line, exit 2, nothing written.
# The values themselves are compared with the .vdb's in outputs_tests (nanovdb_writer_test.cpp).
set -euo pipefail
source "$(dirname "$0")/cli_checks.sh" "$@"  # $vdbake, $recipes, scratch $t, fail, refuse
source "$(dirname "$0")/usd_env.sh"
here="$(cd "$(dirname "$0")" && pwd)"
for tool in nanovdb_validate nanovdb_print; do
  command -v "$tool" >/dev/null || { echo "FAIL $tool missing: scripts/deps test installs libnanovdb-tools"; exit 1; }
done
ensure_usd cli_outputs

small=(--set domain.voxel_size=0.05)
"$vdbake" bake "$recipes/marble.toml" -o "$t/marble" "${small[@]}" --no-previews >"$t/bake.log" 2>&1
"$vdbake" bake "$recipes/marble.toml" -o "$t/half" "${small[@]}" --no-previews --half >>"$t/bake.log" 2>&1
"$vdbake" bake "$recipes/flame.toml" -o "$t/flame" "${small[@]}" --no-previews --frames 1-3 >>"$t/bake.log" 2>&1

# nvdb_check NAME FILE GRID:TYPE...: nanovdb_validate passes and nanovdb_print lists each grid
# with its NanoVDB type (Float, Float16, Float8, Float4, FloatN, Vec3f).
nvdb_check() {
  local name=$1 file=$2; shift 2
  local out
  if ! out="$(nanovdb_validate "$file" 2>&1)" || [[ "$out" == *[Ff]ail* ]]; then fail "$name: nanovdb_validate: $out"; return; fi
  out="$(nanovdb_print -l "$file" 2>&1)" || { fail "$name: nanovdb_print: $out"; return; }
  for gt in "$@"; do
    if ! grep -Eq "^[0-9]+[[:space:]]+${gt%%:*}[[:space:]]+${gt#*:}[[:space:]]" <<<"$out"; then
      fail "$name: nanovdb_print does not list ${gt%%:*} as ${gt#*:}:"; echo "$out"; return
    fi
  done
  echo "ok   $name: nanovdb_validate and nanovdb_print ($*)"
}

# NanoVDB: float, each codec, the half bake, the sequence by pattern.
"$vdbake" convert "$t/marble/marble.vdb" --nanovdb >"$t/convert.log"
nvdb_check "marble float" "$t/marble/marble.nvdb" density:float color:Vec3f
for codec in fp16 fp8 fp4; do
  mkdir -p "$t/$codec" && cp "$t/marble/marble.vdb" "$t/$codec/"
  "$vdbake" convert "$t/$codec/marble.vdb" --nanovdb --nanovdb-codec "$codec" >"$t/$codec.log"
  nvdb_check "marble $codec" "$t/$codec/marble.nvdb" density:"Float${codec#fp}" color:Vec3f
  grep -q "density $codec:" "$t/$codec.log" || fail "$codec: the report does not name the codec: $(cat "$t/$codec.log")"
done
s16=$(stat -c %s "$t/fp16/marble.nvdb"); s8=$(stat -c %s "$t/fp8/marble.nvdb"); s4=$(stat -c %s "$t/fp4/marble.nvdb")
sf=$(stat -c %s "$t/marble/marble.nvdb")
[[ $sf -gt $s16 && $s16 -gt $s8 && $s8 -gt $s4 ]] || fail "sizes float $sf, fp16 $s16, fp8 $s8, fp4 $s4 do not shrink"
"$vdbake" convert "$t/half/marble.vdb" --nanovdb >/dev/null
nvdb_check "marble half" "$t/half/marble.nvdb" density:float color:Vec3f
"$vdbake" convert "$t/flame/flame_####.vdb" --nanovdb >"$t/flame.log"
for f in 1 2 3; do nvdb_check "flame frame $f" "$t/flame/flame_000$f.nvdb" density:float flame:float temperature:float; done

# USD: a still (marble: every voxel active, so the extent is the domain), a sequence (a
# directory), units from the recipe.
expect_extent() {  # the world box of the active voxels of every grid of the files, by pyopenvdb
  /usr/bin/python3 - "$@" <<'EOF'
import sys, pyopenvdb as vdb
lo, hi = [1e300] * 3, [-1e300] * 3
for path in sys.argv[1:]:
    for g in vdb.readAllGridMetadata(path):
        g = vdb.read(path, g.name)
        a, b = g.evalActiveVoxelBoundingBox()
        if any(a[i] > b[i] for i in range(3)):
            continue
        wa = g.transform.indexToWorld(tuple(x - 0.5 for x in a))
        wb = g.transform.indexToWorld(tuple(x + 0.5 for x in b))
        lo = [min(lo[i], wa[i], wb[i]) for i in range(3)]
        hi = [max(hi[i], wa[i], wb[i]) for i in range(3)]
print([lo, hi])
EOF
}
"$vdbake" convert "$t/marble/marble.vdb" --usd >"$t/usd.log"
"$usd_python" "$here/usd_check.py" "$t/marble/marble.usda" "{\"prim\": \"marble\", \"fields\": {\"density\": [\"float\", null],
  \"color\": [\"float3\", \"Color\"]}, \"files\": {\"none\": \"$t/marble/marble.vdb\"}, \"loop\": null,
  \"extent\": [[-1, -1, -1], [1, 1, 1]], \"metersPerUnit\": 1, \"upAxis\": \"Z\", \"fps\": 24}" || fail "marble.usda"
"$vdbake" convert "$t/flame" --usd >"$t/usd.log"
extent="$(expect_extent "$t"/flame/flame_000[123].vdb)"
"$usd_python" "$here/usd_check.py" "$t/flame/flame.usda" "{\"prim\": \"flame\", \"fields\": {\"density\": [\"float\", null],
  \"flame\": [\"float\", null], \"temperature\": [\"float\", null]}, \"files\": {\"1\": \"$t/flame/flame_0001.vdb\",
  \"2\": \"$t/flame/flame_0002.vdb\", \"3\": \"$t/flame/flame_0003.vdb\"}, \"loop\": true,
  \"extent\": $extent, \"metersPerUnit\": 1, \"upAxis\": \"Z\", \"fps\": 24}" || fail "flame.usda"
# Units and a vector field: curl's velocity, centimetres, Y up; the layer elsewhere (-usd-out).
{ cat "$recipes/curl.toml"; printf '\n[output]\nmeters_per_unit = 0.01\nup_axis = "Y"\n'; } >"$t/curl.toml"
"$vdbake" bake "$t/curl.toml" -o "$t/curl" "${small[@]}" --no-previews >>"$t/bake.log" 2>&1
mkdir -p "$t/stage"
"$vdbake" convert "$t/curl/curl.vdb" --usd --usd-out "$t/stage/shot.usda" >"$t/usd.log"
extent="$(expect_extent "$t/curl/curl.vdb")"
"$usd_python" "$here/usd_check.py" "$t/stage/shot.usda" "{\"prim\": \"curl\", \"fields\": {\"density\": [\"float\", null],
  \"velocity\": [\"float3\", \"Vector\"]}, \"files\": {\"none\": \"$t/curl/curl.vdb\"}, \"loop\": null,
  \"extent\": $extent, \"metersPerUnit\": 0.01, \"upAxis\": \"Y\", \"fps\": 24}" || fail "shot.usda"
grep -q '@\.\./curl/curl\.vdb@' "$t/stage/shot.usda" || fail "shot.usda: the path is not relative to the layer: $(grep filePath "$t/stage/shot.usda")"

# bake --nanovdb --usd: the .nvdb beside each frame's .vdb, the layer over the frames; a second
# bake finds them up to date, and one without the .nvdb bakes that frame again.
"$vdbake" bake "$recipes/flame.toml" -o "$t/bake" "${small[@]}" --no-previews --frames 1-2 --nanovdb --nanovdb-codec fp16 \
  --usd >"$t/bakeout.log" 2>&1 || { fail "bake --nanovdb --usd"; cat "$t/bakeout.log"; }
for f in 1 2; do nvdb_check "bake frame $f" "$t/bake/flame_000$f.nvdb" density:Float16 flame:Float16 temperature:Float16; done
grep -q "wrote $t/bake/flame.usda: USD Volume flame, 3 fields, 2 frames" "$t/bakeout.log" || fail "bake --usd: $(cat "$t/bakeout.log")"
extent="$(expect_extent "$t"/bake/flame_000[12].vdb)"
"$usd_python" "$here/usd_check.py" "$t/bake/flame.usda" "{\"prim\": \"flame\", \"fields\": {\"density\": [\"float\", null],
  \"flame\": [\"float\", null], \"temperature\": [\"float\", null]}, \"files\": {\"1\": \"$t/bake/flame_0001.vdb\",
  \"2\": \"$t/bake/flame_0002.vdb\"}, \"loop\": true, \"extent\": $extent, \"metersPerUnit\": 1, \"upAxis\": \"Z\", \"fps\": 24}" ||
  fail "bake --usd layer"
rm "$t/bake/flame_0002.nvdb"
"$vdbake" bake "$recipes/flame.toml" -o "$t/bake" "${small[@]}" --no-previews --frames 1-2 --nanovdb --nanovdb-codec fp16 >"$t/again.log" 2>&1
grep -q "flame_0001.vdb is up to date" "$t/again.log" && [[ -f "$t/bake/flame_0002.nvdb" ]] ||
  fail "a missing .nvdb is not baked again: $(cat "$t/again.log")"
# fpN within a --target-error bake's budget: the quantization's RMSE over the domain at most
# sqrt(E^2 - s^2), s the bake's expected error (vdbake:expected_error).
"$vdbake" bake "$recipes/marble.toml" -o "$t/fpn" "${small[@]}" --no-previews --target-error 0.02 >"$t/fpn.log" 2>&1 ||
  { fail "target-error bake"; cat "$t/fpn.log"; }
"$vdbake" convert "$t/fpn/marble.vdb" --nanovdb --nanovdb-codec fpN >"$t/fpn.log"
if ! awk '/density fpN:/ { for (i = 1; i <= NF; ++i) { if ($i == "RMSE") r = $(i + 1); if ($i == "=") b = $(i + 1) }
          sub(/[(,;]$/, "", r); sub(/[(,;]$/, "", b); found = 1; if (!(r + 0 <= b + 0 && b + 0 > 0)) exit 1 }
          END { exit !found }' "$t/fpn.log"; then
  fail "fpN beyond its budget or not fpN: $(cat "$t/fpn.log")"
else
  echo "ok   fpN within sqrt(E^2 - s^2): $(grep 'density fpN' "$t/fpn.log")"
fi
nvdb_check "marble fpN" "$t/fpn/marble.nvdb" density:FloatN color:Vec3f
# The farm: parts never write .nvdb, each frame's merge does; the layer comes with the job set.
"$vdbake" farm "$recipes/flame.toml" --slurm --parts 2 --frames 1-2 -o "$t/farm" "${small[@]}" --nanovdb --usd \
  >"$t/farm.log" 2>&1 || { fail "farm --nanovdb --usd"; cat "$t/farm.log"; }
grep -q -- "merge.sbatch 1 '--nanovdb'" "$t/farm/farm/submit.sh" || fail "the farm's merges do not write .nvdb: $(grep merge.sbatch "$t/farm/farm/submit.sh")"
if grep -q -- "--nanovdb" "$t/farm/farm/tasks.txt"; then fail "a farm part writes .nvdb: $(head -1 "$t/farm/farm/tasks.txt")"; fi
"$usd_python" "$here/usd_check.py" "$t/farm/flame.usda" "{\"prim\": \"flame\", \"fields\": {\"density\": [\"float\", null],
  \"flame\": [\"float\", null], \"temperature\": [\"float\", null]}, \"files\": {\"1\": \"$t/farm/flame_0001.vdb\",
  \"2\": \"$t/farm/flame_0002.vdb\"}, \"loop\": true, \"extent\": [[-0.6, -0.6, 0], [0.6, 0.6, 1.6]], \"metersPerUnit\": 1,
  \"upAxis\": \"Z\", \"fps\": 24, \"unbaked\": true}" || fail "farm layer"
for i in 1 2; do "$vdbake" bake "$recipes/flame.toml" -o "$t/farm" "${small[@]}" --frames 1 --parts 2 --part $i >/dev/null 2>&1; done
"$vdbake" merge --dir "$t/farm" --frame 1 --nanovdb >/dev/null
nvdb_check "merged frame" "$t/farm/flame_0001.nvdb" density:float flame:float temperature:float
if ls "$t/farm"/*part*.nvdb >/dev/null 2>&1; then fail "a part wrote .nvdb"; fi

# Bad input: one line, exit 2, nothing written.
nothing_new() {  # nothing_new WHAT DIR: no .nvdb, .usda or temporary in DIR
  local left
  left="$(find "$2" \( -name '*.nvdb' -o -name '*.usda' -o -name '.*' \) -type f)"
  [[ -z "$left" ]] || fail "$1 left $left"
}
mkdir -p "$t/bad" && cp "$t/marble/marble.vdb" "$t/bad/"
refuse "an unknown codec" "--nanovdb-codec fp3: no such codec; the codecs are float, fp16, fp8, fp4, fpN" \
  "$vdbake" convert "$t/bad/marble.vdb" --nanovdb --nanovdb-codec fp3
refuse "fpN without a budget" "fpN takes its tolerance from the bake's --target-error" \
  "$vdbake" convert "$t/bad/marble.vdb" --nanovdb --nanovdb-codec fpN
refuse "a codec without --nanovdb" "--nanovdb-codec needs --nanovdb" "$vdbake" convert "$t/bad/marble.vdb" --usd --nanovdb-codec fp8
refuse "no output asked" "convert needs --nanovdb or --usd" "$vdbake" convert "$t/bad/marble.vdb"
# A grid NanoVDB cannot hold: the density's type renamed to vec3i in the file (same length, so
# the file's framing holds; convert refuses from the grid descriptors, before any voxel is read).
/usr/bin/python3 - "$t/bad/marble.vdb" "$t/bad/ids.vdb" <<'EOF'
import sys
data = open(sys.argv[1], "rb").read()
assert data.count(b"Tree_float_5_4_3") >= 1
open(sys.argv[2], "wb").write(data.replace(b"Tree_float_5_4_3", b"Tree_vec3i_5_4_3"))
EOF
rm "$t/bad/marble.vdb"
refuse "a vec3i grid" "grid 'density' is vec3i, which vdbake cannot write as NanoVDB" \
  "$vdbake" convert "$t/bad/ids.vdb" --nanovdb
mkdir -p "$t/gap" && cp "$t/flame"/flame_000[13].vdb "$t/gap/"
refuse "a missing frame" "frame 2 is missing (the sequence runs from 1 to 3)" "$vdbake" convert "$t/gap" --nanovdb --usd
refuse "a missing frame (pattern)" "frame 2 is missing" "$vdbake" convert "$t/gap/flame_*.vdb" --usd
mkdir -p "$t/two" && cp "$t/flame/flame_0001.vdb" "$t/curl/curl.vdb" "$t/two/"
refuse "two volumes" "the inputs hold more than one volume" "$vdbake" convert "$t/two" --usd
refuse "no such file" "no such file" "$vdbake" convert "$t/none.vdb" --usd
refuse "--nanovdb on a part" "a farm part never writes .nvdb" \
  "$vdbake" bake "$recipes/marble.toml" -o "$t/bad" "${small[@]}" --parts 2 --part 1 --nanovdb
refuse "bake with an unknown codec" "--nanovdb-codec fp12: no such codec" \
  "$vdbake" bake "$recipes/marble.toml" -o "$t/bad" "${small[@]}" --nanovdb --nanovdb-codec fp12
refuse "farm with an unknown codec" "--nanovdb-codec fp12: no such codec" \
  "$vdbake" farm "$recipes/marble.toml" --slurm -o "$t/bad/farm" --nanovdb --nanovdb-codec fp12
nothing_new "bad input" "$t/bad"; nothing_new "bad input" "$t/gap"; nothing_new "bad input" "$t/two"
# The checked write layer: a failed write, flush or rename of the .nvdb (VDBAKE_FAULT) is exit 1
# with nothing left, not the .nvdb, not the .usda staged beside it, no temporary.
mkdir -p "$t/fault" && cp "$t/marble/marble.vdb" "$t/fault/"
for fault in write:1 flush:1 rename:1; do
  status=0
  VDBAKE_FAULT=$fault "$vdbake" convert "$t/fault/marble.vdb" --nanovdb --usd >/dev/null 2>"$t/fault.err" || status=$?
  [[ $status -eq 1 && "$(cat "$t/fault.err")" == "error: cannot write $t/fault/marble.nvdb: "* ]] ||
    fail "fault $fault: exit $status, $(cat "$t/fault.err")"
  nothing_new "fault $fault" "$t/fault"
done
# Recipe units: file:line:col.
{ cat "$recipes/marble.toml"; printf '\n[output]\nup_axis = "X"\n'; } >"$t/bad/units.toml"
refuse "up_axis X" "units.toml:$(($(wc -l <"$recipes/marble.toml") + 3)):11: output.up_axis" \
  "$vdbake" bake "$t/bad/units.toml" -o "$t/bad/out" --dry-run
{ cat "$recipes/marble.toml"; printf '\n[output]\nmeters_per_unit = 0\n'; } >"$t/bad/units.toml"
refuse "meters_per_unit 0" "output.meters_per_unit must be positive" "$vdbake" bake "$t/bad/units.toml" -o "$t/bad/out" --dry-run

exit $failed
