#!/bin/sh
# vdbake tradeoff end to end on a small region of marble: the CSV has its header and one row per
# setting (8 settings, the K-2 reference, the reference; marble has one float grid), and an SVG plot
# that --replot redraws from the CSV.
set -eu
VDBAKE=$1
RECIPES=$2
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
"$VDBAKE" tradeoff "$RECIPES/marble.toml" --region -0.1,-0.1,-0.1,0.1,0.1,0.1 --reference-samples 4 -o "$OUT" >"$OUT/log"
head -1 "$OUT/marble_tradeoff.csv" | grep -qx 'plot_index,plot_color,setting,grid,seconds,ns_per_voxel,speedup,rmse,max_abs,psnr_db,gained,lost'
rows=$(tail -n +2 "$OUT/marble_tradeoff.csv" | wc -l)
[ "$rows" -eq 10 ] || { echo "expected 10 rows, got $rows"; exit 1; }
for s in draft preview final preview-double final-double ss2 ss3 bandlimit reference-2 reference-4; do
  grep -q ",$s,density," "$OUT/marble_tradeoff.csv" || { echo "no row $s"; exit 1; }
done
grep -q '</svg>' "$OUT/marble_tradeoff.svg" || { echo "no SVG"; exit 1; }
grep -q '>1  draft<' "$OUT/marble_tradeoff.svg" || { echo "the SVG's legend does not name draft"; exit 1; }
# --replot redraws the same plot from the CSV, measuring nothing.
cp "$OUT/marble_tradeoff.svg" "$OUT/first.svg"
rm "$OUT/marble_tradeoff.svg"
"$VDBAKE" tradeoff "$RECIPES/marble.toml" --replot -o "$OUT" >/dev/null
# (The CSV rounds the figures, so positions may move by a rounding; the points and names may not.)
[ "$(grep -c '<circle' "$OUT/first.svg")" = "$(grep -c '<circle' "$OUT/marble_tradeoff.svg")" ] &&
  [ "$(grep -o '>[0-9]*  [a-z0-9-]*[^<]*<' "$OUT/first.svg")" = "$(grep -o '>[0-9]*  [a-z0-9-]*[^<]*<' "$OUT/marble_tradeoff.svg")" ] ||
  { echo "--replot drew another plot"; exit 1; }
grep -q convergence "$OUT/log"
echo ok
