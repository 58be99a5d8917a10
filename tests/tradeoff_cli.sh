#!/bin/sh
# vdbake tradeoff end to end on a small region of marble: the CSV has its header and one row per
# setting (8 settings, the K-2 reference, the reference; marble has one float grid), and a PNG.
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
[ "$(head -c 4 "$OUT/marble_tradeoff.png" | od -An -tx1 | tr -d ' ')" = "89504e47" ] || { echo "no PNG"; exit 1; }
grep -q convergence "$OUT/log"
echo ok
