#!/usr/bin/env bash
# End-to-end checks of the vdbake binary on bad input and failing I/O.
#
#   tests/cli_bad_input.sh VDBAKE_BINARY
#
# Every failing case asserts: the exit status (2 bad input, 1 I/O or runtime failure), that it is
# not a crash (status < 128), that stderr has exactly one `error:` line and that it names the
# problem, and that nothing was written (no .vdb, no previews, no temporary files). A good bake
# must survive failed bakes of the same name byte for byte. Prints one line per case; exits 1
# when any case failed.
set -u

if [ $# -ne 1 ] || [ ! -x "$1" ]; then
  echo "usage: $0 VDBAKE_BINARY" >&2
  exit 2
fi
VDBAKE=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
SRC=$(cd "$(dirname "$0")/.." && pwd)
MARBLE=$SRC/recipes/marble.toml
[ -f "$MARBLE" ] || { echo "missing $MARBLE" >&2; exit 2; }

WORK=$(mktemp -d "${TMPDIR:-/tmp}/vdbake_cli.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
INPUTS=$WORK/inputs
mkdir -p "$INPUTS"

PASSED=0
FAILED=0
CASE_ERRORS=()

pass() { PASSED=$((PASSED + 1)); echo "PASS $1"; }
fail_case() {
  FAILED=$((FAILED + 1))
  local name=$1; shift
  echo "FAIL $name: $*"
}

# Runs the binary in directory $1 with the remaining arguments; sets STATUS, OUT, ERR, SECONDS_TAKEN.
run_in() {
  local dir=$1; shift
  local t0 t1
  t0=$(date +%s.%N)
  (cd "$dir" && timeout 120 "$VDBAKE" "$@" >"$WORK/stdout" 2>"$WORK/stderr")
  STATUS=$?
  t1=$(date +%s.%N)
  SECONDS_TAKEN=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }')
  OUT=$(cat "$WORK/stdout")
  ERR=$(cat "$WORK/stderr")
}

# Lists every file under $1 with its checksum, so "nothing written" can be checked.
snapshot() {
  (cd "$1" && find . -mindepth 1 -printf '%p %y\n' | sort && find . -type f -exec md5sum {} + | sort)
}

# Checks the common properties of a failed run; appends problems to CASE_ERRORS.
#   check_failure EXPECTED_STATUS ERROR_REGEX
check_failure() {
  local expected=$1 regex=$2
  if [ "$STATUS" -ge 128 ]; then CASE_ERRORS+=("crashed or timed out (status $STATUS)"); fi
  if [ "$STATUS" -ne "$expected" ]; then CASE_ERRORS+=("exit status $STATUS, expected $expected"); fi
  local count
  count=$(printf '%s\n' "$ERR" | grep -c 'error:')
  if [ "$count" -ne 1 ]; then
    CASE_ERRORS+=("stderr has $count \`error:\` lines, expected 1; stderr: $(printf '%s' "$ERR" | tr '\n' '|')")
  elif ! printf '%s\n' "$ERR" | grep 'error:' | grep -Eq -- "$regex"; then
    CASE_ERRORS+=("error line does not match /$regex/: $(printf '%s\n' "$ERR" | grep 'error:')")
  fi
  if printf '%s\n' "$OUT" | grep -q '^baked '; then CASE_ERRORS+=("stdout claims a bake: $OUT"); fi
}

finish_case() {
  local name=$1
  if [ ${#CASE_ERRORS[@]} -eq 0 ]; then
    pass "$name"
  else
    local joined
    joined=$(printf '%s; ' "${CASE_ERRORS[@]}")
    fail_case "$name" "${joined%; }"
  fi
  CASE_ERRORS=()
}

# A case that must fail with nothing written in its (fresh) working directory.
#   bad_case NAME EXPECTED_STATUS ERROR_REGEX [--setup 'shell commands'] -- ARGS...
bad_case() {
  local name=$1 expected=$2 regex=$3; shift 3
  local setup=""
  if [ "${1:-}" = "--setup" ]; then setup=$2; shift 2; fi
  [ "${1:-}" = "--" ] && shift
  local dir=$WORK/case_$name
  mkdir -p "$dir"
  if [ -n "$setup" ]; then (cd "$dir" && eval "$setup"); fi
  local before after
  before=$(snapshot "$dir")
  run_in "$dir" "$@"
  after=$(snapshot "$dir")
  check_failure "$expected" "$regex"
  if [ "$before" != "$after" ]; then
    CASE_ERRORS+=("files changed in the working directory: $(diff <(echo "$before") <(echo "$after") | grep '^[<>]' | tr '\n' '|')")
  fi
  finish_case "$name"
}

# ---- recipes ------------------------------------------------------------------------------------

# A small valid recipe; the tests edit copies of it. Line 13 is `octaves = 3`, its value at col 11.
cat >"$INPUTS/good.toml" <<'EOF'
name = "cube"
seed = 1

[domain]
min = [0, 0, 0]
max = [1, 1, 1]
voxel_size = 0.125

[fields.turb]
type = "turbulence"
basis = "perlin"
frequency = 2.0
octaves = 3

[grids.density]
field = "turb"
threshold = 0.1

[[preview]]
axis = "z"
EOF

sed 's/^octaves = 3$/octaves = 65/' "$INPUTS/good.toml" >"$INPUTS/bad_octaves.toml"
sed 's/^octaves = 3$/octave = 3/' "$INPUTS/good.toml" >"$INPUTS/bad_key.toml"
sed 's/^max = \[1, 1, 1\]$/max = [1, 1, 1/' "$INPUTS/good.toml" >"$INPUTS/bad_syntax.toml"
sed 's/^type = "turbulence"$/type = "turbulance"/' "$INPUTS/good.toml" >"$INPUTS/bad_type.toml"
sed -e 's/^voxel_size = 0.125$/voxel_size = 1e-4/' -e 's/^max = \[1, 1, 1\]$/max = [10, 10, 10]/' "$INPUTS/good.toml" >"$INPUTS/huge.toml"
sed 's/^voxel_size = 0.125$/voxel_size = nan/' "$INPUTS/good.toml" >"$INPUTS/bad_nan.toml"
printf 'name = "marble"\nseed = = 7\n' >"$INPUTS/marble_broken.toml"

# ---- bad input: exit 2 -------------------------------------------------------------------------

bad_case recipe_out_of_range 2 'bad_octaves\.toml:13:11: fields\.turb\.octaves = 65 is out of range \[0, 64\]' \
  -- bake "$INPUTS/bad_octaves.toml" -o out
bad_case recipe_unknown_key 2 "bad_key\.toml:13:1: unknown key \`octave\` .*did you mean \`octaves\`" \
  -- bake "$INPUTS/bad_key.toml" -o out
bad_case recipe_toml_syntax 2 'bad_syntax\.toml:[0-9]+:[0-9]+: ' \
  -- bake "$INPUTS/bad_syntax.toml" -o out
bad_case recipe_unknown_type 2 "bad_type\.toml:10:8: unknown field type \`turbulance\` \(did you mean \`turbulence\`\?\)" \
  -- bake "$INPUTS/bad_type.toml" -o out
bad_case recipe_nan 2 'bad_nan\.toml:7:14: domain\.voxel_size must be finite' \
  -- bake "$INPUTS/bad_nan.toml" -o out
bad_case set_unknown_key 2 "--set domain\.voxel_sise=0\.1: unknown key \`voxel_sise\` in \[domain\] \(did you mean \`voxel_size\`\?\)" \
  -- bake "$INPUTS/good.toml" -o out --set domain.voxel_sise=0.1
bad_case set_missing_table 2 "--set domian\.voxel_size=0\.1: the recipe has no \`domian\` \(did you mean \`domain\`\?\)" \
  -- bake "$INPUTS/good.toml" -o out --set domian.voxel_size=0.1
bad_case set_bad_value 2 '--set fields\.turb\.octaves=65: fields\.turb\.octaves = 65 is out of range' \
  -- bake "$INPUTS/good.toml" -o out --set fields.turb.octaves=65
bad_case set_without_equals 2 '--set domain\.voxel_size: expected key=value' \
  -- bake "$INPUTS/good.toml" -o out --set domain.voxel_size
bad_case set_huge_array_index 2 '--set preview\.99999999999999999999\.at=0: ' \
  -- bake "$INPUTS/good.toml" -o out --set preview.99999999999999999999.at=0
bad_case missing_recipe 2 'no_such\.toml: cannot read the recipe file \(No such file or directory\)' \
  -- bake no_such.toml -o out
bad_case bad_flag 2 '--bogus' \
  -- bake "$INPUTS/good.toml" -o out --bogus
bad_case bad_threads 2 'threads' \
  -- bake "$INPUTS/good.toml" -o out --threads -1
bad_case no_subcommand 2 'subcommand' \
  --
bad_case bad_max_memory 2 '--max-memory lots: expected a size like' \
  -- bake "$INPUTS/good.toml" -o out --max-memory lots
bad_case max_memory_too_small 2 'this bake may need up to .*the memory limit is 1\.0 KiB.*--max-memory' \
  -- bake "$INPUTS/good.toml" -o out --max-memory 1K
bad_case info_missing_file 2 'missing\.vdb: no such file' \
  -- info missing.vdb

# Too large for memory: refused from the estimate, quickly, before anything is allocated or written.
bad_case domain_too_large 2 'huge\.toml:4:1: this bake may need up to [0-9.]+ [KMGTPE]iB \(100000 x 100000 x 100000 voxels, 1 grids\) but the memory limit is .*--max-memory' \
  -- bake "$INPUTS/huge.toml" -o out
if awk -v s="$SECONDS_TAKEN" 'BEGIN { exit !(s < 5) }'; then
  pass domain_too_large_is_quick
else
  fail_case domain_too_large_is_quick "took $SECONDS_TAKEN s to refuse"
fi

# Extreme values at the recipe boundary (issue #5): refused with file:line:col before anything is
# baked. Line 13 is `octaves = 3`; each case replaces it by one parameter (value at col 14 for
# `lacunarity = `, col 8 for `gain = `, col 5 for `H = `, ...). NaN and infinities in every kind of
# number: recipe_test (NanAndInfinityAreRejectedEverywhere) and recipe_nan above.
extreme_case() {  # extreme_case NAME LINE REGEX
  local name=$1 line=$2 regex=$3
  sed "s/^octaves = 3\$/$line/" "$INPUTS/good.toml" >"$INPUTS/$name.toml"
  bad_case "$name" 2 "$name\.toml:13:$regex" -- bake "$INPUTS/$name.toml" -o out
}
extreme_case extreme_lacunarity_zero 'lacunarity = 0' '14: fields\.turb\.lacunarity = 0 is out of range \[1, 16\]'
extreme_case extreme_lacunarity_below_one 'lacunarity = 0.9' '14: fields\.turb\.lacunarity = 0\.9 is out of range \[1, 16\]'
extreme_case extreme_gain_negative 'gain = -0.5' '8: fields\.turb\.gain = -0\.5 is out of range \[0, 2\]'
extreme_case extreme_h_below_limit 'H = -3' '5: fields\.turb\.H = -3 is out of range \[-2, 4\]'
extreme_case extreme_octaves_fractional_beyond 'octaves = 64.5' '11: fields\.turb\.octaves = 64\.5 is out of range \[0, 64\]'
# The other kinds' edges: multifractal offset, Worley jitter, warp amplitude (their own lines).
printf '[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\nvoxel_size = 0.25\n[fields.m]\ntype = "ridged_multifractal"\noffset = 11\n[grids.density]\nfield = "m"\n' >"$INPUTS/extreme_offset.toml"
bad_case extreme_offset_large 2 'extreme_offset\.toml:7:10: fields\.m\.offset = 11 is out of range \[-10, 10\]' \
  -- bake "$INPUTS/extreme_offset.toml" -o out
printf '[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\nvoxel_size = 0.25\n[fields.w]\ntype = "worley"\njitter = 1.5\n[grids.density]\nfield = "w"\n' >"$INPUTS/extreme_jitter.toml"
bad_case extreme_jitter_above_one 2 'extreme_jitter\.toml:7:10: fields\.w\.jitter = 1\.5 is out of range \[0, 1\]' \
  -- bake "$INPUTS/extreme_jitter.toml" -o out
printf '[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\nvoxel_size = 0.25\n[fields.n]\ntype = "perlin"\n[fields.w]\ntype = "warp"\nsource = "n"\namplitude = 1e8\n[grids.density]\nfield = "w"\n' >"$INPUTS/extreme_warp.toml"
bad_case extreme_warp_amplitude 2 'extreme_warp\.toml:10:13: fields\.w\.amplitude = 100000000 is out of range \[-10000000, 10000000\]' \
  -- bake "$INPUTS/extreme_warp.toml" -o out
# 1e12 voxels (10^4 per axis): refused from the memory estimate, quickly.
sed 's/^voxel_size = 0.125$/voxel_size = 1e-4/' "$INPUTS/good.toml" >"$INPUTS/tera.toml"
bad_case domain_1e12_voxels 2 'tera\.toml:4:1: this bake may need up to [0-9.]+ [KMGTPE]iB \(10000 x 10000 x 10000 voxels, 1 grids\)' \
  -- bake "$INPUTS/tera.toml" -o out
bad_case precision_unknown 2 'precision' \
  -- bake "$INPUTS/good.toml" -o out --precision half
sed 's/^octaves = 3$/octaves = 3\n[quality]\nprecision = "quad"/' "$INPUTS/good.toml" >"$INPUTS/bad_precision.toml"
bad_case precision_unknown_in_recipe 2 'bad_precision\.toml:15:13: quality\.precision = "quad" is not one of: float, double' \
  -- bake "$INPUTS/bad_precision.toml" -o out

# Masks that read files: the error sits at the `file` (or `grid`) value, paths are relative to
# the recipe. Line 8 is `file = ...` (value at col 8), line 9 `grid = ...`.
mask_recipe() {  # mask_recipe NAME KIND FILE [GRID]
  {
    printf '[domain]\nmin = [-1, -1, -1]\nmax = [1, 1, 1]\nvoxel_size = 0.1\n\n[fields.m]\n'
    printf 'type = "%s"\nfile = "%s"\n' "$2" "$3"
    [ -n "${4:-}" ] && printf 'grid = "%s"\n' "$4"
    printf '\n[grids.density]\nfield = "m"\nthreshold = 0.5\n'
  } >"$INPUTS/$1.toml"
}
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n' >"$INPUTS/broken.obj"
printf 'ply\nformat binary_big_endian 1.0\nend_header\n' >"$INPUTS/big.ply"
mask_recipe mesh_missing mesh missing.obj
mask_recipe mesh_broken mesh broken.obj
mask_recipe mesh_big_endian mesh big.ply
mask_recipe level_set_not_vdb level_set broken.obj
mask_recipe level_set_fog level_set fog/cube.vdb
mask_recipe level_set_misspelt level_set fog/cube.vdb densty
"$VDBAKE" bake "$INPUTS/good.toml" -o "$INPUTS/fog" >/dev/null 2>&1  # a .vdb with only a fog volume
bad_case mesh_missing_file 2 "mesh_missing\.toml:8:8: fields\.m\.file: .*inputs/missing\.obj: cannot read the mesh \(No such file" \
  -- bake "$INPUTS/mesh_missing.toml" -o out
bad_case mesh_broken_obj 2 "mesh_broken\.toml:8:8: fields\.m\.file: .*inputs/broken\.obj:4: face vertex 7 does not exist \(the file has 3 vertices\)" \
  -- bake "$INPUTS/mesh_broken.toml" -o out
bad_case mesh_big_endian_ply 2 "mesh_big_endian\.toml:8:8: fields\.m\.file: .*big\.ply:2: binary big-endian PLY is not supported" \
  -- bake "$INPUTS/mesh_big_endian.toml" -o out
bad_case level_set_not_a_vdb 2 "level_set_not_vdb\.toml:8:8: fields\.m\.file: .*broken\.obj: not a readable \.vdb file" \
  -- bake "$INPUTS/level_set_not_vdb.toml" -o out
bad_case level_set_without_level_set 2 "level_set_fog\.toml:8:8: fields\.m\.file: .*cube\.vdb holds no float level set \(it holds \`density\` \(float, fog volume\)\)" \
  -- bake "$INPUTS/level_set_fog.toml" -o out
bad_case level_set_misspelt_grid 2 "level_set_misspelt\.toml:9:8: fields\.m\.grid: .*cube\.vdb has no grid \`densty\` \(did you mean \`density\`\?\)" \
  -- bake "$INPUTS/level_set_misspelt.toml" -o out
bad_case levelset_missing_mesh 2 'missing\.obj: cannot read the mesh \(No such file' \
  -- levelset missing.obj -o ls.vdb --voxel-size 0.1
bad_case levelset_bad_voxel_size 2 'voxel-size' \
  -- levelset "$SRC/recipes/assets/torus.obj" -o ls.vdb --voxel-size 0

# vdbake levelset writes a level set that a level_set mask reads back.
LSDIR=$WORK/levelset
mkdir -p "$LSDIR"
run_in "$LSDIR" levelset "$SRC/recipes/assets/torus.obj" -o ring.vdb --voxel-size 0.05 --half-width 3
[ "$STATUS" -eq 0 ] || CASE_ERRORS+=("exit status $STATUS: $ERR")
run_in "$LSDIR" info ring.vdb --no-recipe
printf '%s\n' "$OUT" | grep -Eq '^grid surface: float, class level set, [1-9][0-9]* active' || CASE_ERRORS+=("info: $OUT")
mask_recipe ring level_set ring.vdb
mv "$INPUTS/ring.toml" "$LSDIR/ring.toml"
run_in "$LSDIR" bake ring.toml -o out --set fields.m.falloff=0.1
[ "$STATUS" -eq 0 ] && printf '%s\n' "$OUT" | grep -q '^baked ring: ' || CASE_ERRORS+=("bake: status $STATUS, $OUT $ERR")
finish_case levelset_round_trip

# ---- I/O failures: exit 1 ----------------------------------------------------------------------

# A sequence writes each frame while the next bakes: a failed write (frame 2's path is a
# directory) still stops it with that error and exit 1, after frame 1's files are complete and
# before frame 3 is written; summaries come in frame order.
SEQ=$WORK/sequence
mkdir -p "$SEQ/out/flame_0002.vdb"
run_in "$SEQ" bake "$SRC/recipes/flame.toml" --frames 1-3 --set domain.voxel_size=0.05 -o out
[ "$STATUS" -eq 1 ] || CASE_ERRORS+=("exit status $STATUS, expected 1")
printf '%s\n' "$ERR" | grep -q 'cannot write out/flame_0002.vdb: it is a directory' || CASE_ERRORS+=("stderr: $ERR")
[ "$(printf '%s\n' "$OUT" | grep -c '^  wrote ')" -eq 1 ] && printf '%s\n' "$OUT" | grep -q 'wrote out/flame_0001.vdb' ||
  CASE_ERRORS+=("expected only frame 1's summary: $OUT")
"$VDBAKE" info "$SEQ/out/flame_0001.vdb" >/dev/null 2>&1 || CASE_ERRORS+=("frame 1 is not a readable .vdb")
[ ! -e "$SEQ/out/flame_0003.vdb" ] || CASE_ERRORS+=("frame 3 was written after the failure")
finish_case sequence_write_failure_stops_it


bad_case out_dir_in_proc 1 'cannot create directory /proc/forbidden' \
  -- bake "$INPUTS/good.toml" -o /proc/forbidden
bad_case out_dir_under_a_file 1 'cannot create directory a_file/sub: Not a directory' \
  --setup 'echo hello > a_file' \
  -- bake "$INPUTS/good.toml" -o a_file/sub
# The .vdb target is a directory: the rename fails, and the temporary file must not be left.
bad_case vdb_target_is_a_directory 1 'cannot write .*cube\.vdb: it is a directory' \
  --setup 'mkdir -p out/cube.vdb' \
  -- bake "$INPUTS/good.toml" -o out

# ---- good runs ---------------------------------------------------------------------------------

HELPDIR=$WORK/help
mkdir -p "$HELPDIR"
for sub in "" bake list info slice; do
  name=help${sub:+_$sub}
  if [ -z "$sub" ]; then run_in "$HELPDIR" --help; else run_in "$HELPDIR" "$sub" --help; fi
  if [ "$STATUS" -ne 0 ]; then CASE_ERRORS+=("exit status $STATUS"); fi
  if ! printf '%s\n' "$OUT" | grep -qi 'usage'; then CASE_ERRORS+=("no usage text on stdout"); fi
  if [ -n "$sub" ] && ! printf '%s\n' "$OUT" | grep -q -- "$sub"; then CASE_ERRORS+=("usage does not name $sub"); fi
  if printf '%s\n' "$ERR" | grep -q 'error:'; then CASE_ERRORS+=("stderr has an error: $ERR"); fi
  finish_case "$name"
done
if [ -n "$(ls -A "$HELPDIR")" ]; then fail_case help_writes_nothing "$(ls -A "$HELPDIR")"; else pass help_writes_nothing; fi

run_in "$HELPDIR" list
if [ "$STATUS" -ne 0 ]; then CASE_ERRORS+=("exit status $STATUS"); fi
for kind in perlin fbm turbulence marble wood expr constant; do
  printf '%s\n' "$OUT" | grep -qx "$kind" || CASE_ERRORS+=("no line \`$kind\`")
done
printf '%s\n' "$OUT" | grep -Eq '^ +octaves +float ' || CASE_ERRORS+=("no octaves parameter listed")
finish_case list

# A good bake, then failing bakes of the same name into the same directory: the .vdb (and its
# previews) must stay byte-identical, and no temporary file may appear.
KEEP=$WORK/keep
mkdir -p "$KEEP"
run_in "$KEEP" bake "$MARBLE" --set domain.voxel_size=0.1 -o out
if [ "$STATUS" -ne 0 ] || [ ! -s "$KEEP/out/marble.vdb" ]; then
  fail_case good_bake "status $STATUS, stderr: $ERR"
else
  [ -f "$KEEP/out/marble_slice0_z.exr" ] && [ -f "$KEEP/out/marble_slice0_z.png" ] &&
    [ -f "$KEEP/out/marble_slice1_x.exr" ] && [ -f "$KEEP/out/marble_slice1_x.png" ] ||
    CASE_ERRORS+=("previews missing: $(ls "$KEEP/out" | tr '\n' ' ')")
  printf '%s\n' "$OUT" | grep -q '^baked marble: 20 x 20 x 20 voxels' || CASE_ERRORS+=("summary: $OUT")
  finish_case good_bake
fi
GOOD=$(snapshot "$KEEP")
cp "$KEEP/out/marble.vdb" "$WORK/marble.vdb.good"

keep_case() {  # keep_case NAME EXPECTED_STATUS REGEX ARGS...
  local name=$1 expected=$2 regex=$3; shift 3
  run_in "$KEEP" "$@"
  check_failure "$expected" "$regex"
  cmp -s "$KEEP/out/marble.vdb" "$WORK/marble.vdb.good" || CASE_ERRORS+=("out/marble.vdb changed")
  local now
  now=$(snapshot "$KEEP")
  if [ "$now" != "$GOOD" ]; then
    CASE_ERRORS+=("files changed: $(diff <(echo "$GOOD") <(echo "$now") | grep '^[<>]' | tr '\n' '|')")
  fi
  finish_case "$name"
}
keep_case keep_after_bad_set 2 '--set domain\.voxel_size=-0\.1: domain\.voxel_size = -0\.1 is out of range' \
  bake "$MARBLE" -o out --force --set domain.voxel_size=-0.1
keep_case keep_after_unknown_set_key 2 "did you mean \`octaves\`" \
  bake "$MARBLE" -o out --force --set domain.voxel_size=0.1 --set fields.turb.octave=2
keep_case keep_after_syntax_error 2 'marble_broken\.toml:2:' \
  bake "$INPUTS/marble_broken.toml" -o out --force
keep_case keep_after_too_large 2 'may need up to .*--max-memory' \
  bake "$MARBLE" -o out --force --set domain.voxel_size=1e-4

# A write that fails after the bake (a preview's path is taken by a directory) must not have
# replaced the good .vdb either; and re-running the same failing command must not claim that the
# outputs are up to date.
mv "$KEEP/out/marble_slice1_x.exr" "$WORK/slice1.exr.good"
mkdir "$KEEP/out/marble_slice1_x.exr"
run_in "$KEEP" bake "$MARBLE" -o out --set domain.voxel_size=0.1 --set seed=8
check_failure 1 'marble_slice1_x\.exr'
cmp -s "$KEEP/out/marble.vdb" "$WORK/marble.vdb.good" || CASE_ERRORS+=("out/marble.vdb was replaced by a bake that failed")
if ls -A "$KEEP/out" | grep -q '\.tmp'; then CASE_ERRORS+=("temporary files left: $(ls -A "$KEEP/out" | tr '\n' ' ')"); fi
finish_case keep_after_failed_preview_write
run_in "$KEEP" bake "$MARBLE" -o out --set domain.voxel_size=0.1 --set seed=8
if [ "$STATUS" -eq 0 ]; then
  CASE_ERRORS+=("status 0 (\"$OUT\") although the preview out/marble_slice1_x.exr still cannot be written")
fi
finish_case rerun_after_failed_write_is_not_up_to_date
rmdir "$KEEP/out/marble_slice1_x.exr"
mv "$WORK/slice1.exr.good" "$KEEP/out/marble_slice1_x.exr"
cp "$WORK/marble.vdb.good" "$KEEP/out/marble.vdb"

# Up to date: an identical bake does nothing; --force bakes again (a new file is renamed in).
run_in "$KEEP" bake "$MARBLE" -o out --set domain.voxel_size=0.1
INODE0=$(stat -c %i "$KEEP/out/marble.vdb")
run_in "$KEEP" bake "$MARBLE" -o out --set domain.voxel_size=0.1
INODE1=$(stat -c %i "$KEEP/out/marble.vdb")
[ "$STATUS" -eq 0 ] || CASE_ERRORS+=("exit status $STATUS: $ERR")
printf '%s\n' "$OUT" | grep -q 'out/marble.vdb is up to date' || CASE_ERRORS+=("stdout: $OUT")
printf '%s\n' "$OUT" | grep -q '^baked ' && CASE_ERRORS+=("baked again: $OUT")
[ "$INODE0" = "$INODE1" ] || CASE_ERRORS+=("out/marble.vdb was rewritten")
finish_case up_to_date
run_in "$KEEP" bake "$MARBLE" -o out --set domain.voxel_size=0.1 --force
INODE2=$(stat -c %i "$KEEP/out/marble.vdb")
[ "$STATUS" -eq 0 ] || CASE_ERRORS+=("exit status $STATUS: $ERR")
printf '%s\n' "$OUT" | grep -q '^baked marble: ' || CASE_ERRORS+=("stdout: $OUT")
printf '%s\n' "$OUT" | grep -q 'up to date' && CASE_ERRORS+=("said up to date with --force")
[ "$INODE1" != "$INODE2" ] || CASE_ERRORS+=("out/marble.vdb was not rewritten")
# Not byte-identical (OpenVDB writes a fresh file UUID), but the same grids: the same size.
[ "$(stat -c %s "$KEEP/out/marble.vdb")" = "$(stat -c %s "$WORK/marble.vdb.good")" ] ||
  CASE_ERRORS+=("re-bake has a different size from the first bake")
finish_case force_rebakes
# A different override is a different bake.
run_in "$KEEP" bake "$MARBLE" -o out --set domain.voxel_size=0.1 --set seed=9
[ "$STATUS" -eq 0 ] && printf '%s\n' "$OUT" | grep -q '^baked marble: ' || CASE_ERRORS+=("status $STATUS, stdout: $OUT")
finish_case changed_set_rebakes

# One voxel: the smallest domain bakes (one active voxel at most).
mkdir -p "$WORK/one"
printf '[domain]\nmin = [0, 0, 0]\nmax = [0.1, 0.1, 0.1]\nvoxel_size = 0.1\n[fields.c]\ntype = "constant"\nvalue = 0.5\n[grids.density]\nfield = "c"\n' >"$INPUTS/one.toml"
run_in "$WORK/one" bake "$INPUTS/one.toml" -o out
[ "$STATUS" -eq 0 ] && [ -s "$WORK/one/out/one.vdb" ] || CASE_ERRORS+=("status $STATUS: $ERR")
printf '%s\n' "$OUT" | grep -q '^baked one: 1 x 1 x 1 voxels' || CASE_ERRORS+=("summary: $OUT")
finish_case single_voxel_domain_bakes
# The precision lever: --precision double is a different bake (rebakes) and says so in the file.
run_in "$KEEP" bake "$MARBLE" -o out --set domain.voxel_size=0.1 --set seed=9 --precision double
[ "$STATUS" -eq 0 ] && printf '%s\n' "$OUT" | grep -q '^baked marble: ' || CASE_ERRORS+=("status $STATUS, stdout: $OUT")
run_in "$KEEP" info "$KEEP/out/marble.vdb" --no-recipe
printf '%s\n' "$OUT" | grep -q 'double kernels' || CASE_ERRORS+=("metadata does not name the double kernels: $OUT")
finish_case precision_double_rebakes_and_is_recorded

# slice and info on the good file.
VDB=$KEEP/out/marble.vdb
bad_case slice_unknown_grid 2 "has no grid \`densty\` \(did you mean \`density\`\?\)" \
  -- slice "$VDB" --grid densty -o s.exr
bad_case slice_bad_axis 2 'axis' \
  -- slice "$VDB" --grid density --axis w -o s.exr
bad_case slice_at_outside 2 '--at .* lies outside the grid along z' \
  -- slice "$VDB" --grid density --at 5 -o s.exr
bad_case slice_missing_file 2 'missing\.vdb: no such file' \
  -- slice missing.vdb --grid density -o s.exr
run_in "$KEEP" info "$VDB" --no-recipe
[ "$STATUS" -eq 0 ] || CASE_ERRORS+=("exit status $STATUS: $ERR")
printf '%s\n' "$OUT" | grep -q '^grid density: float' || CASE_ERRORS+=("stdout: $OUT")
finish_case info_good_file

echo "$PASSED passed, $FAILED failed"
[ "$FAILED" -eq 0 ]
