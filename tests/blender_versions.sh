#!/usr/bin/env bash
# Cycles in a modern Blender renders vdbake's files as Debian's 3.4 does: bake marble and two
# frames of the flame once, render each with scripts/blender_render.py in Blender 3.4 and in
# VERSION's bpy module (scripts/blender-env), same scene, samples and seed. Each render must
# pass the 3.4 test's own check (marble: visible, coloured, warm; flame: glowing, orange to
# yellow: blender_render.py --check / --check-emission) and its mean pixel value must be within
# 10% of 3.4's.
#   tests/blender_versions.sh VDBAKE_BINARY SOURCE_DIR VERSION
set -euo pipefail
if [[ $# -ne 3 ]]; then
  echo "usage: $0 VDBAKE_BINARY SOURCE_DIR VERSION" >&2
  exit 2
fi
version=$3
source "$(dirname "$0")/ensure_blender.sh"
blender_test_start "blender_versions_$version" "$1" "$2"  # $vdbake, $src, $work
python=$("$src/scripts/blender-env" "$version" | tail -n 1) || exit 1
export BLENDER_USER_SCRIPTS="$work/user_scripts" BLENDER_USER_CONFIG="$work/user_config" \
  BLENDER_USER_EXTENSIONS="$work/user_extensions"

# The bakes of tests/blender_marble.sh and tests/blender_flame.sh.
"$vdbake" bake "$src/recipes/marble.toml" -o "$work" --set domain.voxel_size=0.025 --progress none >/dev/null
"$vdbake" bake "$src/recipes/flame.toml" -o "$work" --set domain.voxel_size=0.03 --frames 1-2 --progress none >/dev/null

start=$(date +%s)
rc=0
for look in marble flame; do
  case $look in
    marble) args=(--vdb "$work/marble.vdb" --check) ;;
    flame) args=(--vdb "$work/flame_0001.vdb" --sequence --frame 2 --check-emission) ;;
  esac
  args+=(--resolution 96 --samples 8)
  for who in 3.4 "$version"; do
    out="$work/${look}_$who"
    if [[ $who == 3.4 ]]; then
      run=(blender -b --factory-startup -noaudio --python-exit-code 1 -P "$src/scripts/blender_render.py" --)
    else
      run=("$python" "$src/scripts/blender_render.py" --)
    fi
    if ! "${run[@]}" "${args[@]}" --out "$out.png" --stats "$out.json" >"$out.log" 2>&1; then
      grep -E "CHECK FAILED|Error|Traceback" "$out.log" | sed "s/^/blender_versions_$version: $look in $who: /" >&2
      echo "blender_versions_$version: $look in Blender $who: the render or its check failed ($out.log)" >&2
      rc=1
    fi
  done
  [[ -f "$work/${look}_3.4.json" && -f "$work/${look}_$version.json" ]] || { rc=1; continue; }
  python3 - "$work/${look}_3.4.json" "$work/${look}_$version.json" "$look" "$version" <<'PY' || rc=1
import json, sys
old, new = (json.load(open(p)) for p in sys.argv[1:3])
look, version = sys.argv[3:5]
ratio = new["mean"] / old["mean"] if old["mean"] > 0 else float("inf")
print("blender_versions_%s: %s: coverage %.3f (3.4: %.3f), mean pixel %.4f (3.4: %.4f), ratio %.3f, Blender %s"
      % (version, look, new["coverage"], old["coverage"], new["mean"], old["mean"], ratio, new["blender"]))
if not 0.9 <= ratio <= 1.1:
    print("blender_versions_%s: %s: mean pixel differs from 3.4's by more than 10%%" % (version, look), file=sys.stderr)
    sys.exit(1)
PY
done
echo "blender_versions_$version: blender took $(( $(date +%s) - start )) s"
exit "$rc"
