#!/usr/bin/env bash
# The commands the Blender add-on relies on, end to end:
#   --version; list --json; recipe --json (values, types, locations); set (byte for byte: only
#   the value's characters change; a bad value leaves the file untouched); a recipe on stdin
#   with --recipe-name / --base-dir; bake --progress json (events on stdout, text on stderr,
#   leaves after culling as total); --no-previews.
#   tests/cli_addon.sh VDBAKE SOURCE_DIR
set -euo pipefail
vdbake=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "cli_addon: FAIL: $*" >&2; exit 1; }

[[ $("$vdbake" --version) == "vdbake 0.1.3" ]] || fail "--version"

"$vdbake" list --json > "$work/list.json"
python3 - "$work/list.json" <<'PY' || fail "list --json"
import json, sys
d = json.load(open(sys.argv[1]))
kinds = {k["name"]: k for k in d["kinds"]}
p = {q["name"]: q for q in kinds["fbm"]["params"]}
assert p["octaves"]["type"] == "float" and p["octaves"]["min"] == 0 and p["octaves"]["max"] == 64, p["octaves"]
assert "soft_min" in p["octaves"] and "soft_max" in p["octaves"]
assert p["basis"]["type"] == "choice" and "perlin" in p["basis"]["choices"]
assert kinds["expr"]["params"][0]["required"] is True
# The bake options, from their one declaration (src/job/bake_request.cpp): the add-on's quality
# menu and bake flags. Exactly these keys, a type of the six, choices only on a choice.
opts = {o["name"]: o for o in d["bake_options"]}
for o in d["bake_options"]:
    assert list(o) == ["name", "flag", "type", "default", "choices", "help"], o
    assert o["type"] in ("bool", "int", "float", "string", "choice", "size"), o
    assert o["flag"].startswith("--") and o["help"], o
    assert (o["type"] == "choice") == bool(o["choices"]), o
    assert o["default"] is None or o["type"] != "choice" or o["default"] in o["choices"], o
assert opts["quality"] == {"name": "quality", "flag": "--quality", "type": "choice", "default": "preview",
                           "choices": ["draft", "preview", "final", "reference"], "help": opts["quality"]["help"]}, opts["quality"]
assert opts["half"]["type"] == "bool" and opts["half"]["default"] is False
assert opts["max_memory"]["type"] == "size" and opts["max_memory"]["default"] is None
assert opts["threads"]["type"] == "int" and opts["threads"]["default"] == 0
assert opts["set"]["flag"] == "--set" and opts["out"]["default"] == "out"
PY

"$vdbake" recipe "$src/recipes/marble.toml" --json > "$work/recipe.json"
python3 - "$work/recipe.json" <<'PY' || fail "recipe --json"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["name"] == "marble" and d["seed"] == {"key": "seed", "value": 7, "location": "4:8", "type": "int", "min": 0, "max": 4294967295}, d["seed"]
assert [f["name"] for f in d["fields"]] == ["turb", "veins", "stone"]
turb = {p["name"]: p for p in d["fields"][0]["params"]}
assert turb["octaves"]["value"] == 6 and turb["octaves"]["location"] == "15:11" and turb["octaves"]["type"] == "float"
assert turb["gain"]["location"] is None and turb["gain"]["value"] == 0.5   # the default, not written
assert turb["frequency"]["value"] == [2, 2, 2]                            # one number means [a, a, a]
grids = {g["name"]: g for g in d["grids"]}
assert grids["density"]["threshold"]["value"] == 0.02 and grids["density"]["threshold"]["location"] == "28:13"
assert grids["color"]["ramp"]["value"][0] == [0, "#2b211b"]
assert d["animation"] is None and d["previews"] == [{"axis": "z", "at": 0}, {"axis": "x", "at": 0}]
assert d["target_error"] is None, d["target_error"]
PY
printf 'name = "t"\n[domain]\nmin = [-1, -1, -1]\nmax = [1, 1, 1]\nresolution = 8\n[quality]\ntarget_error = 0.05\n[fields.n]\ntype = "fbm"\n[grids.density]\nfield = "n"\n' |
  "$vdbake" recipe - --json | python3 -c 'import json, sys; d = json.load(sys.stdin); assert d["target_error"] == 0.05, d' \
  || fail "recipe --json: the recipe's [quality] target_error"

# set: only the value's characters change (byte for byte against an expected file).
cp "$src/recipes/marble.toml" "$work/m.toml"
"$vdbake" set "$work/m.toml" fields.turb.octaves=4 fields.turb.basis=simplex seed=11 fields.turb.gain=0.6
python3 - "$src/recipes/marble.toml" "$work/m.toml" <<'PY' || fail "set rewrote more than the values"
import sys
want = open(sys.argv[1], "rb").read()
want = want.replace(b"seed = 7\n", b"seed = 11\n").replace(b'basis = "perlin"', b'basis = "simplex"')
want = want.replace(b"octaves = 6\n", b"octaves = 4\ngain = 0.6\n")
got = open(sys.argv[2], "rb").read()
assert got == want, got.decode()
PY
cp "$work/m.toml" "$work/before.toml"
if "$vdbake" set "$work/m.toml" fields.turb.octaves=-1 2> "$work/err"; then fail "set accepted octaves=-1"; fi
grep -q "m.toml:15:11: fields.turb.octaves = -1 is out of range" "$work/err" || fail "set error: $(cat "$work/err")"
cmp -s "$work/m.toml" "$work/before.toml" || fail "a refused set changed the file"
if "$vdbake" set "$work/m.toml" fields.nope.x=1 2> "$work/err"; then fail "set accepted a missing table"; fi
[[ $(ls "$work" | grep -c tmp) -eq 0 ]] || fail "set left a temporary file"

# A recipe on stdin: errors name it, relative assets resolve against --base-dir.
if printf 'name = "x"\nseed = "no"\n' | "$vdbake" recipe - --recipe-name My.toml --json 2> "$work/err"; then fail "stdin bad recipe"; fi
grep -q "^error: My.toml:2:8: " "$work/err" || fail "stdin error location: $(cat "$work/err")"
"$vdbake" recipe - --recipe-name bust.toml --base-dir "$src/recipes" --json < "$src/recipes/marble_bust.toml" > /dev/null \
  || fail "stdin recipe with a relative mesh and --base-dir"
if "$vdbake" recipe "$src/recipes/marble.toml" --recipe-name x --json 2> "$work/err"; then fail "--recipe-name without -"; fi

# bake --progress json: one JSON object a line on stdout, the text on stderr.
"$vdbake" bake - --recipe-name stdin_marble.toml --base-dir "$src/recipes" -o "$work/out" --progress json \
  --set domain.resolution=40 --no-previews < "$src/recipes/marble.toml" > "$work/events" 2> "$work/text"
python3 - "$work/events" "$work/out" <<'PY' || fail "progress json"
import json, os, sys
events = [json.loads(l) for l in open(sys.argv[1])]
kinds = [e["event"] for e in events]
assert kinds[0] == "start" and kinds[-1] == "summary" and "frame" in kinds, kinds
prog = [e for e in events if e["event"] == "progress"]
assert prog and prog[-1]["done"] == prog[-1]["total"] and prog[-1]["phase"] == "evaluate"
frame = next(e for e in events if e["event"] == "frame")
assert prog[-1]["total"] == frame["leaves"]        # the leaves evaluated after culling
assert frame["previews"] == [] and os.listdir(sys.argv[2]) == ["marble.vdb"], os.listdir(sys.argv[2])
PY
grep -q "^baked marble" "$work/text" || fail "human text not on stderr"
if "$vdbake" bake "$work/missing.toml" --progress json > "$work/events" 2>/dev/null; then fail "missing recipe baked"; fi
python3 -c 'import json,sys; e=json.loads(open(sys.argv[1]).read()); assert e["event"]=="error" and "missing.toml" in e["message"]' \
  "$work/events" || fail "error event"
echo "cli_addon: all checks passed"
