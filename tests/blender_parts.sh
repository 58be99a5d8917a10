#!/usr/bin/env bash
# A frame's farm parts, loaded side by side in Blender, render like the merged file: bake marble
# as 4 parts (1 x 2 x 2: seams on three visible faces), merge them, render the merged .vdb and the
# 4 parts as separate Volume objects with one material (same camera, lights, samples and seed),
# and compare the pictures pixel by pixel, at the seams and elsewhere, against what sampling
# noise alone moves a pixel by (the merged scene at another seed), framing the whole bake and in
# a close-up of a face where a voxel is 6.7 px wide. Two controls must fail the same comparison:
# the part nearest the camera left out, and moved one voxel off its neighbours.
#   tests/blender_parts.sh VDBAKE_BINARY SOURCE_DIR
# No overlap margin: the parts are the bake's, leaf aligned and disjoint.
set -euo pipefail

source "$(dirname "$0")/ensure_blender.sh"
blender_test_start blender_parts "$@"  # $vdbake, $src, and $work kept when the test fails

# Coarse voxels (80^3), as tests/blender_marble.sh: seconds to bake and render.
voxel=0.025
for i in 1 2 3 4; do
  "$vdbake" bake "$src/recipes/marble.toml" -o "$work" --set domain.voxel_size=$voxel --parts 4 --part "$i" \
    --progress none >/dev/null
done
"$vdbake" merge --dir "$work" --no-previews

# Two views, each rendered merged, merged at another seed (noise), parts side by side, and the
# two controls (the part nearest the camera left out; moved one voxel off its neighbours).
# Figures: mean |parts - merged| over mean |noise - merged| ("seam": pixels within 1.5 voxels,
# at least 3 px, of a seam; "elsewhere": the rest) and the seam pixels' mean signed difference
# (0..1 of 16-bit PNG values), measured with Blender 3.4.1 (Debian 12) at 160 px, 16 samples:
#
#   view                  render       seam    elsewhere  seam bias
#   whole bake            parts        0.991   0.265      +0.00001  (noise's own: +0.0007)
#   (voxel ~1.1 px)       part missing 3.19    2.57       +0.041
#                         part shifted 1.11    0.58       -0.00003
#                         parts, 64 samples: 0.97, 0.28, +0.0006
#   close-up, 24 voxels   parts        0.960   0.698      -0.00026
#                         parts, 64 samples: 0.979, 0.705, +0.00003 (noise's own: +0.00015)
#   (voxel 6.7 px)        part missing 3.24    1.66       +0.013
#                         part shifted 1.84    0.83       -0.0246   (a dark line along the gap)
#
# So at the seams the parts differ from the merged render by what sampling noise alone does
# (whole bake: max |diff| 0.19 against noise's 0.18, mean 0.0204 against 0.0206), and do not
# darken or brighten them (bias within 0.0003, noise's 0.0007): no seam is measurable, even with a
# voxel 6.7 px wide, where a one-voxel gap shows as a line (bias -0.025). Away from the seams
# the whole-bake view's pixels mostly repeat the merged render's random numbers (rays that cross
# no part border), hence a quarter of noise. Limits: whole bake seam 1.08 (9% over the measured,
# under the shifted part's 1.11), elsewhere 0.45 (1.7x the measured, under 0.58); close-up seam
# 1.25 (under 1.84), elsewhere 0.85; |seam bias| 0.005 in both (7x noise's own, a fifth of the
# gap's). Every control breaks at least one limit.
start=$(date +%s)
rc=0
for view in whole closeup; do
  case $view in
    whole) args=(--max-seam-ratio 1.08 --max-elsewhere-ratio 0.45) ;;
    closeup) args=(--closeup 24 --max-seam-ratio 1.25 --max-elsewhere-ratio 0.85) ;;
  esac
  blender -b --factory-startup --python-exit-code 1 -P "$src/tests/blender_parts.py" -- \
    --merged "$work/marble.vdb" --parts "$work"/marble.part0{1,2,3,4}of04.vdb --out-dir "$work/$view" \
    --voxel-size $voxel --resolution 160 --samples 16 "${args[@]}" --max-seam-bias 0.005 --controls 2>&1 \
    | grep -v '^Fra:' | tee "$work/$view.log" || true
  grep -q "blender_parts: check passed" "$work/$view.log" || { echo "blender_parts: the $view view failed" >&2; rc=1; }
done
echo "blender_parts: blender took $(( $(date +%s) - start )) s"
exit "$rc"
