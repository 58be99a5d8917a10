#!/usr/bin/env bash
# Fault injection through the write layer (VDBAKE_FAULT, see src/io/fault_injection.h): for bake,
# slice and levelset, the n-th write(2) (several n), the final flush, fsync, close and rename
# fail in turn. Each must exit 1 with one `error:` line naming the user's path and the cause,
# leave every earlier file byte-identical and no temporary behind. Also: the directory fsync
# failing is reported, --no-fsync skips both syncs, a malformed hook is refused, and special
# output files (/dev/full, /dev/stdout, a FIFO) are written in place.
#
#   tests/write_faults.sh VDBAKE_BINARY SOURCE_DIR
set -u
if [ $# -ne 2 ] || [ ! -x "$1" ]; then echo "usage: $0 VDBAKE_BINARY SOURCE_DIR" >&2; exit 2; fi
VDBAKE=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
SRC=$(cd "$2" && pwd)
WORK=$(mktemp -d "${TMPDIR:-/tmp}/vdbake_faults.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
FAILED=0
PASSED=0
fail() { FAILED=$((FAILED + 1)); echo "FAIL $1: $2"; }
ok() { PASSED=$((PASSED + 1)); echo "PASS $1"; }

# Snapshot of a directory: every file (hidden ones too) with its checksum.
snapshot() { (cd "$1" && find . -type f -print0 | sort -z | xargs -0 -r sha256sum); }

# expect_failure NAME DIR FAULT CAUSE PATH -- COMMAND...: runs COMMAND in DIR with VDBAKE_FAULT=FAULT
# and checks exit 1, one error line naming PATH (an extended regex) and CAUSE, DIR unchanged (so
# no temporary).
expect_failure() {
  local name=$1 dir=$2 fault=$3 cause=$4 path=$5
  shift 6
  local before after status
  before=$(snapshot "$dir")
  (cd "$dir" && VDBAKE_FAULT=$fault "$@" >"$WORK/out" 2>"$WORK/err")
  status=$?
  after=$(snapshot "$dir")
  local errors
  errors=$(grep -c '^error:' "$WORK/err")
  if [ "$status" -ne 1 ]; then fail "$name" "exit $status, expected 1: $(head -c 300 "$WORK/err")"
  elif [ "$errors" -ne 1 ]; then fail "$name" "$errors error lines: $(head -c 300 "$WORK/err")"
  elif ! grep -Eq "^error: cannot write $path: $cause" "$WORK/err"; then fail "$name" "message: $(cat "$WORK/err")"
  elif grep -q '\.tmp\.' "$WORK/err"; then fail "$name" "names a temporary: $(cat "$WORK/err")"
  elif [ "$before" != "$after" ]; then fail "$name" "files changed or left: $(diff <(echo "$before") <(echo "$after") | tr '\n' ' ')"
  else ok "$name"; fi
}

ENOSPC="No space left on device"
EIO="Input/output error"

# --- bake: an earlier good bake (seed 1), then failing bakes of a different one (seed 7) ---
B=$WORK/bake
mkdir -p "$B"
RECIPE=$SRC/recipes/marble.toml
SMALL=(--set domain.voxel_size=0.04 --threads 2)
"$VDBAKE" bake "$RECIPE" -o "$B" "${SMALL[@]}" --set seed=1 >/dev/null 2>&1 || fail bake_setup "the earlier bake failed"
# The bake that fails must be one that would change every file, or byte identity proves nothing.
"$VDBAKE" bake "$RECIPE" -o "$WORK/fresh" "${SMALL[@]}" >/dev/null 2>&1 || fail bake_setup "the fresh bake failed"
for f in "$B"/*; do
  cmp -s "$f" "$WORK/fresh/$(basename "$f")" && fail bake_setup "$(basename "$f") does not change between the bakes"
done
# How many write(2) calls a bake makes: write:N fails exactly when N <= that count (bisection).
lo=0 hi=4096
while [ $((hi - lo)) -gt 1 ]; do
  mid=$(((lo + hi) / 2))
  if VDBAKE_FAULT=write:$mid "$VDBAKE" bake "$RECIPE" -o "$WORK/count" --force "${SMALL[@]}" >/dev/null 2>&1; then
    hi=$mid
  else lo=$mid; fi
done
total=$lo
rm -rf "$WORK/count"
if [ "$total" -lt 8 ]; then fail bake_write_count "only $total writes; the test bake must take several"; fi
echo "bake makes $total write(2) calls"
for n in 1 2 $((total / 2)) $((total - 1)) "$total"; do
  expect_failure "bake_write_$n" "$B" "write:$n" "$ENOSPC" "$B/marble[^ :]*" -- "$VDBAKE" bake "$RECIPE" -o "$B" --force "${SMALL[@]}"
done
expect_failure bake_flush "$B" flush "$ENOSPC" "$B/marble[^ :]*" -- "$VDBAKE" bake "$RECIPE" -o "$B" --force "${SMALL[@]}"
# The fifth fsync/close is the .vdb's (after two previews' EXR and PNG): the preview files were
# complete, but nothing may be renamed while the .vdb failed.
for step in fsync close; do
  for n in 1 5; do
    path="$B/marble_slice0_z\.exr"; [ $n = 5 ] && path="$B/marble\.vdb"
    expect_failure "bake_${step}_$n" "$B" "$step:$n" "$EIO" "$path" -- "$VDBAKE" bake "$RECIPE" -o "$B" --force "${SMALL[@]}"
  done
done
expect_failure bake_rename "$B" rename "$EIO" "$B/marble[^ :]*" -- "$VDBAKE" bake "$RECIPE" -o "$B" --force "${SMALL[@]}"
# After the renames, a failed directory fsync is still reported (the files may not survive a crash).
(cd "$B" && VDBAKE_FAULT=dirsync "$VDBAKE" bake "$RECIPE" -o "$B" --force "${SMALL[@]}" >/dev/null 2>"$WORK/err")
status=$?
if [ $status -eq 1 ] && grep -q "syncing its directory: $EIO" "$WORK/err"; then ok bake_dirsync
else fail bake_dirsync "exit $status: $(cat "$WORK/err")"; fi
# --no-fsync skips fsync and the directory sync (the hook never fires), never the write checks.
if (VDBAKE_FAULT=fsync "$VDBAKE" bake "$RECIPE" -o "$B" --force --no-fsync "${SMALL[@]}" >/dev/null 2>"$WORK/err") &&
   (VDBAKE_FAULT=dirsync "$VDBAKE" bake "$RECIPE" -o "$B" --force --no-fsync "${SMALL[@]}" >/dev/null 2>>"$WORK/err"); then
  ok bake_no_fsync_skips_syncs
else fail bake_no_fsync_skips_syncs "$(cat "$WORK/err")"; fi
expect_failure bake_no_fsync_still_checks_writes "$B" write:3 "$ENOSPC" "$B/marble[^ :]*" -- "$VDBAKE" bake "$RECIPE" -o "$B" --force --no-fsync "${SMALL[@]}"
# A mistyped hook must not pass silently.
(VDBAKE_FAULT=wrte:2 "$VDBAKE" bake "$RECIPE" -o "$WORK/typo" "${SMALL[@]}" >/dev/null 2>"$WORK/err")
status=$?
if [ $status -eq 1 ] && grep -q "VDBAKE_FAULT=wrte:2: expected" "$WORK/err"; then ok fault_spec_checked
else fail fault_spec_checked "exit $status: $(cat "$WORK/err")"; fi

# --- slice: the EXR and PNG are one set ---
S=$WORK/slice
mkdir -p "$S"
VDB=$WORK/fresh/marble.vdb
"$VDBAKE" slice "$VDB" --grid density --axis y -o "$S/s.exr" --png "$S/s.png" >/dev/null 2>&1 || fail slice_setup "earlier slice failed"
SLICE=("$VDBAKE" slice "$VDB" --grid color --axis z -o "$S/s.exr" --png "$S/s.png")
for n in 1 2 3; do
  expect_failure "slice_write_$n" "$S" "write:$n" "$ENOSPC" "$S/s\.(exr|png)" -- "${SLICE[@]}"
done
expect_failure slice_flush "$S" flush "$ENOSPC" "$S/s.exr" -- "${SLICE[@]}"
# The PNG's fsync (the second): its EXR was complete but must not replace the earlier one.
expect_failure slice_fsync_png "$S" fsync:2 "$EIO" "$S/s.png" -- "${SLICE[@]}"
expect_failure slice_close "$S" close "$EIO" "$S/s.exr" -- "${SLICE[@]}"
expect_failure slice_rename "$S" rename "$EIO" "$S/s.exr" -- "${SLICE[@]}"

# --- levelset ---
L=$WORK/levelset
mkdir -p "$L"
MESH=$SRC/recipes/assets/torus.obj
"$VDBAKE" levelset "$MESH" -o "$L/t.vdb" --voxel-size 0.05 >/dev/null 2>&1 || fail levelset_setup "earlier levelset failed"
LEVELSET=("$VDBAKE" levelset "$MESH" -o "$L/t.vdb" --voxel-size 0.02)
for n in 1 2 3; do
  expect_failure "levelset_write_$n" "$L" "write:$n" "$ENOSPC" "$L/t.vdb" -- "${LEVELSET[@]}"
done
for step in flush fsync close rename; do
  cause=$EIO; [ $step = flush ] && cause=$ENOSPC
  expect_failure "levelset_$step" "$L" "$step" "$cause" "$L/t.vdb" -- "${LEVELSET[@]}"
done

# --- special output files: written in place, never replaced ---
"$VDBAKE" slice "$VDB" --grid density -o "$WORK/regular.exr" >/dev/null 2>&1
# Through a pipe (/dev/stdout is then a FIFO: written in place, the summary on stderr).
"$VDBAKE" slice "$VDB" --grid density -o /dev/stdout 2>"$WORK/err" | cat >"$WORK/stdout.bin"
if [ "${PIPESTATUS[0]}" -eq 0 ] && cmp -s "$WORK/stdout.bin" "$WORK/regular.exr"; then
  ok slice_to_dev_stdout
else fail slice_to_dev_stdout "$(cat "$WORK/err")"; fi
mkfifo "$WORK/fifo"
cat "$WORK/fifo" >"$WORK/fifo.bin" &
reader=$!
if "$VDBAKE" slice "$VDB" --grid density -o "$WORK/fifo" >/dev/null 2>"$WORK/err" && wait $reader &&
   cmp -s "$WORK/fifo.bin" "$WORK/regular.exr" && [ -p "$WORK/fifo" ]; then
  ok slice_to_fifo
else fail slice_to_fifo "$(cat "$WORK/err")"; fi
if [ -c /dev/full ]; then
  "$VDBAKE" slice "$VDB" --grid density -o /dev/full >/dev/null 2>"$WORK/err"
  status=$?
  if [ $status -eq 1 ] && grep -q "^error: cannot write /dev/full: $ENOSPC" "$WORK/err" && [ -c /dev/full ]; then
    ok slice_to_dev_full
  else fail slice_to_dev_full "exit $status, /dev/full $(stat -c %F /dev/full): $(cat "$WORK/err")"; fi
fi

echo "$PASSED passed, $FAILED failed"
[ "$FAILED" -eq 0 ]
