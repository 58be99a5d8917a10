#!/usr/bin/env bash
# End to end through Blender for fire: bake two frames of the flame recipe, load them as a
# Volume sequence, render scene frame 2 with Cycles and check the picture glows like a
# fire (scripts/blender_render.py --check-emission). Then render the same frame with
# emission off and require the check to fail, so a check that passes anything is caught.
#   tests/blender_flame.sh VDBAKE_BINARY SOURCE_DIR
# Proves Blender reads the density/flame/temperature grids of a sequence, maps frame N to
# flame_000N.vdb, and turns flame and temperature into blackbody emission.
set -euo pipefail

source "$(dirname "$0")/ensure_blender.sh"
blender_test_start blender_flame "$@"  # $vdbake, $src, and $work kept when the test fails

# Coarse voxels (40 x 40 x 54) keep bake and render to seconds; the check needs no detail.
"$vdbake" bake "$src/recipes/flame.toml" -o "$work" --set domain.voxel_size=0.03 --frames 1-2
for f in "$work/flame_0001.vdb" "$work/flame_0002.vdb"; do
  [[ -f $f ]] || { echo "blender_flame: the bake did not write $f" >&2; exit 1; }
done

render() {
  # Cycles on the CPU, denoising off (the script sets both); 160 px at 12 samples is a
  # second of rendering on 2 cores and measures the same as 256 px / 64 samples.
  # --python-exit-code backs up the script's own sys.exit(1) on an uncaught exception.
  blender -b --factory-startup --python-exit-code 1 -P "$src/scripts/blender_render.py" -- \
    --vdb "$work/flame_0001.vdb" --sequence --frame 2 --resolution 160 --samples 12 \
    --check-emission "$@"
}

start=$(date +%s)
# The script fails unless frame 2 loaded flame_0002.vdb; grep the log to show it here too.
render --out "$work/flame.png" 2>&1 | tee "$work/flame.log"
grep -q "frame 2 shows .*/flame_0002.vdb" "$work/flame.log" \
  || { echo "blender_flame: frame 2 did not show flame_0002.vdb" >&2; exit 1; }

# Control: same smoke, no blackbody. It must fail the emission check, and fail it as a
# check (exit 1 with the "no fire" message), not by crashing.
set +e
render --out "$work/control.png" --no-emission >"$work/control.log" 2>&1
rc=$?
set -e
grep -E "glowing pixels|CHECK FAILED" "$work/control.log" | sed 's/^/blender_flame: control: /'
if [[ $rc -ne 1 ]] || ! grep -q "CHECK FAILED: no fire" "$work/control.log"; then
  echo "blender_flame: the emission check did not reject a render with emission off (exit $rc)" >&2
  cat "$work/control.log" >&2
  exit 1
fi
echo "blender_flame: control without emission rejected as expected"
echo "blender_flame: blender took $(( $(date +%s) - start )) s"
