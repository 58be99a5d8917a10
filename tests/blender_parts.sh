#!/usr/bin/env bash
# A frame's farm parts, loaded side by side in Blender, render like the merged file: bake marble
# as 4 parts (1 x 2 x 2: seams on three visible faces), merge them, render the merged .vdb and the
# 4 parts as separate Volume objects with one material (same camera, lights, samples and seed),
# and compare the pictures pixel by pixel, at the seams and elsewhere, against what sampling
# noise alone moves a pixel by (the merged scene at another seed). Two controls must fail the
# same comparison: part 1 left out, and part 1 moved one voxel off its neighbours.
#   tests/blender_parts.sh VDBAKE_BINARY SOURCE_DIR
# No overlap margin: the parts are the bake's, leaf aligned and disjoint.
set -euo pipefail

if [[ $# -ne 2 ]]; then
  echo "usage: $0 VDBAKE_BINARY SOURCE_DIR" >&2
  exit 2
fi
vdbake=$1
src=$2

source "$(dirname "$0")/ensure_blender.sh"
ensure_blender blender_parts

work=$(mktemp -d)
# Keep the bakes and the pictures when the test fails: the PNGs are the first thing to look at.
trap 'rc=$?; if [[ $rc -eq 0 ]]; then rm -rf "$work"; else echo "blender_parts: files kept in $work" >&2; fi' EXIT

# Coarse voxels (80^3), as tests/blender_marble.sh: seconds to bake and render.
voxel=0.025
for i in 1 2 3 4; do
  "$vdbake" bake "$src/recipes/marble.toml" -o "$work" --set domain.voxel_size=$voxel --parts 4 --part "$i" \
    --progress none >/dev/null
done
"$vdbake" merge --dir "$work" --no-previews

# The limits, from what this scene measured (Blender 3.4.1, Debian 12, 160 px, 16 samples; the
# figures are mean |parts - merged| over mean |noise - merged|, "seam" = within 3 px of a seam):
#   parts side by side       seam 0.991, elsewhere 0.265, seam bias +0.00001 (noise's: +0.0007)
#   at 64 samples            seam 0.97,  elsewhere 0.28,  seam bias +0.0006
#   control: part 1 missing  seam 1.88,  elsewhere 1.25,  seam bias -0.0226
#   control: part 1 shifted  seam 1.15,  elsewhere 0.62,  seam bias +0.0006
# So at the seams the parts differ from the merged render by what noise alone does (max |diff|
# 0.19 against noise's 0.18, mean 0.0204 against 0.0206): no seam is measurable. Away from them
# the parts' pixels mostly take the merged render's random numbers (rays that cross no part
# border), hence a quarter of noise. Limits: seam 1.08 (9% over the measured, under the shifted
# part's 1.15), elsewhere 0.45 (1.7x the measured, under the shifted part's 0.62), |seam bias|
# 0.005 (7x noise's own, a quarter of the missing part's).
start=$(date +%s)
blender -b --factory-startup --python-exit-code 1 -P "$src/tests/blender_parts.py" -- \
  --merged "$work/marble.vdb" --parts "$work"/marble.part0{1,2,3,4}of04.vdb --out-dir "$work" \
  --voxel-size $voxel --resolution 160 --samples 16 \
  --max-seam-ratio 1.08 --max-elsewhere-ratio 0.45 --max-seam-bias 0.005 --controls 2>&1 \
  | grep -v '^Fra:' | tee "$work/blender.log"
rc=${PIPESTATUS[0]}
grep -q "blender_parts: check passed" "$work/blender.log" || rc=1
echo "blender_parts: blender took $(( $(date +%s) - start )) s"
exit "$rc"
