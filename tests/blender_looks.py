"""The first render shows the look: every bundled recipe baked and imported through the add-on
(its material built from the recipe's [render] table), rendered in Cycles under one plain
light, and compared with the recipe's own slice (tests/blender_looks.sh runs it):

    blender -b --factory-startup -noaudio --python-exit-code 1 -P tests/blender_looks.py -- \
        --zip ZIP --vdbake build/vdbake --source . --work DIR [--sheet PNG] [--density-factor X]

The measures, per recipe, on luma (Rec. 709 weights on the 8-bit sRGB values) of the render's
volume pixels (those off the background, as scripts/blender_render.py counts them) and of the
slice PNG's pixels that hold the texture (luma above 0.02: the slice is black where the grid is
empty):
- a solid look (marble, wood, the bust...): the contrast, the coefficient of variation (standard
  deviation / mean) of the render's inner volume pixels over the slice's, at least
  MIN_SOLID_CONTRAST. Stone lit by one sun shows its texture plus the shading of its faces, so
  its contrast is above the slice's; a block that reads as smoke has its texture smeared and
  falls to about the slice's (marble at the old density x 10: 1.08, at 300: 1.40). Its mean
  brightness cannot tell them apart (0.49 of the slice's at 10 and at 300).
- a gas or fire: the mean luma of the render over the slice's, within [MIN_RATIO, MAX_RATIO].
And the volume covers at least MIN_COVERAGE of the frame. --density-factor X overrides
render.density for every recipe (a control: 10 must fail marble and marble_bust). --sheet
writes a contact sheet of the renders (docs/blender_looks.png)."""

import argparse
import os
import sys
import time

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import blender_harness as harness  # noqa: E402

# Measured in Blender 3.4.1 on every bundled recipe at 48 voxels, 96 px, 16 samples (the
# numbers tests/blender_looks.sh prints; docs/blender.md has the table): solids 1.40-3.75 at
# their [render] density, marble 1.08 and marble_bust 0.71 at density 10.
MIN_SOLID_CONTRAST = 1.25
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


def slice_stats(path):
    """(mean luma, contrast) of the slice PNG's pixels that hold the texture."""
    _, _, rgb = pixels(path)
    held = [luma(c) for c in rgb if luma(c) > SLICE_MIN_LUMA]
    return (sum(held) / len(held) if held else 0.0), contrast(held)


def contrast(lum):
    """The coefficient of variation (standard deviation over mean) of the luma values."""
    if len(lum) < 2 or sum(lum) <= 0:
        return 0.0
    m = sum(lum) / len(lum)
    return (sum((v - m) ** 2 for v in lum) / len(lum)) ** 0.5 / m


def render_stats(path, pixel_diff):
    """(coverage, mean luma, contrast) of the render's volume pixels: those off the
    background (the corners' colour, as scripts/blender_render.py counts them); the contrast
    over the inner ones (the pixel and its 4 neighbours on the volume: the silhouette's pixels
    blend with the background and are no texture)."""
    w, h, rgb = pixels(path)
    k = max(2, w // 20)
    corner = [rgb[y * w + x] for x0 in (0, w - k) for y0 in (0, h - k) for x in range(x0, x0 + k) for y in range(y0, y0 + k)]
    bg = [sum(c[i] for c in corner) / len(corner) for i in range(3)]
    on = [max(abs(c[i] - bg[i]) for i in range(3)) > pixel_diff for c in rgb]
    lum = [luma(c) for c in rgb]
    vol = [lum[i] for i in range(w * h) if on[i]]
    inner = [lum[i] for i in range(w, w * (h - 1)) if 0 < i % w < w - 1 and on[i] and on[i - 1] and on[i + 1]
             and on[i - w] and on[i + w]]
    return len(vol) / (w * h), (sum(vol) / len(vol) if vol else 0.0), contrast(inner)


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
    print("blender_looks: Blender %s; recipe, look, density, coverage, luma and contrast: render / slice = ratio"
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
        coverage, vol_luma, vol_contrast = render_stats(png, br.PIXEL_DIFF)
        ref_luma, ref_contrast = slice_stats(slices[0])
        ratio = vol_luma / ref_luma if ref_luma > 0 else 0.0
        contrast_ratio = vol_contrast / ref_contrast if ref_contrast > 1e-6 else 0.0  # a flat slice: nothing to read
        pv = ob.data.materials[0].node_tree.nodes.get("vdbake_volume")
        density = pv.inputs["Density"].default_value if pv else float("nan")
        look = ob.data.materials[0].get("vdbake_look", "?")
        if look == "solid":
            ok, why = contrast_ratio >= MIN_SOLID_CONTRAST, "contrast %.2f (min %g)" % (contrast_ratio, MIN_SOLID_CONTRAST)
        else:
            ok, why = MIN_RATIO <= ratio <= MAX_RATIO, "luma %.2f (%g..%g)" % (ratio, MIN_RATIO, MAX_RATIO)
        ok = ok and coverage >= MIN_COVERAGE
        print("  %s %-12s %-5s density %6.1f  coverage %.3f  luma %.3f / %.3f = %.2f  contrast %.3f / %.3f = %.2f  (%.1f s)"
              % ("ok  " if ok else "FAIL", recipe, look, density, coverage, vol_luma, ref_luma, ratio,
                 vol_contrast, ref_contrast, contrast_ratio, time.time() - t0))
        if not ok:
            failures.append("%s (%s): %s, coverage %.3f (min %g)" % (recipe, look, why, coverage, MIN_COVERAGE))
        tiles.append((png, recipe))
    if a.sheet and tiles:
        contact_sheet(tiles, a.sheet, a.size)
        print("blender_looks: contact sheet %s (%s)" % (a.sheet, ", ".join(t[1] for t in tiles)))
    for f in failures:
        print("blender_looks: FAIL " + f, file=sys.stderr)
    print("blender_looks: %d of %d recipes read as their slice" % (len(recipes) - len(failures), len(recipes)))
    sys.exit(1 if failures else 0)


harness.run(main)
