"""Render a vdbake .vdb in Blender (Cycles, CPU) and optionally check the picture.

    blender -b --factory-startup -P scripts/blender_render.py -- \
        --vdb OUT/marble.vdb --out marble.png [--samples 16] [--resolution 256] [--check]

The scene is built from nothing so the result does not depend on the user's startup file:
one Volume object with a Principled Volume material driven by the file's grids
(density, color, and temperature/flame for blackbody emission), a camera framing the
volume's bounding box, a key and a fill sun, and a dark neutral world.

--check reads the written PNG back and fails (exit 1) unless the volume is visible and
colored; see check_image() for the thresholds and the numbers they were picked from.

`blender -b -P` exits 0 even when the script raises, so every failure here ends in
sys.exit(1) to make the exit code usable from ctest.
"""

import argparse
import math
import os
import sys
import time
import traceback

import bpy
from mathutils import Vector

# World colour (linear). Dark so the volume stands out, neutral so any hue in the picture
# comes from the volume's colour grid and not from the environment.
BACKGROUND = (0.02, 0.02, 0.02)

# --check thresholds. Measured with this exact scene (Blender 3.4.1, Debian 12) on
# marble.toml baked at voxel_size=0.025, rendered at 160 px / 12 samples:
#   volume pixels               0.464 of the frame (the cube seen corner-on)
#   mean HSV saturation         0.151
#   warmth (R-B)/mean channel   0.135 (mean rgb 0.361, 0.342, 0.315: browns and creams)
# 96 px / 8 samples and 256 px / 16 samples measured the same to +-0.005; --density 2
# gave saturation 0.115, warmth 0.117. Cases that must fail measured:
#   bake without a `color` grid (gray albedo)     saturation 0.000, warmth 0.000
#   Attribute node pointed at a missing grid      saturation 0.000, warmth 0.000 (black)
#   --density 0 (nothing visible)                 volume pixels 0.000
# The thresholds sit at a quarter to a half of the marble values: nowhere near the
# failing cases, and clear of noise, resolution and voxel-size changes.
MIN_VOLUME_FRACTION = 0.10
MIN_MEAN_SATURATION = 0.06
MIN_WARMTH = 0.04
# A pixel belongs to the volume when some channel differs from the background by more
# than this (PNG values 0..1, ~10/255): well above 8-bit rounding, and the background
# itself is noise-free because the camera sees the constant world colour directly.
PIXEL_DIFF = 0.04


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    p = argparse.ArgumentParser(prog="blender -b --factory-startup -P scripts/blender_render.py --")
    p.add_argument("--vdb", required=True, help="OpenVDB file written by vdbake")
    p.add_argument("--out", required=True, help="PNG to write")
    p.add_argument("--samples", type=int, default=16, help="Cycles samples per pixel")
    p.add_argument("--resolution", type=int, default=256, help="square image size in pixels")
    p.add_argument("--density", type=float, default=10.0,
                   help="multiplier on the density grid (1 = grid value per metre); the "
                        "default makes a 2 m block read as solid stone with soft edges")
    p.add_argument("--kelvin", type=float, default=1500.0,
                   help="temperature in K that a temperature/flame value of 1.0 maps to "
                        "(Blender multiplies the grid by the Temperature socket)")
    p.add_argument("--check", action="store_true",
                   help="after rendering, fail unless the volume is visible and colored")
    return p.parse_args(argv)


def clear_scene():
    # --factory-startup still brings the default cube, camera and light; remove every
    # object and orphan data-block so only what this script adds is rendered.
    for ob in list(bpy.data.objects):
        bpy.data.objects.remove(ob, do_unlink=True)
    for coll in (bpy.data.meshes, bpy.data.materials, bpy.data.cameras, bpy.data.lights,
                 bpy.data.volumes):
        for block in list(coll):
            coll.remove(block)


def load_volume(path):
    # Blender 3.4 has no bpy.data.volumes.load(); a Volume data-block pointed at the file
    # is what object.volume_import makes too, minus the operator's context requirements.
    name = os.path.splitext(os.path.basename(path))[0]
    vol = bpy.data.volumes.new(name)
    vol.filepath = os.path.abspath(path)
    if not vol.grids.load():
        raise RuntimeError("Blender could not read %s: %s" % (path, vol.grids.error_message))
    grids = {g.name: g.data_type for g in vol.grids}
    print("blender_render: grids %s" % ", ".join("%s (%s)" % kv for kv in sorted(grids.items())))
    if "density" not in grids:
        raise RuntimeError("%s has no `density` grid; nothing to render" % path)
    ob = bpy.data.objects.new(name, vol)
    bpy.context.scene.collection.objects.link(ob)
    return ob, grids


def make_material(grids, density_scale, kelvin):
    mat = bpy.data.materials.new("vdbake_volume")
    mat.use_nodes = True
    nt = mat.node_tree
    nt.nodes.clear()
    out = nt.nodes.new("ShaderNodeOutputMaterial")
    pv = nt.nodes.new("ShaderNodeVolumePrincipled")
    pv.location = (-300, 0)
    nt.links.new(pv.outputs["Volume"], out.inputs["Volume"])

    # Density: the socket multiplies the grid named in Density Attribute.
    pv.inputs["Density Attribute"].default_value = "density"
    pv.inputs["Density"].default_value = density_scale

    # Colour through an Attribute node rather than the Color Attribute socket: the socket
    # would multiply the grid by the Color input (0.5 gray by default) and halve it.
    if "color" in grids:
        attr = nt.nodes.new("ShaderNodeAttribute")
        attr.location = (-600, 0)
        attr.attribute_type = "GEOMETRY"
        attr.attribute_name = "color"
        nt.links.new(attr.outputs["Color"], pv.inputs["Color"])
    else:
        print("blender_render: warning: no `color` grid, rendering with a gray albedo")
        pv.inputs["Color"].default_value = (0.8, 0.8, 0.8, 1.0)
    pv.inputs["Color Attribute"].default_value = ""

    # Fire: blackbody emission, temperature = Temperature socket * grid value. Prefer a
    # real temperature grid; a flame grid (0..1 fire amount) is the next best driver.
    emitter = "temperature" if "temperature" in grids else "flame" if "flame" in grids else None
    if emitter:
        pv.inputs["Blackbody Intensity"].default_value = 1.0
        pv.inputs["Temperature Attribute"].default_value = emitter
        pv.inputs["Temperature"].default_value = kelvin
        print("blender_render: blackbody emission from `%s` (1.0 = %g K)" % (emitter, kelvin))
    else:
        pv.inputs["Blackbody Intensity"].default_value = 0.0
    return mat


def world_bbox(ob):
    # A Volume object's bound_box is only valid once the depsgraph has evaluated it.
    bpy.context.view_layer.update()
    corners = [ob.matrix_world @ Vector(c) for c in ob.bound_box]
    lo = Vector([min(c[i] for c in corners) for i in range(3)])
    hi = Vector([max(c[i] for c in corners) for i in range(3)])
    if (hi - lo).length == 0:
        raise RuntimeError("volume has an empty bounding box (no active voxels?)")
    return lo, hi


def add_camera_and_light(lo, hi):
    scene = bpy.context.scene
    center = (lo + hi) / 2
    radius = (hi - lo).length / 2  # bounding sphere: frames the box from any direction

    cam_data = bpy.data.cameras.new("camera")
    cam = bpy.data.objects.new("camera", cam_data)
    scene.collection.objects.link(cam)
    # Three-quarter view from above (Z up) so three faces of a box show, with the light
    # coming from the side so the faces get different shading.
    view_dir = Vector((1.0, -1.3, 0.8)).normalized()
    fov = cam_data.angle  # square render: horizontal and vertical field of view agree
    dist = radius / math.sin(fov / 2) * 1.02
    cam.location = center + view_dir * dist
    cam.rotation_euler = (-view_dir).to_track_quat("-Z", "Y").to_euler()
    cam_data.clip_start = max(0.001, (dist - radius) * 0.5)
    cam_data.clip_end = (dist + radius) * 2
    scene.camera = cam

    sun_data = bpy.data.lights.new("sun", "SUN")
    sun_data.energy = 4.0
    sun_data.angle = math.radians(5)
    sun = bpy.data.objects.new("sun", sun_data)
    scene.collection.objects.link(sun)
    light_dir = Vector((-0.6, -1.0, 1.2)).normalized()  # direction towards the light
    sun.rotation_euler = (-light_dir).to_track_quat("-Z", "Y").to_euler()

    # Weak fill from the camera's right: the world is nearly black, so without it the
    # face turned away from the key light renders black and shows neither veins nor colour.
    fill_data = bpy.data.lights.new("fill", "SUN")
    fill_data.energy = 1.0
    fill_data.angle = math.radians(20)
    fill = bpy.data.objects.new("fill", fill_data)
    scene.collection.objects.link(fill)
    fill_dir = Vector((1.2, 0.2, 0.3)).normalized()
    fill.rotation_euler = (-fill_dir).to_track_quat("-Z", "Y").to_euler()


def setup_render(out_path, samples, resolution):
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.cycles.use_adaptive_sampling = False
    # Two volume bounces: with single scattering (the default, 0) light stone reads as
    # dark smoke; bounces brighten the cream veins and bring out their hue, ~35% slower.
    scene.cycles.volume_bounces = 2
    # Debian's Blender is built without OpenImageDenoise and the factory default has
    # denoising on: the render then fails with "Build without OpenImageDenoiser".
    scene.cycles.use_denoising = False
    scene.view_layers[0].cycles.denoising_store_passes = False
    scene.render.resolution_x = resolution
    scene.render.resolution_y = resolution
    scene.render.resolution_percentage = 100
    scene.render.film_transparent = False
    # Standard, not Filmic: the PNG then holds the sRGB encoding of the linear render, so
    # the ramp's colours come out as authored and --check measures them undistorted.
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.view_settings.exposure = 0.0
    scene.view_settings.gamma = 1.0

    world = bpy.data.worlds.new("world")
    world.use_nodes = True
    bg = world.node_tree.nodes["Background"]
    bg.inputs["Color"].default_value = BACKGROUND + (1.0,)
    bg.inputs["Strength"].default_value = 1.0
    scene.world = world

    scene.render.image_settings.file_format = "PNG"
    scene.render.image_settings.color_mode = "RGB"
    scene.render.image_settings.color_depth = "8"
    scene.render.filepath = os.path.abspath(out_path)


def check_image(path):
    img = bpy.data.images.load(os.path.abspath(path))
    w, h = img.size
    ch = img.channels
    px = img.pixels[:]  # float copy of the 8-bit PNG, rows bottom to top
    if w == 0 or h == 0:
        raise RuntimeError("%s is empty" % path)

    def rgb(x, y):
        i = (y * w + x) * ch
        return px[i], px[i + 1], px[i + 2]

    # Background from the four corners, which the bounding-sphere framing leaves empty.
    k = max(2, w // 20)
    corner = [rgb(x, y) for x0 in (0, w - k) for y0 in (0, h - k)
              for x in range(x0, x0 + k) for y in range(y0, y0 + k)]
    bg = [sum(c[i] for c in corner) / len(corner) for i in range(3)]

    n = 0
    sat = r_sum = g_sum = b_sum = 0.0
    for y in range(h):
        for x in range(w):
            r, g, b = rgb(x, y)
            if max(abs(r - bg[0]), abs(g - bg[1]), abs(b - bg[2])) <= PIXEL_DIFF:
                continue
            n += 1
            hi, lo = max(r, g, b), min(r, g, b)
            sat += (hi - lo) / hi if hi > 0 else 0.0
            r_sum += r
            g_sum += g
            b_sum += b
    frac = n / (w * h)
    mean_sat = sat / n if n else 0.0
    mean = [s / n if n else 0.0 for s in (r_sum, g_sum, b_sum)]
    bpy.data.images.remove(img)

    print("blender_render: check %s (%dx%d)" % (path, w, h))
    print("  background       rgb (%.3f, %.3f, %.3f)" % tuple(bg))
    print("  volume pixels    %.3f of the frame  (min %.2f)" % (frac, MIN_VOLUME_FRACTION))
    print("  volume mean rgb  (%.3f, %.3f, %.3f)" % tuple(mean))
    print("  mean saturation  %.3f  (min %.2f)" % (mean_sat, MIN_MEAN_SATURATION))
    # Warmth relative to brightness, so exposure and lighting changes do not move it.
    level = sum(mean) / 3
    warmth = (mean[0] - mean[2]) / level if level > 0 else 0.0
    print("  warmth (R-B)/avg %.3f  (min %.2f)" % (warmth, MIN_WARMTH))

    failures = []
    if frac < MIN_VOLUME_FRACTION:
        failures.append("volume covers only %.3f of the image (< %.2f): not visible"
                        % (frac, MIN_VOLUME_FRACTION))
    if mean_sat < MIN_MEAN_SATURATION:
        failures.append("volume is gray: mean saturation %.3f < %.2f (is the color grid wired?)"
                        % (mean_sat, MIN_MEAN_SATURATION))
    if warmth < MIN_WARMTH:
        failures.append("volume is not warm: (R-B)/avg %.3f < %.2f (the marble ramp is brown/cream)"
                        % (warmth, MIN_WARMTH))
    return failures


def main():
    args = parse_args()
    if not os.path.isfile(args.vdb):
        raise RuntimeError("no such file: %s" % args.vdb)
    if not bpy.app.build_options.openvdb:
        raise RuntimeError("this Blender was built without OpenVDB")

    clear_scene()
    ob, grids = load_volume(args.vdb)
    ob.data.materials.append(make_material(grids, args.density, args.kelvin))
    lo, hi = world_bbox(ob)
    print("blender_render: bounding box (%.3f, %.3f, %.3f) .. (%.3f, %.3f, %.3f)"
          % (tuple(lo) + tuple(hi)))
    add_camera_and_light(lo, hi)
    setup_render(args.out, args.samples, args.resolution)

    # A PNG left over from an earlier run must not pass for this render's output.
    if os.path.exists(args.out):
        os.remove(args.out)
    t0 = time.time()
    bpy.ops.render.render(write_still=True)
    print("blender_render: rendered %s in %.1f s (%d px, %d samples)"
          % (args.out, time.time() - t0, args.resolution, args.samples))
    if not os.path.isfile(args.out):
        raise RuntimeError("render finished but %s was not written" % args.out)

    if args.check:
        failures = check_image(args.out)
        if failures:
            for f in failures:
                print("blender_render: CHECK FAILED: " + f, file=sys.stderr)
            sys.exit(1)
        print("blender_render: check passed")


if __name__ == "__main__":
    try:
        main()
    except SystemExit:
        raise
    except BaseException:
        traceback.print_exc()
        print("blender_render: FAILED", file=sys.stderr)
        sys.exit(1)
