#!/usr/bin/env bash
# Hostile sizes and files end to end: dry runs of domains far larger than memory, a huge real
# bake, NaN-ish --region text, region bakes beside a full bake, degenerate meshes, tiny voxel
# sizes and damaged .vdb files (truncated at many offsets, bytes flipped).
#
#   tests/cli_limits.sh VDBAKE_BINARY
#
# Every failing case asserts the exit status, no crash (status < 128, no timeout), exactly one
# `error:` line on stderr matching what it must name, and (where it matters) a time bound far
# above the expected fraction of a second: a hang or a per-leaf loop fails it.
set -u

if [ $# -ne 1 ] || [ ! -x "$1" ]; then
  echo "usage: $0 VDBAKE_BINARY" >&2
  exit 2
fi
VDBAKE=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
SRC=$(cd "$(dirname "$0")/.." && pwd)
TORUS=$SRC/recipes/assets/torus.vdb
[ -f "$TORUS" ] || { echo "missing $TORUS" >&2; exit 2; }

WORK=$(mktemp -d "${TMPDIR:-/tmp}/vdbake_limits.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
cd "$WORK" || exit 2
PASSED=0
FAILED=0

# run LIMIT_SECONDS ARGS...: sets STATUS, OUT, ERR, TOOK (seconds).
run() {
  local limit=$1; shift
  local t0 t1
  t0=$(date +%s.%N)
  timeout "$limit" "$VDBAKE" "$@" >"$WORK/stdout" 2>"$WORK/stderr"
  STATUS=$?
  t1=$(date +%s.%N)
  TOOK=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }')
  OUT=$(cat "$WORK/stdout")
  ERR=$(cat "$WORK/stderr")
}

report() {  # report NAME PROBLEM (empty: pass)
  if [ -z "$2" ]; then PASSED=$((PASSED + 1)); echo "PASS $1"
  else FAILED=$((FAILED + 1)); echo "FAIL $1: $2"; fi
}

# expect_error NAME STATUS REGEX LIMIT ARGS...: fails with STATUS, one error line matching REGEX.
expect_error() {
  local name=$1 want=$2 regex=$3 limit=$4; shift 4
  run "$limit" "$@"
  local problem="" lines
  lines=$(printf '%s\n' "$ERR" | grep -c 'error:')
  if [ "$STATUS" -eq 124 ]; then problem="timed out after ${limit} s"
  elif [ "$STATUS" -ge 128 ]; then problem="crashed (status $STATUS): $ERR"
  elif [ "$STATUS" -ne "$want" ]; then problem="exit $STATUS, expected $want: $(printf '%s' "$ERR" | head -c 300)"
  elif [ "$lines" -ne 1 ]; then problem="$lines error lines: $(printf '%s' "$ERR" | tr '\n' '|' | head -c 300)"
  elif ! printf '%s\n' "$ERR" | grep 'error:' | grep -Eq -- "$regex"; then problem="error does not match /$regex/: $ERR"
  elif [ "$(printf '%s' "$ERR" | grep 'error:' | wc -c)" -gt 400 ]; then problem="error line longer than 400 characters"
  fi
  report "$name" "$problem"
}

# A recipe: a ball of radius 100 (or all-active noise) in a cube of SIZE voxels per axis.
ball_recipe() {
  cat <<TOML
name = "ball"
[domain]
min = [0, 0, 0]
max = [$1, $1, $1]
voxel_size = 1
[fields.ball]
type = "shape"
center = [700, 300, 500]
radius = 100
falloff = 10
[grids.density]
field = "ball"
threshold = 0.1
TOML
}
fog_recipe() {
  cat <<TOML
name = "fog"
[domain]
min = [0, 0, 0]
max = [$1, $1, $1]
voxel_size = $2
[fields.n]
type = "turbulence"
basis = "perlin"
octaves = 3
[grids.density]
field = "n"
threshold = 0.1
[[preview]]
axis = "z"
TOML
}
ball_recipe 1024 >ball_small.toml
ball_recipe 1e5 >ball_1e15.toml
fog_recipe 1e3 1e-2 >fog_1e15.toml     # 1e5^3 voxels, every leaf may be active
fog_recipe 1e3 1e-4 >fog_1e21.toml     # 1e7^3
fog_recipe 3e5 1e-4 >fog_range.toml    # 3e9 voxels per axis: past the 32-bit index range
fog_recipe 1 0.125 >small.toml         # 8^3 voxels: real bakes

# ---- dry runs count, never allocate per leaf; and tell the truth about the memory refusal ---------

# refused_dry_run_problem: a dry run of a bake too big for memory counts on stdout like any other,
# then says in its last line (one error line on stderr) that bake refuses it, and exits 2 like it.
refused_dry_run_problem() {
  if [ "$STATUS" -ne 2 ]; then echo "exit $STATUS, expected 2 (bake refuses it): $ERR"
  elif [ "$(printf '%s\n' "$ERR" | grep -c 'error:')" -ne 1 ]; then echo "expected one error line: $ERR"
  elif ! printf '%s\n' "$ERR" | tail -n 1 | grep -Eq 'error: .*memory limit.*bake refuses it \(dry run: nothing baked\)$'; then
    echo "the last line does not say bake refuses it: $ERR"
  fi
}

run 30 bake ball_small.toml --dry-run
small_count=$(printf '%s\n' "$OUT" | sed -n 's/.*the bounds leave exactly \([0-9]*\) of.*/\1/p')
run 10 bake ball_1e15.toml --dry-run
huge_count=$(printf '%s\n' "$OUT" | sed -n 's/.*the bounds leave exactly \([0-9]*\) of 1953125000000 leaves.*/\1/p')
problem=$(refused_dry_run_problem)
if [ -n "$problem" ]; then :
elif [ -z "$small_count" ] || [ "$small_count" = 0 ] || [ "$huge_count" != "$small_count" ]; then
  problem="the 1e15-voxel ball should count exactly the 1024^3 ball's $small_count leaves: $OUT"
elif awk -v t="$TOOK" 'BEGIN { exit !(t > 5) }'; then problem="took $TOOK s"; fi
report dry_run_sparse_1e15_voxels_counts_exactly "$problem"

for size in 1e15 1e21; do
  run 10 bake fog_$size.toml --dry-run
  problem=$(refused_dry_run_problem)
  if [ -n "$problem" ]; then :
  elif ! printf '%s\n' "$OUT" | grep -q "(${size/e/e+}); the bounds leave at most"; then problem="no upper bound reported: $OUT"
  elif awk -v t="$TOOK" 'BEGIN { exit !(t > 5) }'; then problem="took $TOOK s"; fi
  report "dry_run_all_active_${size}_voxels_bounds_arithmetically" "$problem"
done
# A dry run that fits says nothing of memory and exits 0; under a small --max-memory, the same
# recipe's dry run is refused like its bake (and with --parts, when its largest part is).
run 30 bake ball_small.toml --dry-run --max-memory 1T
problem=""
if [ "$STATUS" -ne 0 ] || printf '%s\n' "$ERR" | grep -q 'error:'; then problem="exit $STATUS: $ERR"; fi
report dry_run_that_fits_exits_0 "$problem"
run 30 bake ball_small.toml --dry-run --max-memory 1M
report dry_run_over_max_memory_refused "$(refused_dry_run_problem)"
run 30 bake ball_small.toml --dry-run --parts 8 --max-memory 1M
problem=$(refused_dry_run_problem)
if [ -z "$problem" ] && ! printf '%s\n' "$OUT" | grep -q 'largest: part'; then problem="no parts dry run on stdout: $OUT"; fi
report dry_run_parts_over_max_memory_refused "$problem"

expect_error dry_run_past_the_index_range 2 'fog_range.toml:.*fit a VDB index' 10 bake fog_range.toml --dry-run
mkdir -p huge_out
expect_error huge_real_bake_refused_by_the_memory_check 2 'fog_1e15.toml:.*memory limit' 5 bake fog_1e15.toml -o huge_out
[ -z "$(ls -A huge_out)" ]; report huge_real_bake_writes_nothing "$([ -z "$(ls -A huge_out)" ] || echo "wrote $(ls huge_out)")"

# ---- --region: one parser, finite numbers only; its own file -----------------------------------

for region in 'nan,0,0,1,1,1' '0,0,0,NaN,1,1' '0,0,-nan,1,1,1' '0,0,0,inf,1,1' '-Infinity,0,0,1,1,1' \
              '0,0,0,1e999,1,1' 'nan(1),0,0,1,1,1' '0,0,0,1,1,1x' '0,0,0,1,1' '0,0,0,1,1,1,1' '0,,0,1,1,1'; do
  expect_error "bake_region_${region}" 2 '--region' 10 bake small.toml -o region_out --region "$region"
  expect_error "tradeoff_region_${region}" 2 '--region' 10 tradeoff small.toml -o region_out --region "$region"
done
[ ! -e region_out/fog.vdb ]; report nan_regions_write_nothing "$([ -e region_out/fog.vdb ] && echo 'wrote fog.vdb')"

run 60 bake small.toml -o full_out
full_sum=$(md5sum <full_out/fog.vdb)
run 60 bake small.toml -o full_out --region 0,0,0,0.5,0.5,0.5
problem=""
if [ "$STATUS" -ne 0 ]; then problem="region bake failed: $ERR"
elif [ ! -f full_out/fog.region.vdb ]; then problem="no fog.region.vdb: $(ls full_out)"
elif [ "$(md5sum <full_out/fog.vdb)" != "$full_sum" ]; then problem="the region bake changed fog.vdb"; fi
report region_bake_writes_NAME.region.vdb_and_leaves_NAME.vdb "$problem"
run 60 bake small.toml -o full_out --region 0,0,0,0.25,0.25,0.25
problem=""
if printf '%s\n' "$OUT" | grep -q 'up to date'; then problem="another region counted as up to date: $OUT"
elif [ "$(md5sum <full_out/fog.vdb)" != "$full_sum" ]; then problem="the region bake changed fog.vdb"; fi
report a_different_region_is_baked_again "$problem"

# ---- meshes: bounded before the conversion starts ----------------------------------------------

# A tetrahedron a million units long and a thousandth thick: little area, a long band.
printf 'v 0 0 0\nv 1000000 0 0\nv 0 0.001 0\nv 0 0 0.001\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n' >needle.obj
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n' >tetra.obj
expect_error levelset_needle_refused 2 'narrow band may hold up to .* voxels, more than the limit' 10 \
  levelset needle.obj -o needle.vdb --voxel-size 0.01
cat >needle.toml <<'TOML'
name = "needle"
[domain]
min = [0, 0, 0]
max = [1, 1, 1]
voxel_size = 0.01
[fields.m]
type = "mesh"
file = "needle.obj"
[grids.density]
field = "m"
threshold = 0.5
TOML
expect_error bake_needle_mask_refused 2 'needle.toml:[0-9]+:[0-9]+: .*narrow band' 10 bake needle.toml -o needle_out
expect_error levelset_beyond_the_index_range 2 'fit a VDB index' 5 levelset tetra.obj -o t.vdb --voxel-size 1 --scale 1e12
expect_error levelset_tiny_voxel_size 2 '--voxel-size 1e-9: must be between' 5 levelset tetra.obj -o t.vdb --voxel-size 1e-9
expect_error levelset_zero_voxel_size 2 '--voxel-size 0: must be between' 5 levelset tetra.obj -o t.vdb --voxel-size 0
expect_error levelset_300_digit_voxel_size 2 '--voxel-size 1000.*\.\.\.: must be between' 5 \
  levelset tetra.obj -o t.vdb --voxel-size "1$(printf '0%.0s' $(seq 300))"
expect_error levelset_zero_scale 2 '--scale 0: must be between' 5 levelset tetra.obj -o t.vdb --voxel-size 0.1 --scale 0
sed -e 's/needle.obj/tetra.obj/' -e 's/^file = .*/&\nvoxel_size = 1e-9/' needle.toml >tiny_mesh.toml
expect_error mesh_mask_tiny_voxel_size 2 'tiny_mesh.toml:[0-9]+:[0-9]+: .*voxel_size' 5 bake tiny_mesh.toml -o tiny_out

# ---- damaged .vdb files: one line, exit 1, never a crash ---------------------------------------

size=$(stat -c %s "$TORUS")
head -c 8 "$TORUS" >magic_only.vdb
expect_error info_magic_only_file 1 'magic_only.vdb: damaged .vdb file' 10 info magic_only.vdb
: >empty.vdb
expect_error info_empty_file 1 'empty.vdb: damaged .vdb file' 10 info empty.vdb
for cut in 1 12 20 40 56 57 60 64 70 100 300 1000 5000 20000 60000 120000 $((size / 2)) $((size - 100)) $((size - 1)); do
  head -c "$cut" "$TORUS" >cut.vdb
  expect_error "info_truncated_at_$cut" 1 'cut.vdb: damaged .vdb file' 10 info cut.vdb
done
for cut in 50 3000 $((size - 1)); do
  head -c "$cut" "$TORUS" >cut.vdb
  expect_error "slice_truncated_at_$cut" 1 'cut.vdb: damaged .vdb file' 10 slice cut.vdb --grid surface -o s.exr
  cat >mask.toml <<'TOML'
name = "masked"
[domain]
min = [-1, -1, -1]
max = [1, 1, 1]
voxel_size = 0.1
[fields.ring]
type = "level_set"
file = "cut.vdb"
[grids.density]
field = "ring"
threshold = 0.5
TOML
  expect_error "level_set_mask_truncated_at_$cut" 2 'mask.toml:[0-9]+:[0-9]+: .*cut.vdb: damaged .vdb file' 10 \
    bake mask.toml -o mask_out
done

# Flips: the magic, the version and the grid-offsets flag (and the UUID, 0x80 making it non-hex)
# must be refused; a flip anywhere else may leave a readable file, but never a crash or a
# second line.
flip() {  # flip OFFSET MASK: torus.vdb with one byte XORed into flipped.vdb
  python3 - "$TORUS" "$1" "$2" <<'PY'
import sys
data = bytearray(open(sys.argv[1], 'rb').read())
data[int(sys.argv[2])] ^= int(sys.argv[3], 0)
open('flipped.vdb', 'wb').write(data)
PY
}
for offset in 0 3 7 8 10 11 20 21 30 45 56; do
  flip "$offset" 0x80
  expect_error "info_header_flip_at_$offset" 1 'flipped.vdb: damaged .vdb file' 10 info flipped.vdb --no-recipe
done
mask=0x01
for offset in 57 58 61 62 66 70 90 120 200 400 1000 3000 9000 30000 90000 150000 $((size - 2)); do
  mask=$([ "$mask" = 0x01 ] && echo 0xff || echo 0x01)  # alternate a low-bit and a whole-byte flip
  {
    flip "$offset" "$mask"
    run 20 info flipped.vdb --no-recipe
    problem=""
    lines=$(printf '%s\n' "$ERR" | grep -c 'error:')
    if [ "$STATUS" -ge 124 ]; then problem="crashed or hung (status $STATUS)"
    elif [ "$STATUS" -ne 0 ] && { [ "$STATUS" -ne 1 ] || [ "$lines" -ne 1 ]; }; then
      problem="exit $STATUS with $lines error lines: $(printf '%s' "$ERR" | tr '\n' '|' | head -c 300)"
    fi
    report "info_flip_${mask}_at_$offset" "$problem"
  }
done

echo "$PASSED passed, $FAILED failed"
[ "$FAILED" -eq 0 ]
