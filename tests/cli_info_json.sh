#!/usr/bin/env bash
# vdbake info FILE --json: grids (type, class, voxel size, active voxels, bbox), the bake's key,
# recipe name and quality, typed metadata and the stored recipe, checked against the bake's own
# text output and recipe; --no-recipe; the recipe name from `name`, --set and stdin; errors.
#   tests/cli_info_json.sh VDBAKE SOURCE_DIR
set -euo pipefail
vdbake=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "cli_info_json: FAIL: $*" >&2; exit 1; }

# An animated recipe with a name of its own, at a small resolution, and a --set.
"$vdbake" bake "$src/recipes/flame.toml" -o "$work/out" --frames 2 --set domain.voxel_size=0.04 \
  --progress none --no-previews > /dev/null
vdb="$work/out/flame_0002.vdb"
"$vdbake" info "$vdb" --no-recipe > "$work/info.txt"
"$vdbake" info "$vdb" --json > "$work/info.json"
"$vdbake" info "$vdb" --json --no-recipe > "$work/norecipe.json"
python3 - "$work/info.json" "$work/norecipe.json" "$work/info.txt" "$src/recipes/flame.toml" <<'PY' || fail "flame"
import json, re, sys
d = json.load(open(sys.argv[1]))
nr = json.load(open(sys.argv[2]))
text = open(sys.argv[3]).read()
recipe = open(sys.argv[4]).read()
assert d["file"].endswith("flame_0002.vdb"), d["file"]
assert d["recipe_name"] == "flame", d["recipe_name"]
key = re.search(r"vdbake:bake_key = (\S+)", text).group(1)
assert d["bake_key"] == key and d["metadata"]["vdbake:bake_key"] == key
assert d["quality"].startswith("preset preview"), d["quality"]
grids = {g["name"]: g for g in d["grids"]}
assert sorted(grids) == ["density", "flame", "temperature"], sorted(grids)
for name, g in grids.items():
    counted = int(re.search(r"grid %s: float, class fog volume, (\d+) active voxels" % name, text).group(1))
    assert g["type"] == "float" and g["class"] == "fog volume", g
    assert g["active_voxels"] == counted > 0, (g["active_voxels"], counted)
    # The voxel size as the grid's transform holds it (rounded from the recipe's).
    assert all(abs(v - 0.04) < 1e-12 for v in g["voxel_size"]) and g["half"] is False and g["memory_bytes"] > 0, g
    b = g["bbox"]
    assert all(lo <= hi for lo, hi in zip(b["index_min"], b["index_max"])), b
    # The world box holds the voxels of the index box whole (voxel i's centre is at
    # domain_min + (i + 0.5) voxel sizes), inside the domain.
    lo = d["metadata"]["vdbake:domain_min"]
    for a in range(3):
        assert abs(b["world_min"][a] - (lo[a] + b["index_min"][a] * 0.04)) < 1e-9, b
        assert abs(b["world_max"][a] - (lo[a] + (b["index_max"][a] + 1) * 0.04)) < 1e-9, b
        assert d["metadata"]["vdbake:domain_min"][a] - 1e-9 <= b["world_min"][a] < b["world_max"][a] <= d["metadata"]["vdbake:domain_max"][a] + 1e-9, b
m = d["metadata"]
assert m["vdbake:frame"] == 2 and isinstance(m["vdbake:time"], float) and m["vdbake:fps"] == 24, m
assert m["vdbake:half"] is False and m["vdbake:voxel_size"] == 0.04 and isinstance(m["vdbake:seed"], int), m
assert m["vdbake:overrides"] == "domain.voxel_size=0.04\n", m["vdbake:overrides"]  # one a line, as stored
assert "vdbake:recipe" not in m                 # the recipe is "recipe", once
assert d["recipe"] == recipe and nr["recipe"] is None
assert {k: v for k, v in nr.items() if k != "recipe"} == {k: v for k, v in d.items() if k != "recipe"}
PY

# The name comes from --set name=... and, for a recipe on stdin, from --recipe-name.
"$vdbake" bake "$src/recipes/marble.toml" -o "$work/set" --set domain.voxel_size=0.125 --set name=slab \
  --progress none --no-previews > /dev/null
[[ $("$vdbake" info "$work/set/slab.vdb" --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["recipe_name"])') == slab ]] \
  || fail "name from --set"
sed '/^name = /d' "$src/recipes/checker.toml" |
  "$vdbake" bake - --recipe-name piped --base-dir "$src/recipes" -o "$work/stdin" --set domain.voxel_size=0.125 \
    --progress none --no-previews > /dev/null
[[ $("$vdbake" info "$work/stdin/piped.vdb" --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["recipe_name"])') == piped ]] \
  || fail "name from --recipe-name"

# Bad input: one line on stderr, exit 2; a damaged file: exit 1.
set +e
"$vdbake" info "$work/missing.vdb" --json > "$work/o" 2> "$work/e"; rc=$?
set -e
[[ $rc == 2 && $(wc -l < "$work/e") == 1 && ! -s "$work/o" ]] || fail "missing file: rc $rc, $(cat "$work/e")"
head -c 100 "$vdb" > "$work/cut.vdb"
set +e
"$vdbake" info "$work/cut.vdb" --json > "$work/o" 2> "$work/e"; rc=$?
set -e
[[ $rc == 1 && $(wc -l < "$work/e") == 1 && ! -s "$work/o" ]] || fail "damaged file: rc $rc, $(cat "$work/e")"
echo "cli_info_json: ok"
