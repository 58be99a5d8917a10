#!/usr/bin/env bash
# vdbake --standby: a command handed over on stdin (one line, a JSON array of strings) runs
# exactly as the same arguments would: the same files, output and exit codes, `bake -` reading
# the rest of stdin; a malformed line is one error and exit 2; stdin ending before the line is a
# quiet exit 0; SIGTERM, idle or during the handed-over bake's write, exits 143 without a
# temporary left.
#
#   tests/cli_standby.sh VDBAKE_BINARY SOURCE_DIR
set -u
if [ $# -ne 2 ] || [ ! -x "$1" ]; then echo "usage: $0 VDBAKE_BINARY SOURCE_DIR" >&2; exit 2; fi
VDBAKE=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
SRC=$(cd "$2" && pwd)
WORK=$(mktemp -d "${TMPDIR:-/tmp}/vdbake_standby.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
FAILED=0
PASSED=0
fail() { FAILED=$((FAILED + 1)); echo "FAIL $1: $2"; }
ok() { PASSED=$((PASSED + 1)); echo "PASS $1"; }
# The arguments as the standby's command line (the add-on writes the same: json.dumps).
line() { python3 -c 'import json, sys; print(json.dumps(sys.argv[1:]))' "$@"; }
# Timings differ from run to run; everything else in a bake's output must not.
untimed() { sed -E 's/[0-9]+\.[0-9]+(e-?[0-9]+)? s\b/T s/g; s/[0-9.]+ Mvox\/s/R Mvox\/s/; s/"[a-z_]*seconds":[0-9.e-]+/"seconds":T/g; s/"(elapsed|rate)[a-z_]*":[0-9.e-]+/"\1":T/g' "$1"; }
RECIPE=$SRC/recipes/marble.toml
cd "$WORK" || exit 1

# The same bake both ways: identical grids, the same events and text (but for timings and the
# output folder's name), exit 0.
set -- bake "$RECIPE" --set domain.resolution=40 --no-previews --progress json
"$VDBAKE" "$@" -o direct >direct.out 2>direct.err
direct_status=$?
line "$@" -o viaStandby | "$VDBAKE" --standby >standby.out 2>standby.err
standby_status=$?
if [ $direct_status -ne 0 ] || [ $standby_status -ne 0 ]; then fail bake "exit $direct_status / $standby_status: $(cat standby.err)"
elif ! "$VDBAKE" compare direct/marble.vdb viaStandby/marble.vdb >/dev/null; then fail bake "the grids differ"
elif [ "$(untimed direct.out | sed 's/direct/OUT/g')" != "$(untimed standby.out | sed 's/viaStandby/OUT/g')" ]; then fail bake "events differ: $(diff <(untimed direct.out) <(untimed standby.out) | head -5)"
elif [ "$(untimed direct.err | sed 's/direct/OUT/g')" != "$(untimed standby.err | sed 's/viaStandby/OUT/g')" ]; then fail bake "text differs: $(diff <(untimed direct.err) <(untimed standby.err) | head -5)"
else ok bake; fi

# `bake -`: the recipe is the rest of stdin after the command line.
set -- bake - --recipe-name stdin_marble.toml --base-dir "$SRC/recipes" --set domain.resolution=40 --no-previews
"$VDBAKE" "$@" -o stdin_direct <"$RECIPE" >/dev/null 2>&1
{ line "$@" -o stdin_standby; cat "$RECIPE"; } | "$VDBAKE" --standby >/dev/null 2>stdin.err
status=$?
if [ $status -ne 0 ]; then fail bake_stdin "exit $status: $(cat stdin.err)"
elif ! "$VDBAKE" compare stdin_direct/marble.vdb stdin_standby/marble.vdb >/dev/null; then fail bake_stdin "the grids differ"
else ok bake_stdin; fi

# Failures: the same message and exit code as the direct command (bad recipe on stdin: 2,
# unknown option: 2, an output that cannot be created: 1), and --version, --help, no command.
mkdir -p blocked && touch blocked/file
same() {
  local name=$1 input=$2
  shift 2
  "$VDBAKE" "$@" <"$input" >same_direct.out 2>same_direct.err
  local want=$?
  { line "$@"; cat "$input"; } | "$VDBAKE" --standby >same_standby.out 2>same_standby.err
  local got=$?
  if [ $got -ne $want ]; then fail "$name" "exit $got, the direct command's $want: $(cat same_standby.err)"
  elif ! cmp -s same_direct.out same_standby.out; then fail "$name" "stdout differs: $(head -3 same_standby.out)"
  elif ! cmp -s same_direct.err same_standby.err; then fail "$name" "stderr differs: $(cat same_standby.err)"
  else ok "$name"; fi
}
printf 'name = "x"\nseed = "no"\n' >bad.toml
same bad_recipe bad.toml bake - --recipe-name Text.toml -o out
same unknown_option /dev/null bake "$RECIPE" --no-such-option
same unwritable /dev/null bake "$RECIPE" --set domain.resolution=8 --no-previews -o blocked/file/out
same version /dev/null --version
same help /dev/null --help
same no_command /dev/null

# A malformed command line: one line on stderr, nothing on stdout, exit 2, nothing run.
malformed() {
  local name=$1
  "$VDBAKE" --standby >bad.out 2>bad.err
  local status=$?
  if [ $status -ne 2 ]; then fail "$name" "exit $status: $(cat bad.err)"
  elif [ -s bad.out ]; then fail "$name" "printed on stdout: $(head -c 200 bad.out)"
  elif [ "$(wc -l <bad.err)" -ne 1 ] || ! grep -q '^error: --standby' bad.err; then fail "$name" "message: $(head -c 300 bad.err)"
  else ok "$name"; fi
}
printf 'bake marble.toml\n' | malformed framing_words
printf '["bake", 3]\n' | malformed framing_number
printf '["bake",]\n' | malformed framing_trailing_comma
printf '["bake"] x\n' | malformed framing_trailing_text
printf '["ba\\u0000ke"]\n' | malformed framing_nul
printf '["\xff"]\n' | malformed framing_not_utf8
printf '["bake"' | malformed framing_no_newline
printf '\n' | malformed framing_empty_line
python3 -c 'import sys; sys.stdout.write("[\"" + "x" * (1 << 21) + "\"]\n")' 2>/dev/null | malformed framing_overlong
"$VDBAKE" --standby extra >bad.out 2>bad.err
if [ $? -ne 2 ] || ! grep -q "takes no arguments" bad.err; then fail standby_with_arguments "$(cat bad.err)"; else ok standby_with_arguments; fi

# Stdin ending before a command line: exit 0, silent (the add-on closing a standby it did not use),
# at once or after a wait.
"$VDBAKE" --standby </dev/null >eof.out 2>eof.err
status=$?
{ sleep 0.3; } | "$VDBAKE" --standby >>eof.out 2>>eof.err
status2=$?
if [ $status -ne 0 ] || [ $status2 -ne 0 ]; then fail eof "exit $status / $status2: $(cat eof.err)"
elif [ -s eof.out ] || [ -s eof.err ]; then fail eof "printed: $(cat eof.out eof.err)"
else ok eof; fi

# SIGTERM while waiting for the command: exit 143.
mkfifo fifo
"$VDBAKE" --standby <fifo >idle.out 2>idle.err &
pid=$!
exec 3>fifo
sleep 0.3
kill -TERM $pid
wait $pid
status=$?
exec 3>&-
if [ $status -ne 143 ]; then fail sigterm_idle "exit $status: $(cat idle.err)"; else ok sigterm_idle; fi

# SIGTERM during the handed-over bake's write (stdin still open): exit 143, "temporary files
# removed", nothing left in the output folder. Retries when the bake finished before the poll
# saw its temporary.
seen=0
for attempt in 1 2 3; do
  rm -rf term
  "$VDBAKE" --standby <fifo >/dev/null 2>term.err &
  pid=$!
  exec 3>fifo
  line bake "$RECIPE" -o term --set domain.voxel_size=0.008 --threads 2 --no-previews >&3
  while kill -0 $pid 2>/dev/null; do
    if compgen -G "term/.*.tmp.*" >/dev/null; then seen=1; kill -TERM $pid; break; fi
    sleep 0.01
  done
  wait $pid
  status=$?
  exec 3>&-
  [ $seen = 1 ] && break
done
if [ $seen = 0 ]; then fail sigterm_bake "never saw the write in progress"
elif [ $status -ne 143 ]; then fail sigterm_bake "exit $status: $(cat term.err)"
elif [ -n "$(ls -A term)" ]; then fail sigterm_bake "left: $(ls -A term | tr '\n' ' ')"
elif ! grep -q "temporary files removed" term.err; then fail sigterm_bake "message: $(cat term.err)"
else ok sigterm_bake; fi

echo "$PASSED passed, $FAILED failed"
[ "$FAILED" -eq 0 ]
