#!/usr/bin/env bash
# The Blender add-on in real headless Blender: packages the zip (scripts/blender-addon), then
# tests/blender_addon.py installs it into throw-away user folders and bakes through it.
#   tests/blender_addon.sh VDBAKE_BINARY SOURCE_DIR [VERSION]
# Without VERSION: Debian's Blender (`blender -b`). With VERSION (4.2, 4.5, 5.0: `scripts/
# blender-env list`): that release's bpy module, installed on first use by scripts/blender-env;
# a version that cannot be installed fails the test with blender-env's one line.
set -euo pipefail
if [[ $# -lt 2 || $# -gt 3 ]]; then
  echo "usage: $0 VDBAKE_BINARY SOURCE_DIR [VERSION]" >&2
  exit 2
fi
vdbake=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
src=$(cd "$2" && pwd)
version=${3:-}
source "$src/tests/ensure_blender.sh"
name=blender_addon${version:+_$version}
if [[ -n $version ]]; then
  python=$("$src/scripts/blender-env" "$version" | tail -n 1) || exit 1
else
  ensure_blender "$name"
fi

work=$(mktemp -d)
trap 'rc=$?; if [[ $rc -eq 0 ]]; then rm -rf "$work"; else echo "'"$name"': files kept in $work" >&2; fi' EXIT
"$src/scripts/blender-addon" "$work" >/dev/null
# User folders of its own: the user's add-ons, extensions and preferences stay untouched.
export BLENDER_USER_SCRIPTS="$work/user_scripts" BLENDER_USER_CONFIG="$work/user_config" \
  BLENDER_USER_EXTENSIONS="$work/user_extensions" BLENDER_USER_DATAFILES="$work/user_datafiles"
# The add-on must find vdbake through its preference, not PATH (the test sets it).
args=(--zip "$work/vdbake_blender.zip" --vdbake "$vdbake" --source "$src" --work "$work")
start=$(date +%s)
if [[ -n $version ]]; then
  "$python" "$src/tests/blender_addon.py" -- "${args[@]}"
else
  blender -b --factory-startup -noaudio --python-exit-code 1 -P "$src/tests/blender_addon.py" -- "${args[@]}"
fi
echo "$name: blender took $(( $(date +%s) - start )) s"
