#!/usr/bin/env bash
# Blender's own USD import reads vdbake's .usda: `bake --usd` of a still (marble) and of a
# looping sequence (flame, 3 frames), imported in every Blender that scripts/blender-env
# installs (4.2 or newer, as the bpy module: Debian's Blender 3.4 has no USD), each finding one
# Volume object whose file at each frame is that frame's .vdb with every grid.
set -euo pipefail
vdbake=$1
src=$2
t="$(mktemp -d)"
trap 'rm -rf "$t"' EXIT
small=(--set domain.voxel_size=0.05 --no-previews)
"$vdbake" bake "$src/recipes/marble.toml" -o "$t/marble" "${small[@]}" --usd >"$t/bake.log"
"$vdbake" bake "$src/recipes/flame.toml" -o "$t/flame" "${small[@]}" --frames 1-3 --usd >>"$t/bake.log"
failed=0
for version in $("$src/scripts/blender-env" list); do
  python=$("$src/scripts/blender-env" "$version" | tail -n 1)
  export BLENDER_USER_CONFIG="$t/user/$version/config" BLENDER_USER_SCRIPTS="$t/user/$version/scripts"
  export BLENDER_USER_EXTENSIONS="$t/user/$version/extensions"
  "$python" "$src/tests/blender_usd_import.py" "$t/marble/marble.usda" \
    "{\"grids\": [\"density\", \"color\"], \"files\": {\"none\": \"$t/marble/marble.vdb\"}}" || failed=1
  "$python" "$src/tests/blender_usd_import.py" "$t/flame/flame.usda" \
    "{\"grids\": [\"density\", \"flame\", \"temperature\"], \"files\": {\"1\": \"$t/flame/flame_0001.vdb\",
      \"2\": \"$t/flame/flame_0002.vdb\", \"3\": \"$t/flame/flame_0003.vdb\"}}" || failed=1
done
exit $failed
