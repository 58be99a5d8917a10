#!/usr/bin/env bash
# Start-up: the commands that need no OpenVDB (--version, list, recipe, set and their --help)
# never load it, nor the OpenVDB module (vdbake_openvdb.so) and what it drags in (OpenEXR,
# blosc, boost, TBB); every other command and the standby do, the standby before its command
# arrives; a recipe using a scene kind loads the module when its factory runs; without the
# module beside the executable, the commands that need it fail with one line, exit 1, and the
# others still run. The dynamic loader's own record (LD_DEBUG=files) says what was loaded.
#
#   tests/cli_startup.sh VDBAKE_BINARY SOURCE_DIR
set -u
if [ $# -ne 2 ] || [ ! -x "$1" ]; then echo "usage: $0 VDBAKE_BINARY SOURCE_DIR" >&2; exit 2; fi
VDBAKE=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
SRC=$(cd "$2" && pwd)
WORK=$(mktemp -d "${TMPDIR:-/tmp}/vdbake_startup.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
FAILED=0
PASSED=0
fail() { FAILED=$((FAILED + 1)); echo "FAIL $1: $2"; }
ok() { PASSED=$((PASSED + 1)); echo "PASS $1"; }
cd "$WORK" || exit 1
HEAVY='vdbake_openvdb\.so|libopenvdb|libOpenEXR|libblosc|libboost|libtbb'

# Runs BINARY ARGS... (stdin from the caller) and leaves in `loaded` the objects the dynamic
# loader mapped (one name a line), its stdout in run.out, stderr in run.err, exit in `status`.
run() {
  rm -f ld.*
  LD_DEBUG=files LD_DEBUG_OUTPUT="$WORK/ld" "$@" >run.out 2>run.err
  status=$?
  loaded=$(cat ld.* 2>/dev/null | sed -nE 's/.*file=([^ ]+) .*/\1/p' | xargs -rn1 basename | sort -u)
}
light() {  # NAME ARGS...: runs without anything of OpenVDB, exit 0
  local name=$1
  shift
  run "$VDBAKE" "$@"
  if [ $status -ne 0 ]; then fail "$name" "exit $status: $(head -3 run.err)"
  elif [ -z "$loaded" ]; then fail "$name" "LD_DEBUG=files recorded nothing"
  elif heavy=$(grep -E "$HEAVY" <<<"$loaded"); then fail "$name" "loaded $(echo $heavy)"
  else ok "$name"; fi
}
heavy() {  # NAME ARGS...: loads the module and OpenVDB, exit 0
  local name=$1
  shift
  run "$VDBAKE" "$@"
  if [ $status -ne 0 ]; then fail "$name" "exit $status: $(head -3 run.err)"
  elif ! grep -q vdbake_openvdb.so <<<"$loaded" || ! grep -q libopenvdb <<<"$loaded"; then fail "$name" "did not load the module and OpenVDB: $(echo $loaded)"
  else ok "$name"; fi
}

light version --version
[ "$(cat run.out)" = "vdbake 0.1.3" ] || fail version_text "printed: $(cat run.out)"
light list list
grep -q '^level_set' run.out && grep -q '^mesh' run.out || fail list_scene_kinds "level_set or mesh missing from list"
light list_json list --json
python3 -c 'import json, sys; kinds = [k["name"] for k in json.load(open("run.out"))["kinds"]]; sys.exit(not {"level_set", "mesh"} <= set(kinds))' ||
  fail list_json_scene_kinds "level_set or mesh missing from list --json"
light list_markdown list --markdown
light list_help list --help
light recipe_help recipe --help
light set_help set --help
light recipe recipe "$SRC/recipes/marble.toml" --json
run "$VDBAKE" recipe - --json --recipe-name piped.toml <"$SRC/recipes/marble.toml"
if [ $status -ne 0 ] || grep -qE "$HEAVY" <<<"$loaded"; then fail recipe_stdin "exit $status, loaded: $(grep -E "$HEAVY" <<<"$loaded" | tr '\n' ' ')"; else ok recipe_stdin; fi
cp "$SRC/recipes/marble.toml" edit.toml
light set set edit.toml seed=7
grep -q '^seed = 7' edit.toml || fail set_value "edit.toml has no seed = 7: $(grep seed edit.toml)"
# Bad input to a light command stays light (and exits 2 as before).
run "$VDBAKE" recipe nosuch.toml --json
if [ $status -ne 2 ] || grep -qE "$HEAVY" <<<"$loaded"; then fail recipe_missing "exit $status, loaded: $(grep -E "$HEAVY" <<<"$loaded" | tr '\n' ' ')"; else ok recipe_missing; fi

# The control: the same record shows OpenVDB where it is loaded.
heavy help --help
grep -q ' bake ' run.out && grep -q ' farm ' run.out || fail help_commands "--help does not list bake and farm"
heavy bake_help bake --help
heavy info_help info --help
heavy bake bake "$SRC/recipes/marble.toml" --set domain.resolution=16 --no-previews --progress none -o out
# A recipe with a level_set mask: recipe --json loads the module when the factory reads the file.
heavy recipe_level_set recipe "$SRC/recipes/smoke_ring.toml" --json
grep -q '"level_set"' run.out || fail recipe_level_set_json "no level_set in the JSON"
heavy recipe_mesh recipe "$SRC/recipes/marble_bust.toml" --json

# The standby has OpenVDB mapped before any command arrives.
mkfifo cmd
"$VDBAKE" --standby <cmd >standby.out 2>standby.err &
pid=$!
exec 3>cmd
mapped=0
for _ in $(seq 1 200); do
  if grep -q vdbake_openvdb.so "/proc/$pid/maps" 2>/dev/null && grep -q libopenvdb "/proc/$pid/maps" 2>/dev/null; then mapped=1; break; fi
  sleep 0.05
done
echo '["list", "--json"]' >&3
exec 3>&-
wait $pid
status=$?
if [ $mapped = 0 ]; then fail standby_warm "OpenVDB not mapped while waiting for the command"
elif [ $status -ne 0 ] || ! grep -q '"kinds"' standby.out; then fail standby_warm "exit $status: $(head -3 standby.err)"
else ok standby_warm; fi

# Without the module: light commands run, the others say so in one line and exit 1.
mkdir alone
cp "$VDBAKE" alone/vdbake
run alone/vdbake list
[ $status -eq 0 ] && ok alone_list || fail alone_list "exit $status: $(head -3 run.err)"
for args in "bake $SRC/recipes/marble.toml" "--help" "recipe $SRC/recipes/smoke_ring.toml --json" "--standby"; do
  # shellcheck disable=SC2086
  run alone/vdbake $args </dev/null
  if [ $status -ne 1 ]; then fail "alone ${args%% *}" "exit $status: $(head -3 run.err)"
  elif [ "$(wc -l <run.err)" -ne 1 ] || ! grep -q "^error: cannot load vdbake's OpenVDB module: .*vdbake_openvdb.so" run.err; then fail "alone ${args%% *}" "stderr: $(cat run.err)"
  else ok "alone ${args%% *}"; fi
done

echo "$PASSED passed, $FAILED failed"
[ "$FAILED" -eq 0 ]
