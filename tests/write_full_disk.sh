#!/usr/bin/env bash
# A bake into a file system too small for it: a 2 MiB tmpfs holding an earlier good small bake.
# The bake must exit 1 with "No space left on device" naming the .vdb, leave the earlier .vdb and
# previews byte-identical and no temporary behind. Needs root (mount); elsewhere it exits 77,
# which ctest reports as skipped (SKIP_RETURN_CODE), never as passed; under CI, where it runs as
# root, a mount that fails is a failure (tests/service_skip.sh).
#
#   tests/write_full_disk.sh VDBAKE_BINARY SOURCE_DIR
set -u
if [ $# -ne 2 ] || [ ! -x "$1" ]; then echo "usage: $0 VDBAKE_BINARY SOURCE_DIR" >&2; exit 2; fi
VDBAKE=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
SRC=$(cd "$2" && pwd)
# shellcheck source=tests/service_skip.sh
. "$SRC/tests/service_skip.sh"
WORK=$(mktemp -d "${TMPDIR:-/tmp}/vdbake_full.XXXXXX")
DISK=$WORK/disk
mkdir -p "$DISK"
cleanup() { mountpoint -q "$DISK" && umount "$DISK"; rm -rf "$WORK"; }
trap cleanup EXIT
if [ "$(id -u)" -ne 0 ]; then skip_or_fail write_full_disk "mounting a small tmpfs needs root"; fi
if ! mount -t tmpfs -o size=2M tmpfs "$DISK" 2>"$WORK/mount.err"; then
  skip_or_fail write_full_disk "cannot mount a tmpfs here: $(cat "$WORK/mount.err")"
fi

RECIPE=$SRC/recipes/marble.toml
# The earlier good bake, small (20^3 voxels), copied onto the small disk.
"$VDBAKE" bake "$RECIPE" -o "$WORK/good" --set domain.voxel_size=0.1 --threads 2 >/dev/null 2>&1 || { echo "FAIL: setup bake"; exit 1; }
cp -p "$WORK/good"/* "$DISK"/
snapshot() { (cd "$1" && find . -type f -print0 | sort -z | xargs -0 -r sha256sum); }
BEFORE=$(snapshot "$DISK")

# 100^3 voxels of marble density and color: several MiB compressed, more than the disk holds.
"$VDBAKE" bake "$RECIPE" -o "$DISK" --set domain.voxel_size=0.02 --threads 2 >"$WORK/out" 2>"$WORK/err"
status=$?
AFTER=$(snapshot "$DISK")
FAILED=0
fail() { FAILED=1; echo "FAIL: $*"; }
[ $status -eq 1 ] || fail "exit $status, expected 1"
[ "$(grep -c '^error:' "$WORK/err")" -eq 1 ] || fail "expected one error line: $(cat "$WORK/err")"
grep -q "^error: cannot write $DISK/marble[^ :]*: No space left on device" "$WORK/err" || fail "message: $(cat "$WORK/err")"
grep -q '\.tmp\.' "$WORK/err" && fail "the message names a temporary: $(cat "$WORK/err")"
grep -q '^  wrote' "$WORK/out" && fail "claims to have written: $(cat "$WORK/out")"
[ "$BEFORE" = "$AFTER" ] || fail "files changed or left: $(ls -A "$DISK" | tr '\n' ' ')"
# The earlier bake still reads.
"$VDBAKE" info "$DISK/marble.vdb" >/dev/null 2>&1 || fail "the earlier .vdb no longer reads"
[ $FAILED -eq 0 ] && echo "PASS: full disk: exit 1, \"$(cat "$WORK/err")\", earlier files intact, no temporary"
exit $FAILED
