#!/bin/sh
# scripts/bench_simd, scripts/bench_peer (and scripts/bench's --fastnoise2) without the peer: they read the figures they report
# from vdbake's bake summary and bench_nodes' JSON, so a change to either that breaks the parsing
# fails here, not in a benchmark run. Also the bench recipes bake, and bad input exits 2 with one
# line. Small sizes (64^3: evaluate times print to the millisecond): nothing here measures speed.
set -eu
VDBAKE=$1
BENCH_NODES=$2
ROOT=$(cd "$(dirname "$0")/.." && pwd)
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT

# bench_simd: one kind and the fbm8 bake at 32^3, every target the CPU has.
"$ROOT/scripts/bench_simd" --kinds perlin --repeats 3 --min-time 0.01 --resolution 32 --no-doc \
  --bench-nodes "$BENCH_NODES" --vdbake "$VDBAKE" >"$OUT/simd" 2>"$OUT/simd.err"
grep -q '^| perlin | [0-9]' "$OUT/simd" || { echo "bench_simd printed no perlin row"; cat "$OUT/simd"; exit 1; }
grep -q '^| \*\*fbm8 bake 32^3, 1 thread\*\* (evaluate s) | [0-9.]* s' "$OUT/simd" ||
  { echo "bench_simd printed no fbm8 bake row"; cat "$OUT/simd"; exit 1; }

# The evaluate time bench_peer compares, from each of its recipes, at each target.
cd "$ROOT/scripts"
python3 - "$VDBAKE" <<'PY'
import sys
import benchkit
for recipe in ("fbm8.toml", "simplex_fbm.toml", "worley.toml"):
    for simd in benchkit.simd_levels():
        s = benchkit.vdbake_evaluate(sys.argv[1], benchkit.RECIPES / recipe, 2, simd, ["domain.resolution=64"])
        assert 0 < s < 60, (recipe, simd, s)
PY

# Bad input: exit 2, one line.
check_bad() {
  set +e
  "$@" >/dev/null 2>"$OUT/err"
  code=$?
  set -e
  [ "$code" -eq 2 ] || { echo "exit $code, not 2: $*"; exit 1; }
  [ "$(wc -l <"$OUT/err")" -eq 1 ] || { echo "not one line on stderr: $*"; cat "$OUT/err"; exit 1; }
}
check_bad "$ROOT/scripts/bench_peer" "$OUT" --vdbake "$VDBAKE"
grep -q 'no CMakeCache.txt' "$OUT/err" || { echo "bench_peer did not say why"; cat "$OUT/err"; exit 1; }
check_bad "$ROOT/scripts/bench_peer" "$OUT" --cases fbm9 --vdbake "$VDBAKE"
check_bad "$ROOT/scripts/bench" --fastnoise2 "$OUT" --no-build --no-doc --build-dir "$(dirname "$VDBAKE")"
grep -q 'no CMakeCache.txt' "$OUT/err" || { echo "bench --fastnoise2 did not say why"; cat "$OUT/err"; exit 1; }
check_bad "$ROOT/scripts/bench_simd" --repeats 2 --bench-nodes "$BENCH_NODES" --vdbake "$VDBAKE"
check_bad "$ROOT/scripts/bench_simd" --kinds nosuchkind --no-bake --bench-nodes "$BENCH_NODES"

# bench_startup: one run of each command, a row each; a directory without vdbake is bad input.
"$ROOT/scripts/bench_startup" "$(dirname "$VDBAKE")" --runs 1 >"$OUT/startup"
[ "$(grep -c '^| [-a-z].* | [0-9.]* ([0-9.]*-[0-9.]*) | [0-9.]* |$' "$OUT/startup")" -eq 4 ] ||
  { echo "bench_startup did not print 4 rows"; cat "$OUT/startup"; exit 1; }
check_bad "$ROOT/scripts/bench_startup" "$OUT"
echo ok
