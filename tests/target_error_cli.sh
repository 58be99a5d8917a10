#!/bin/sh
# bake --target-error end to end on marble at 32^3: the choice is printed and stored in the .vdb,
# the summary states the expected error (and "not measured" without a target), a re-bake reads
# the probe sidecar, a dry run reports without baking, and conflicts / unreachable targets exit 2.
# --verify measures the choice on other boxes: it passes on marble, and fails (exit 1, the files
# kept, their metadata saying so) a bake whose probe boxes miss where the texture is rough.
set -eu
VDBAKE=$1
RECIPES=$2
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
R="$RECIPES/marble.toml"
"$VDBAKE" bake "$R" --set domain.resolution=32 -o "$OUT/plain" >"$OUT/plain.log"
grep -q "expected error: not measured" "$OUT/plain.log" || { echo "plain bake does not say not measured"; exit 1; }

"$VDBAKE" bake "$R" --set domain.resolution=32 --target-error 0.05 -o "$OUT/t" >"$OUT/t.log"
grep -q "target error density=0.05: chose " "$OUT/t.log" || { cat "$OUT/t.log"; echo "no choice printed"; exit 1; }
grep -q "expected to cross the threshold" "$OUT/t.log"
grep -q "probe: .* boxes of" "$OUT/t.log"
grep -q "expected error: density RMSE <= " "$OUT/t.log" || { echo "summary lacks the expected error"; exit 1; }
[ -f "$OUT/t/marble.probe" ] || { echo "no probe sidecar"; exit 1; }
"$VDBAKE" info "$OUT/t/marble.vdb" >"$OUT/info.log"
grep -q "target_choice" "$OUT/info.log" || { echo "choice not in the metadata"; exit 1; }
# Same recipe and target: up to date, the probe read from the sidecar.
"$VDBAKE" bake "$R" --set domain.resolution=32 --target-error 0.05 -o "$OUT/t" >"$OUT/t2.log"
grep -q "read from the sidecar" "$OUT/t2.log" || { cat "$OUT/t2.log"; echo "sidecar not used"; exit 1; }
grep -q "is up to date" "$OUT/t2.log"
# Another target is another bake key.
"$VDBAKE" bake "$R" --set domain.resolution=32 --target-error 0.04 -o "$OUT/t" >"$OUT/t3.log"
grep -q "baked marble" "$OUT/t3.log" || { echo "a new target did not rebake"; exit 1; }

# Dry run: the choice, no files.
"$VDBAKE" bake "$R" --set domain.resolution=32 --target-error 0.05 --dry-run -o "$OUT/dry" >"$OUT/dry.log"
grep -q "chose " "$OUT/dry.log" && grep -q "dry run of marble" "$OUT/dry.log"
[ ! -e "$OUT/dry/marble.vdb" ] || { echo "dry run baked"; exit 1; }

expect2() {  # expect2 NEEDLE ARGS...: exit 2 and NEEDLE on stderr
  needle=$1
  shift
  set +e
  "$VDBAKE" "$@" >/dev/null 2>"$OUT/err"
  rc=$?
  set -e
  [ "$rc" -eq 2 ] || { echo "exit $rc, not 2: $*"; cat "$OUT/err"; exit 1; }
  grep -q -- "$needle" "$OUT/err" || { echo "stderr lacks '$needle': $*"; cat "$OUT/err"; exit 1; }
  [ "$(wc -l <"$OUT/err")" -eq 1 ] || { echo "more than one line: $*"; cat "$OUT/err"; exit 1; }
}
expect2 "and --quality final both choose" bake "$R" --set domain.resolution=32 --target-error 0.05 --quality final -o "$OUT/x"
expect2 "and --precision double both choose" bake "$R" --set domain.resolution=32 --target-error 0.05 --precision double -o "$OUT/x"
{ cat "$R"; printf '\n[quality]\nsupersample = 2\n'; } >"$OUT/ss2.toml"
expect2 "ss2.toml:.*\[quality\] supersample" bake "$OUT/ss2.toml" --set domain.resolution=32 --target-error 0.05 -o "$OUT/x"
expect2 "smallest reachable error" bake "$R" --set domain.resolution=32 --target-error 1e-9 -o "$OUT/x"
expect2 "not a positive number" bake "$R" --set domain.resolution=32 --target-error abc -o "$OUT/x"
expect2 "has no velocity grid" bake "$R" --set domain.resolution=32 --target-error velocity=0.1 -o "$OUT/x"
# The recipe's own target_error, and its conflict with sampling keys.
{ cat "$R"; printf '\n[quality]\ntarget_error = 0.05\n'; } >"$OUT/te.toml"
"$VDBAKE" bake "$OUT/te.toml" --set domain.resolution=32 -o "$OUT/rt" >"$OUT/rt.log"
grep -q "chose " "$OUT/rt.log"
expect2 "target_error.* and --quality draft both choose" bake "$OUT/te.toml" --set domain.resolution=32 --quality draft -o "$OUT/x"
{ cat "$OUT/te.toml"; printf 'band_limit = true\n'; } >"$OUT/both.toml"
expect2 "target_error chooses the sampling" bake "$OUT/both.toml" --set domain.resolution=32 -o "$OUT/x"

# --verify: measured beside the estimate, in the summary and the metadata.
"$VDBAKE" bake "$R" --set domain.resolution=32 --target-error 0.01 --verify -o "$OUT/v" >"$OUT/v.log" \
  || { cat "$OUT/v.log"; echo "--verify failed on marble"; exit 1; }
grep -q "expected error: density RMSE <= .*; measured density RMSE .* <= 0.01 (verify" "$OUT/v.log" \
  || { cat "$OUT/v.log"; echo "summary lacks the measured error"; exit 1; }
"$VDBAKE" info "$OUT/v/marble.vdb" >"$OUT/vinfo.log"
grep -q "vdbake:measured_error = density RMSE" "$OUT/vinfo.log" && grep -q "vdbake:verify = passed" "$OUT/vinfo.log" \
  && grep -q "vdbake:expected_error = density RMSE <=" "$OUT/vinfo.log" || { cat "$OUT/vinfo.log"; echo "info lacks both errors"; exit 1; }
expect2 "--verify needs --target-error" bake "$R" --set domain.resolution=32 --verify -o "$OUT/x"
# Too tight: a fine sine only in the blocks the probe's Morton spread skips, a linear ramp
# elsewhere, so the probe finds one sample a voxel exact and verification does not. 64^3 is 512
# blocks of 8^3 (the cost cap makes the boxes 8^3, 13 of them beside the pilot census' tenth of
# the cap: checked below); the probe takes the blocks at Morton index floor((2i + 1) 512 / 26),
# none of them 15 mod 16; verification takes 16 of the other 499, eight of them 15 mod 16 (15, 47,
# 79, 175, 207, 239, 367, 399), where the sine is: block x 3 mod 4, y and z odd (the Morton
# index's low four bits).
cat >"$OUT/tight.toml" <<'EOF2'
[domain]
min = [-1, -1, -1]
max = [1, 1, 1]
resolution = 64
[fields.f]
type = "expr"
expr = "floor(4 * (x + 1)) % 4 == 3 && floor(4 * (y + 1)) % 2 == 1 && floor(4 * (z + 1)) % 2 == 1 ? 0.5 + 0.3 * sin(80 * x) * sin(80 * y) * sin(80 * z) : 0.5 + 0.01 * x"
[grids.density]
field = "f"
EOF2
set +e
"$VDBAKE" bake "$OUT/tight.toml" --target-error 1e-3 --verify -o "$OUT/tight" >"$OUT/tight.log" 2>"$OUT/tight.err"
rc=$?
set -e
grep -q "probe: 13 boxes of 8^3" "$OUT/tight.log" \
  || { cat "$OUT/tight.log"; echo "the probe's boxes are not the 13 of 8^3 the rough blocks are placed against"; exit 1; }
[ "$rc" -eq 1 ] || { cat "$OUT/tight.log" "$OUT/tight.err"; echo "--verify of a too tight target: exit $rc, not 1"; exit 1; }
[ "$(wc -l <"$OUT/tight.err")" -eq 1 ] && grep -q "^error: --verify: density RMSE measured .* exceeds the target 0.001" "$OUT/tight.err" \
  || { cat "$OUT/tight.err"; echo "--verify failure is not one line naming the target"; exit 1; }
"$VDBAKE" info "$OUT/tight/tight.vdb" >"$OUT/tinfo.log" || { echo "the failed bake's file is gone"; exit 1; }
grep -q "vdbake:verify = failed: --verify: density RMSE measured" "$OUT/tinfo.log" \
  || { cat "$OUT/tinfo.log"; echo "the failed bake's metadata does not say so"; exit 1; }
echo ok
