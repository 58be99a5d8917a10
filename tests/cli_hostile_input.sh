#!/usr/bin/env bash
# Hostile input to the front end, end to end (issue #10): special files as recipes and meshes,
# deep TOML and expressions, huge values, long names. Each case asserts the exit status (2, not a
# crash or timeout), exactly one `error:` line naming the problem, and how quickly it came.
#
#   tests/cli_hostile_input.sh VDBAKE_BINARY
set -u

if [ $# -ne 1 ] || [ ! -x "$1" ]; then
  echo "usage: $0 VDBAKE_BINARY" >&2
  exit 2
fi
VDBAKE=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
WORK=$(mktemp -d "${TMPDIR:-/tmp}/vdbake_hostile.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
cd "$WORK" || exit 2

PASSED=0
FAILED=0

# expect NAME STATUS REGEX -- ARGS...: runs vdbake (30 s at most), checks status and the error line.
expect() {
  local name=$1 expected=$2 regex=$3; shift 4
  timeout 30 "$VDBAKE" "$@" >stdout 2>stderr </dev/null
  local status=$? problems=""
  [ "$status" -eq "$expected" ] || problems+="exit status $status, expected $expected; "
  local count
  count=$(grep -c 'error:' stderr)
  if [ "$count" -ne 1 ]; then
    problems+="stderr has $count error lines: $(head -c 300 stderr | tr '\n' '|'); "
  elif ! grep 'error:' stderr | grep -Eq -- "$regex"; then
    problems+="error line does not match /$regex/: $(grep 'error:' stderr | head -c 300); "
  fi
  if [ -z "$problems" ]; then
    PASSED=$((PASSED + 1))
    echo "PASS $name"
  else
    FAILED=$((FAILED + 1))
    echo "FAIL $name: $problems"
  fi
}

domain='[domain]
min = [0, 0, 0]
max = [1, 1, 1]
voxel_size = 0.25
[grids.density]
field = "f"'
# A recipe with field f = expr; the expression read from stdin ($1 = file name).
expr_recipe() { { echo "$domain"; echo '[fields.f]'; echo 'type = "expr"'; printf 'expr = "'; cat; echo '"'; } >"$1"; }
rep() { python3 -c "import sys; sys.stdout.write(sys.argv[1] * int(sys.argv[2]))" "$1" "$2"; }

# ---- special files as the recipe: refused by stat, never opened (a FIFO would block) ----------
mkdir dir.toml
expect recipe_directory 2 'dir\.toml: the recipe is a directory, not a file' -- bake dir.toml -o out
mkfifo fifo.toml
expect recipe_fifo 2 'fifo\.toml: the recipe is a FIFO \(named pipe\), not a file' -- bake fifo.toml -o out
expect recipe_device 2 '/dev/zero: the recipe is a character device, not a file' -- bake /dev/zero -o out
expect recipe_device_null 2 '/dev/null: the recipe is a character device, not a file' -- bake /dev/null -o out
expect recipe_fifo_dry_run 2 'the recipe is a FIFO' -- bake fifo.toml -o out --dry-run

# ---- special files read by the recipe ----------------------------------------------------------
mkfifo mesh.obj
mkdir level.vdb
{ echo "$domain"; printf '[fields.f]\ntype = "mesh"\nfile = "mesh.obj"\n'; } >mesh_fifo.toml
expect mesh_fifo 2 'mesh_fifo\.toml:9:8: .*mesh\.obj: the mesh is a FIFO \(named pipe\), not a file' -- bake mesh_fifo.toml -o out
ln -s /dev/zero zero.obj
{ echo "$domain"; printf '[fields.f]\ntype = "mesh"\nfile = "zero.obj"\n'; } >mesh_device.toml
expect mesh_device 2 'zero\.obj: the mesh is a character device, not a file' -- bake mesh_device.toml -o out
{ echo "$domain"; printf '[fields.f]\ntype = "level_set"\nfile = "level.vdb"\n'; } >level_dir.toml
expect level_set_directory 2 'level\.vdb: the level set is a directory, not a file' -- bake level_dir.toml -o out

# ---- deep TOML -----------------------------------------------------------------------------------
{ rep 'a.' 100000; echo 'a = 1'; echo "$domain"; } >deep_key.toml
expect deep_dotted_key 2 'deep_key\.toml:1:129: tables and keys nest deeper than 64 levels' -- bake deep_key.toml -o out
{ echo "$domain"; printf '['; rep 't.' 100000; echo 't]'; } >deep_header.toml
expect deep_table_header 2 'deep_header\.toml:7:130: tables and keys nest deeper than 64 levels' -- bake deep_header.toml -o out

# ---- deep and long expressions ---------------------------------------------------------------
{ rep '(' 100000; printf x; rep ')' 100000; } | expr_recipe parens.toml
expect nested_parens 2 'parens\.toml:9:265: expression nests deeper than 256 levels' -- bake parens.toml -o out
rep '-' 100000 | expr_recipe unary.toml
expect unary_chain 2 'unary\.toml:9:264: expression nests deeper than 256 levels' -- bake unary.toml -o out
{ rep 'x<0.5?1:' 100000; printf 0; } | expr_recipe ternary.toml
expect ternary_chain 2 'ternary\.toml:9:[0-9]+: expression nests deeper than 256 levels' -- bake ternary.toml -o out
{ rep 'abs(' 100000; printf x; rep ')' 100000; } | expr_recipe calls.toml
expect nested_calls 2 'calls\.toml:9:[0-9]+: expression nests deeper than 256 levels' -- bake calls.toml -o out
{ rep 'x+' 600000; printf x; } | expr_recipe too_long.toml
expect expression_too_long 2 'too_long\.toml:9:8: fields\.f\.expr is a string of 1200001 bytes; at most 1048576' -- bake too_long.toml -o out

# A flat sum of 500,000 terms (1 MB) is within the limits: it bakes, 500000 * x at every voxel.
{ rep 'x+' 499999; printf x; } | expr_recipe flat_sum.toml
timeout 120 "$VDBAKE" bake flat_sum.toml -o out >stdout 2>stderr
status=$?
if [ "$status" -eq 0 ] && [ -s out/flat_sum.vdb ]; then
  PASSED=$((PASSED + 1)); echo "PASS flat_sum_bakes"
else
  FAILED=$((FAILED + 1)); echo "FAIL flat_sum_bakes: status $status: $(head -c 300 stderr)"
fi

# ---- huge values and long names -------------------------------------------------------------
{ echo "$domain"; printf '[fields.f]\ntype = "'; rep 'turbulance' 5242880; echo '"'; } >huge_type.toml
expect huge_string_with_typo 2 'huge_type\.toml: cannot read the recipe file \(it is [0-9]+ bytes; at most 16777216 are read\)' -- bake huge_type.toml -o out
{ echo "$domain"; printf '[fields.f]\ntype = "'; rep 'turbulance' 30; echo '"'; } >long_type.toml
expect long_typo_abbreviated 2 'long_type\.toml:8:8: unknown field type `turbulanceturbulanceturbulanceturbulanceturbulan\.\.\. \(300 bytes\)`$' -- bake long_type.toml -o out
{ printf 'name = "'; rep n 300; echo '"'; echo "$domain"; printf '[fields.f]\ntype = "constant"\n'; } >long_name.toml
expect long_name 2 'long_name\.toml:1:8: name is 300 characters long; at most 128' -- bake long_name.toml -o out
stem=$(rep s 200)
{ echo "$domain"; printf '[fields.f]\ntype = "constant"\n'; } >"$stem.toml"
expect long_file_stem 2 "$stem\\.toml:1:1: the recipe's file name gives the outputs a stem of 200 characters" -- bake "$stem.toml" -o out

echo "$PASSED passed, $FAILED failed"
[ "$FAILED" -eq 0 ]
