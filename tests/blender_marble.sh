#!/usr/bin/env bash
# End to end through Blender: bake the marble recipe, render it with Cycles and check the
# picture shows a visible, colored volume (scripts/blender_render.py --check).
#   tests/blender_marble.sh VDBAKE_BINARY SOURCE_DIR
# Proves the .vdb is readable by a real consumer with the grid names, types and
# transform Blender expects, which the C++ tests cannot: written with Blosc, and with the active
# mask alone (what `--compression auto` writes for detailed noise), as half floats.
set -euo pipefail

source "$(dirname "$0")/ensure_blender.sh"
blender_test_start blender_marble "$@"  # $vdbake, $src, and $work kept when the test fails

# Coarse voxels (80^3) keep bake and render to seconds; the check does not need detail.
"$vdbake" bake "$src/recipes/marble.toml" -o "$work" --set domain.voxel_size=0.025 --compression blosc
"$vdbake" bake "$src/recipes/marble.toml" -o "$work/raw" --set domain.voxel_size=0.025 --compression none --half

# 160 px at 12 samples renders in a few seconds on 2 cores and is plenty for the check.
# --python-exit-code backs up the script's own sys.exit(1) on an uncaught exception.
for vdb in "$work/marble.vdb" "$work/raw/marble.vdb"; do
  start=$(date +%s)
  blender -b --factory-startup --python-exit-code 1 -P "$src/scripts/blender_render.py" -- \
    --vdb "$vdb" --out "${vdb%.vdb}.png" --resolution 160 --samples 12 --check
  echo "blender_marble: $vdb: blender took $(( $(date +%s) - start )) s"
done
