#!/usr/bin/env bash
# The add-on's UI path (modal Bake, Live Preview, cancel by a newer edit) in a windowed Blender
# under Xvfb: tests/blender_addon_live.py. Where Xvfb cannot run it skips (exit 77) on a
# developer's machine and fails under CI (tests/service_skip.sh).
#   tests/blender_addon_live.sh VDBAKE_BINARY SOURCE_DIR
set -euo pipefail
if [[ $# -ne 2 ]]; then
  echo "usage: $0 VDBAKE_BINARY SOURCE_DIR" >&2
  exit 2
fi
vdbake=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
src=$(cd "$2" && pwd)
source "$src/tests/service_skip.sh"
if ! command -v xvfb-run >/dev/null 2>&1; then
  skip_or_fail blender_addon_live "xvfb-run is not installed (Debian package xvfb)"
fi
if ! timeout 30 xvfb-run -a -s "-screen 0 640x480x24" true >/dev/null 2>&1; then
  skip_or_fail blender_addon_live "Xvfb cannot start an X server here"
fi
source "$src/tests/ensure_blender.sh"
ensure_blender blender_addon_live

work=$(mktemp -d)
trap 'rc=$?; if [[ $rc -eq 0 ]]; then rm -rf "$work"; else echo "blender_addon_live: files kept in $work" >&2; fi' EXIT
"$src/scripts/blender-addon" "$work" >/dev/null
export BLENDER_USER_SCRIPTS="$work/user_scripts" BLENDER_USER_CONFIG="$work/user_config"
# Preferences saved once without a window: no splash screen over the viewport.
blender -b --factory-startup -noaudio --python-expr \
  'import bpy; bpy.context.preferences.view.show_splash = False; bpy.ops.wm.save_userpref()' >/dev/null
start=$(date +%s)
# Bounded: the script fails itself after 60 s on any one wait; this is the backstop.
status=0
timeout -k 10 240 xvfb-run -a -s "-screen 0 1024x768x24" blender -noaudio --python-exit-code 1 \
  --python "$src/tests/blender_addon_live.py" -- --zip "$work/vdbake_blender.zip" --vdbake "$vdbake" \
  --work "$work" >"$work/blender.log" 2>&1 || status=$?
grep -E "^  (ok|FAIL)|^blender_addon_live|Error|Traceback|File \"" "$work/blender.log" || true
echo "blender_addon_live: blender took $(( $(date +%s) - start )) s"
if [[ $status -eq 124 || $status -eq 137 ]]; then
  echo "blender_addon_live: blender did not finish within 240 s" >&2
fi
grep -q "^blender_addon_live: all checks passed" "$work/blender.log" || exit 1
exit "$status"
