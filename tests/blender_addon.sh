#!/usr/bin/env bash
# The Blender add-on in real headless Blender: packages the zip (scripts/blender-addon), then
# tests/blender_addon.py installs it into a throw-away user-scripts folder and bakes through it.
#   tests/blender_addon.sh VDBAKE_BINARY SOURCE_DIR
set -euo pipefail
if [[ $# -ne 2 ]]; then
  echo "usage: $0 VDBAKE_BINARY SOURCE_DIR" >&2
  exit 2
fi
vdbake=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
src=$(cd "$2" && pwd)
source "$src/tests/ensure_blender.sh"
ensure_blender blender_addon

work=$(mktemp -d)
trap 'rc=$?; if [[ $rc -eq 0 ]]; then rm -rf "$work"; else echo "blender_addon: files kept in $work" >&2; fi' EXIT
"$src/scripts/blender-addon" "$work" >/dev/null
# A user-scripts and config folder of its own: the user's add-ons and preferences stay untouched.
export BLENDER_USER_SCRIPTS="$work/user_scripts" BLENDER_USER_CONFIG="$work/user_config"
# The add-on must find vdbake through its preference, not PATH (the test sets it).
start=$(date +%s)
blender -b --factory-startup -noaudio --python-exit-code 1 -P "$src/tests/blender_addon.py" -- \
  --zip "$work/vdbake_blender.zip" --vdbake "$vdbake" --source "$src" --work "$work"
echo "blender_addon: blender took $(( $(date +%s) - start )) s"
