#!/usr/bin/env bash
# Every bundled recipe bakes at its default resolution, and its .vdb holds an active density.
set -euo pipefail
vdbake="$1"
recipes="$2"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
failed=0
# Gallery recipes are baked (coarsely) by golden_slices; here every other recipe at full size.
for r in "$recipes"/*.toml "$recipes"/bench/*.toml; do
  [[ -f "$r" ]] || continue
  name="$(basename "$r" .toml)"
  if ! "$vdbake" bake "$r" -o "$out/$name" >"$out/$name.log" 2>&1; then
    echo "FAIL $r: bake failed"; cat "$out/$name.log"; failed=1; continue
  fi
  vdb="$(ls "$out/$name"/*.vdb | head -n 1)"
  if ! "$vdbake" info "$vdb" --no-recipe | grep -Eq "^grid (density|flame): float, class fog volume, [1-9][0-9]* active"; then
    echo "FAIL $r: no active density in $vdb"; "$vdbake" info "$vdb" --no-recipe; failed=1; continue
  fi
  echo "ok   $r ($(grep -o 'in [0-9.]* s' "$out/$name.log" | head -n 1))"
done
exit $failed
