#!/usr/bin/env bash
# Golden slices: every recipe in recipes/gallery/ baked coarse (--set domain.resolution=32), its
# density and color grids sliced with `vdbake slice` at the recipe's first preview, and each
# slice compared with the reference tests/golden/NAME.GRID.exr.
#
#   tests/golden_slices.sh VDBAKE SOURCE_DIR            check (ctest golden_slices)
#   tests/golden_slices.sh VDBAKE SOURCE_DIR --update   rewrite every reference (and drop those
#                                                       of recipes that no longer exist)
#
# Tolerance: a pixel matches when |slice - reference| <= 1e-4 on every channel (the float EXR
# values: density Y, color R G B). Up to 2 pixels per channel may differ by more, so that a value
# sitting exactly on a hard edge (a step, a threshold, a band of a ramp) which rounds the other
# way under another SIMD target does not fail the test; any real change moves many more. Image
# size and channel names must match exactly. After a deliberate change of a look, look at
# `scripts/gallery` output, then run with --update and commit the new references.
set -euo pipefail
if [[ $# -lt 2 || $# -gt 3 || ( $# -eq 3 && "$3" != "--update" ) ]]; then
  echo "usage: tests/golden_slices.sh VDBAKE SOURCE_DIR [--update]" >&2
  exit 2
fi
if ! python3 -c 'import sys; sys.exit(sys.version_info < (3, 11))' 2>/dev/null; then
  echo "golden_slices: needs python3 3.11 or newer (tomllib); Debian 12: apt-get install python3" >&2
  exit 2
fi
exec python3 - "$@" <<'PY'
import os, shutil, struct, subprocess, sys, tempfile, tomllib, zlib
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

RESOLUTION = 32
TOLERANCE = 1e-4
MAX_OUTLIERS = 2          # pixels per channel allowed beyond TOLERANCE
GRIDS = ("density", "color")


def read_exr(path):
    """Scanline EXR, NO/ZIPS/ZIP compression, HALF/FLOAT channels -> (width, height, {channel: values})."""
    data = Path(path).read_bytes()
    if data[:4] != b"\x76\x2f\x31\x01":
        raise ValueError(f"{path}: not an EXR file")
    pos, attrs = 8, {}
    while data[pos] != 0:
        name_end = data.index(b"\0", pos)
        type_end = data.index(b"\0", name_end + 1)
        size, = struct.unpack_from("<i", data, type_end + 1)
        attrs[data[pos:name_end].decode()] = data[type_end + 5 : type_end + 5 + size]
        pos = type_end + 5 + size
    pos += 1
    channels, raw, i = [], attrs["channels"], 0
    while raw[i] != 0:
        end = raw.index(b"\0", i)
        pixel_type, = struct.unpack_from("<i", raw, end + 1)
        if pixel_type not in (1, 2):
            raise ValueError(f"{path}: only HALF and FLOAT channels are supported")
        channels.append((raw[i:end].decode(), pixel_type))
        i = end + 17
    xmin, ymin, xmax, ymax = struct.unpack("<4i", attrs["dataWindow"])
    width, height = xmax - xmin + 1, ymax - ymin + 1
    lines_per_chunk = {0: 1, 2: 1, 3: 16}.get(attrs["compression"][0])
    if lines_per_chunk is None:
        raise ValueError(f"{path}: only uncompressed, ZIPS and ZIP EXRs are supported")
    chunks = (height + lines_per_chunk - 1) // lines_per_chunk
    values = {name: [] for name, _ in channels}
    for offset in struct.unpack_from(f"<{chunks}Q", data, pos):
        y, size = struct.unpack_from("<ii", data, offset)
        block = data[offset + 8 : offset + 8 + size]
        lines = min(lines_per_chunk, ymax + 1 - y)
        if size < lines * width * sum(2 if t == 1 else 4 for _, t in channels):
            # ZIP: zlib, then undo the byte predictor and the split into two halves.
            t = bytearray(zlib.decompress(block))
            for k in range(1, len(t)):
                t[k] = (t[k - 1] + t[k] - 128) & 255
            block = bytearray(len(t))
            block[0::2], block[1::2] = t[: (len(t) + 1) // 2], t[(len(t) + 1) // 2 :]
        p = 0
        for _ in range(lines):
            for name, pixel_type in channels:
                code, bytes_per = ("e", 2) if pixel_type == 1 else ("f", 4)
                values[name].extend(struct.unpack_from(f"<{width}{code}", block, p))
                p += width * bytes_per
    return width, height, values


def compare(path, ref_path):
    """Empty list when the slice matches its reference, else lines saying how it differs."""
    w, h, got = read_exr(path)
    rw, rh, ref = read_exr(ref_path)
    if (w, h) != (rw, rh) or sorted(got) != sorted(ref):
        return [f"{w}x{h} channels {sorted(got)}, reference {rw}x{rh} channels {sorted(ref)}"]
    problems = []
    for name in sorted(ref):
        diffs = [abs(a - b) for a, b in zip(got[name], ref[name])]
        bad = [i for i, d in enumerate(diffs) if not d <= TOLERANCE]  # NaN counts as bad
        if len(bad) > MAX_OUTLIERS:
            worst = max(bad, key=lambda i: diffs[i] if diffs[i] == diffs[i] else float("inf"))
            problems.append(f"channel {name}: {len(bad)} of {w * h} pixels differ by more than {TOLERANCE}, "
                            f"worst {diffs[worst]:.6g} at (col {worst % w}, row {worst // w}): "
                            f"{got[name][worst]:.6g}, reference {ref[name][worst]:.6g}")
    return problems


def run(cmd):
    try:
        done = subprocess.run(cmd, capture_output=True, text=True)
    except OSError as e:
        raise RuntimeError(f"cannot run {cmd[0]}: {e}") from e
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({done.returncode}):\n{done.stderr}{done.stdout}")


def check_recipe(vdbake, recipe, tmp, golden, update):
    """Bakes one recipe coarse and checks (or, updating, writes) its slices: (recipe, reference
    names, problems)."""
    spec = tomllib.loads(recipe.read_text())
    name = spec.get("name", recipe.stem)
    preview = spec["preview"][0]
    out = tmp / name
    grids = [g for g in GRIDS if g in spec.get("grids", {})]
    refs, problems = [f"{name}.{grid}.exr" for grid in grids], []
    try:
        run([vdbake, "bake", str(recipe), "-o", str(out), "--force", "--set", f"domain.resolution={RESOLUTION}"])
        for grid in grids:
            exr = out / f"{grid}.exr"
            cmd = [vdbake, "slice", str(out / f"{name}.vdb"), "--grid", grid, "-o", str(exr),
                   "--axis", preview.get("axis", "z")]
            if "at" in preview:
                cmd += ["--at", repr(float(preview["at"]))]
            run(cmd)
            ref = golden / f"{name}.{grid}.exr"
            if update:
                shutil.copyfile(exr, ref)
            elif not ref.exists():
                problems.append(f"{grid}: no reference {ref} (run with --update)")
            else:
                problems += [f"{grid}: {p}" for p in compare(exr, ref)]
    except (RuntimeError, ValueError) as e:
        problems.append(str(e))
    return recipe, refs, problems


def main():
    vdbake, source = sys.argv[1], Path(sys.argv[2])
    update = len(sys.argv) > 3
    golden = source / "tests" / "golden"
    recipes = sorted((source / "recipes" / "gallery").glob("*.toml"))
    if not recipes:
        sys.exit(f"golden_slices: no recipes in {source / 'recipes' / 'gallery'}")
    golden.mkdir(exist_ok=True)
    expected, failed = set(), 0
    with tempfile.TemporaryDirectory(prefix="vdbake_golden_") as tmp:
        jobs = [(vdbake, recipe, Path(tmp), golden, update) for recipe in recipes]
        with ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
            for recipe, refs, problems in pool.map(lambda job: check_recipe(*job), jobs):
                expected.update(refs)
                if problems:
                    failed += 1
                    print(f"FAIL {recipe.name}")
                    for p in problems:
                        print(f"     {p}")
                else:
                    print(f"{'wrote' if update else 'ok  '} {recipe.name}")
    stale = sorted(p.name for p in golden.glob("*.exr") if p.name not in expected)
    for s in stale:
        if update:
            (golden / s).unlink()
            print(f"removed tests/golden/{s} (no such gallery recipe)")
        else:
            failed += 1
            print(f"FAIL tests/golden/{s}: no gallery recipe makes it (run with --update)")
    print(f"{len(recipes)} recipes, {failed} failed")
    return 1 if failed else 0


sys.exit(main())
PY
