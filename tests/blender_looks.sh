#!/usr/bin/env bash
# The first render shows the look (tests/blender_looks.py): every bundled recipe through the
# add-on in Cycles under one plain light, against its own slice; then the control: the same
# marble and marble_bust with the old material's density x 10 must fail the same measure.
#   tests/blender_looks.sh VDBAKE_BINARY SOURCE_DIR [--sheet PNG]
set -euo pipefail
source "$(dirname "$0")/ensure_blender.sh"
sheet=()
if [[ $# -eq 4 && $3 == --sheet ]]; then
  sheet=(--sheet "$4")
  set -- "$1" "$2"
fi
blender_test_start blender_looks "$@"  # $vdbake, $src, $work
vdbake=$(cd "$(dirname "$vdbake")" && pwd)/$(basename "$vdbake")
"$src/scripts/blender-addon" "$work" >/dev/null
export BLENDER_USER_SCRIPTS="$work/user_scripts" BLENDER_USER_CONFIG="$work/user_config"
run() {
  blender -b --factory-startup -noaudio --python-exit-code 1 -P "$src/tests/blender_looks.py" -- \
    --zip "$work/vdbake_blender.zip" --vdbake "$vdbake" --source "$src" "$@" 2>&1 | grep -v "^Fra:"
  return "${PIPESTATUS[0]}"
}
start=$(date +%s)
run --work "$work/looks" "${sheet[@]}"
echo "blender_looks: blender took $(( $(date +%s) - start )) s"
set +e
run --work "$work/control" --only marble marble_bust --density-factor 10 >"$work/control.log"
rc=$?
set -e
grep -E "^  (ok|FAIL) " "$work/control.log" | sed 's/^/blender_looks: control: /'
if [[ $rc -ne 1 ]] || ! grep -q "FAIL marble " "$work/control.log" || ! grep -q "FAIL marble_bust " "$work/control.log"; then
  echo "blender_looks: the old material (density x 10) passed the look check for marble or marble_bust (exit $rc)" >&2
  exit 1
fi
echo "blender_looks: control (marble and marble_bust at density x 10, the old material) rejected as expected"
echo "blender_looks: took $(( $(date +%s) - start )) s"
