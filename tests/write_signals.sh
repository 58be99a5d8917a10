#!/usr/bin/env bash
# SIGTERM, SIGINT and SIGHUP during a bake's write: exit 128 + signal, no temporary left, the earlier
# files byte-identical. And the stale-temporary sweep at the start of a bake: it removes this
# host's temporaries whose pid is gone and any older than a day, never a live writer's or a
# recent one of another host.
#
#   tests/write_signals.sh VDBAKE_BINARY SOURCE_DIR
set -u
if [ $# -ne 2 ] || [ ! -x "$1" ]; then echo "usage: $0 VDBAKE_BINARY SOURCE_DIR" >&2; exit 2; fi
VDBAKE=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
SRC=$(cd "$2" && pwd)
WORK=$(mktemp -d "${TMPDIR:-/tmp}/vdbake_signals.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
FAILED=0
PASSED=0
fail() { FAILED=$((FAILED + 1)); echo "FAIL $1: $2"; }
ok() { PASSED=$((PASSED + 1)); echo "PASS $1"; }
snapshot() { (cd "$1" && find . -type f -print0 | sort -z | xargs -0 -r sha256sum); }

RECIPE=$SRC/recipes/marble.toml
OUT=$WORK/out
"$VDBAKE" bake "$RECIPE" -o "$OUT" --set domain.voxel_size=0.05 --threads 2 >/dev/null 2>&1 || fail setup "earlier bake failed"
BEFORE=$(snapshot "$OUT")

# Starts a bake large enough that its write takes a while, waits until a temporary appears in
# $OUT (the write has begun), sends the signal, and checks the outcome. Retries when the bake
# finished before the poll saw a temporary.
kill_during_write() {
  local sig=$1 expected=$2 attempt status seen
  for attempt in 1 2 3; do
    "$VDBAKE" bake "$RECIPE" -o "$OUT" --force --set domain.voxel_size=0.008 --threads 2 >/dev/null 2>"$WORK/err" &
    local pid=$!
    seen=0
    while kill -0 $pid 2>/dev/null; do
      if compgen -G "$OUT/.*.tmp.*" >/dev/null; then seen=1; kill -"$sig" $pid; break; fi
      sleep 0.01
    done
    wait $pid
    status=$?
    [ $seen = 1 ] && break
  done
  if [ $seen = 0 ]; then fail "kill_$sig" "never saw the write in progress"; return; fi
  local after
  after=$(snapshot "$OUT")
  if [ $status -ne "$expected" ]; then fail "kill_$sig" "exit $status, expected $expected: $(cat "$WORK/err")"
  elif [ "$after" != "$BEFORE" ]; then fail "kill_$sig" "files changed or left: $(ls -A "$OUT" | tr '\n' ' ')"
  elif ! grep -q "temporary files removed" "$WORK/err"; then fail "kill_$sig" "message: $(cat "$WORK/err")"
  else ok "kill_$sig"; fi
}
kill_during_write TERM 143
kill_during_write INT 130
kill_during_write HUP 129

# The sweep. Names as the write layer makes them: .TARGET.tmp.HOST.PID.RANDOM16.
HOST=$(hostname | sed 's/[^A-Za-z0-9-]/-/g')
sleep 60 & LIVE=$!
DEAD=$(sh -c 'echo $$')  # a pid that has just exited
S=$WORK/sweep
mkdir -p "$S"
touch "$S/.a.vdb.tmp.$HOST.$DEAD.0123456789abcdef"                     # this host, gone: removed
touch "$S/.b.vdb.tmp.$HOST.$LIVE.0123456789abcdef"                     # this host, alive: kept
touch "$S/.c.vdb.tmp.other-host.$DEAD.0123456789abcdef"                # another host, recent: kept
touch -d '2 days ago' "$S/.d.vdb.tmp.other-host.$DEAD.0123456789abcdef" # another host, old: removed
touch "$S/.e.vdb.tmp"                                                  # not a temporary's name: kept
touch -d '2 days ago' "$S/notes.txt"                                   # not a temporary: kept
"$VDBAKE" bake "$RECIPE" -o "$S" --set domain.voxel_size=0.1 --threads 2 >/dev/null 2>"$WORK/err"
status=$?
kill $LIVE
left=$(cd "$S" && ls -A | grep -v '^marble' | sort | tr '\n' ' ')
expected=$(printf '%s\n' ".b.vdb.tmp.$HOST.$LIVE.0123456789abcdef" ".c.vdb.tmp.other-host.$DEAD.0123456789abcdef" .e.vdb.tmp notes.txt | sort | tr '\n' ' ')
if [ $status -ne 0 ]; then fail sweep "bake failed: $(cat "$WORK/err")"
elif [ "$left" != "$expected" ]; then fail sweep "left [$left], expected [$expected]"
elif ! grep -q "removed 2 stale temporary files" "$WORK/err"; then fail sweep "message: $(cat "$WORK/err")"
else ok sweep; fi

echo "$PASSED passed, $FAILED failed"
[ "$FAILED" -eq 0 ]
