"""The first render shows the look: every bundled recipe baked and imported through the add-on
(its material built from the recipe's [render] table), rendered in Cycles under one plain
light, and compared with the recipe's own slice (tests/blender_looks.sh runs it):

    blender -b --factory-startup -noaudio --python-exit-code 1 -P tests/blender_looks.py -- \
        --zip ZIP --vdbake build/vdbake --source . --work DIR [--sheet PNG] [--density-factor X]

The measure, per recipe: the mean luma (Rec. 709 weights on the 8-bit sRGB values) of the
render's volume pixels (those off the background, as scripts/blender_render.py counts them)
over the mean luma of the slice PNG's pixels that hold the texture (luma above 0.02: the slice
is black where the grid is empty). A volume that reads as the texture reads in its slice has a
ratio near 1; the old material (density x 10 for every solid) rendered marble as dark smoke.
Pass: ratio within [MIN_RATIO, MAX_RATIO] and the volume covers at least MIN_COVERAGE of the
frame. --density-factor X overrides render.density for every recipe but fire (a control: 10
must fail marble). --sheet writes a contact sheet of the renders (docs/blender_looks.png)."""

import argparse
import os
import sys
import time
import traceback

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import blender_harness as harness  # noqa: E402

# Measured in Blender 3.4.1 on every bundled recipe at 48 voxels, 96 px, 16 samples (the
# numbers tests/blender_looks.sh prints; docs/blender.md has the table).
MIN_RATIO = 0.5
MAX_RATIO = 2.0
MIN_COVERAGE = 0.05
SLICE_MIN_LUMA = 0.02


def luma(c):
    return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]


def pixels(path):
    img = bpy.data.images.load(os.path.abspath(path))
    w, h, ch = img.size[0], img.size[1], img.channels
    px = img.pixels[:]
    bpy.data.images.remove(img)
    return w, h, [tuple(px[i:i + 3]) if ch >= 3 else (px[i],) * 3 for i in range(0, w * h * ch, ch)]


def slice_luma(path):
    _, _, rgb = pixels(path)
    held = [luma(c) for c in rgb if luma(c) > SLICE_MIN_LUMA]
    return sum(held) / len(held) if held else 0.0


def render_stats(path, pixel_diff):
    w, h, rgb = pixels(path)
    k = max(2, w // 20)
    corner = [rgb[y * w + x] for x0 in (0, w - k) for y0 in (0, h - k) for x in range(x0, x0 + k) for y in range(y0, y0 + k)]
    bg = [sum(c[i] for c in corner) / len(corner) for i in range(3)]
    vol = [c for c in rgb if max(abs(c[i] - bg[i]) for i in range(3)) > pixel_diff]
    return len(vol) / (w * h), (sum(luma(c) for c in vol) / len(vol) if vol else 0.0)


def plain_light(lo, hi):
    """The camera of scripts/blender_render.py and one sun from the camera's side: no fill."""
    import blender_render as br
    br.add_camera_and_light(lo, hi)
    bpy.data.objects.remove(bpy.data.objects["fill"], do_unlink=True)


def contact_sheet(tiles, path, size):
    """tiles: [(png, label)] in a grid, 4 across; labels are left to docs/blender.md's table."""
    cols = 4
    rows = (len(tiles) + cols - 1) // cols
    sheet = bpy.data.images.new("sheet", cols * size, rows * size)
    out = [0.0] * (cols * size * rows * size * 4)
    for i, (png, _) in enumerate(tiles):
        w, h, rgb = pixels(png)
        col, row = i % cols, rows - 1 - i // cols
        for y in range(min(h, size)):
            for x in range(min(w, size)):
                j = ((row * size + y) * cols * size + col * size + x) * 4
                out[j:j + 4] = rgb[y * w + x] + (1.0,)
    sheet.pixels[:] = out
    sheet.filepath_raw = os.path.abspath(path)
    sheet.file_format = "PNG"
    sheet.save()


def main():
    p = argparse.ArgumentParser()
    for a in ("--zip", "--vdbake", "--source", "--work"):
        p.add_argument(a, required=True)
    p.add_argument("--sheet")
    p.add_argument("--density-factor", type=float)
    p.add_argument("--only", nargs="*")
    p.add_argument("--resolution", type=int, default=48)
    p.add_argument("--size", type=int, default=96)
    p.add_argument("--samples", type=int, default=16)
    a = p.parse_args(harness.script_args())
    sys.path.insert(0, os.path.join(a.source, "scripts"))
    import blender_render as br

    harness.reset_to_factory()
    name = harness.install(a.zip)
    bpy.context.preferences.addons[name].preferences.executable = os.path.abspath(a.vdbake)
    bake = harness.module(name, "bake")
    s = bpy.context.scene.vdbake
    s.output_dir = os.path.join(a.work, "out") + os.sep
    s.source = "BUNDLED"
    recipes = a.only or bake.bundled_recipes()
    failures, tiles = [], []
    print("blender_looks: Blender %s; recipe, look, density, coverage, render luma / slice luma = ratio"
          % bpy.app.version_string)
    for recipe in recipes:
        br.clear_scene()
        s.bundled = recipe
        overrides = []
        if a.density_factor is not None:
            overrides = [{"name": "render.density=%r" % a.density_factor}]
        t0 = time.time()
        r = bpy.ops.vdbake.bake(quality="draft", resolution=a.resolution, frames="", overrides=overrides)
        ob = bpy.context.view_layer.objects.active
        if r != {"FINISHED"} or ob is None:
            failures.append("%s: the bake failed (%s)" % (recipe, s.last_error))
            continue
        slices = [x.replace(".exr", ".png") for x in bake.last_slices(s)]
        slices = [x for x in slices if os.path.isfile(x)]
        if not slices:
            failures.append("%s: the bake wrote no slice PNG" % recipe)
            continue
        lo, hi = br.world_bbox(ob)
        plain_light(lo, hi)
        png = os.path.join(a.work, recipe + ".png")
        br.setup_render(png, a.samples, a.size)
        bpy.ops.render.render(write_still=True)
        coverage, vol_luma = render_stats(png, br.PIXEL_DIFF)
        ref = slice_luma(slices[0])
        ratio = vol_luma / ref if ref > 0 else 0.0
        pv = ob.data.materials[0].node_tree.nodes.get("vdbake_volume")
        density = pv.inputs["Density"].default_value if pv else float("nan")
        look = ob.data.materials[0].get("vdbake_look", "?")
        ok = MIN_RATIO <= ratio <= MAX_RATIO and coverage >= MIN_COVERAGE
        print("  %s %-12s %-5s density %6.1f  coverage %.3f  luma %.3f / %.3f = %.2f  (%.1f s)"
              % ("ok  " if ok else "FAIL", recipe, look, density, coverage, vol_luma, ref, ratio, time.time() - t0))
        if not ok:
            failures.append("%s: render/slice luma %.2f (%g..%g), coverage %.3f (min %g)"
                            % (recipe, ratio, MIN_RATIO, MAX_RATIO, coverage, MIN_COVERAGE))
        tiles.append((png, recipe))
    if a.sheet and tiles:
        contact_sheet(tiles, a.sheet, a.size)
        print("blender_looks: contact sheet %s (%s)" % (a.sheet, ", ".join(t[1] for t in tiles)))
    for f in failures:
        print("blender_looks: FAIL " + f, file=sys.stderr)
    print("blender_looks: %d of %d recipes read as their slice" % (len(recipes) - len(failures), len(recipes)))
    sys.exit(1 if failures else 0)


try:
    main()
    harness.finish(0)
except SystemExit as e:
    harness.finish(e.code or 0)
except BaseException:
    traceback.print_exc()
    harness.finish(1)
