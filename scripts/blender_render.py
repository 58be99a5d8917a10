"""Render a vdbake .vdb in Blender (Cycles, CPU) and optionally check the picture.

    blender -b --factory-startup -P scripts/blender_render.py -- \
        --vdb OUT/marble.vdb --out marble.png [--samples 16] [--resolution 256] [--check]
    blender -b --factory-startup -P scripts/blender_render.py -- \
        --vdb OUT/flame_0001.vdb --sequence --frame 2 --out flame.png --check-emission

A numbered file (name_0001.vdb next to name_0002.vdb, ...) loads as a Volume sequence
such that scene frame N shows name_000N.vdb; --frame picks the scene frame to render.

The scene is built from nothing so the result does not depend on the user's startup file:
one Volume object with a Principled Volume material driven by the file's grids
(density, color, and temperature/flame for blackbody emission), a camera framing the
volume's bounding box, a key and a fill sun, and a dark neutral world.

--check reads the written PNG back and fails (exit 1) unless the volume is visible and
colored; see check_image() for the thresholds and the numbers they were picked from.
--check-emission does the same for fire: the volume must be visible and a part of it
must glow bright and warm; see check_emission() and the EMISSION_* thresholds.

`blender -b -P` exits 0 even when the script raises, so every failure here ends in
sys.exit(1) to make the exit code usable from ctest.
"""

import argparse
import math
import os
import re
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

# --check-emission thresholds (PNG values 0..1). A pixel glows when R - B >= GLOW_MIN_RB
# and its luma (Rec. 709 weights on the sRGB values) is GLOW_MIN_LUMA above the
# background's; the check wants a fraction of the frame glowing, with the glow's mean
# colour orange to yellow. Measured with this scene (Blender 3.4.1, Debian 12) and the
# fire defaults (--kelvin 2500, --flame-strength 20, density x 1, smoke albedo 0.3) on
# flame.toml baked at voxel_size=0.03, frame 2 of a 1-2 sequence, 160 px / 12 samples
# (what tests/blender_flame.sh renders):
#   volume pixels 0.208, glowing pixels 0.102, glow mean rgb (0.987, 0.665, 0.194),
#   hue 35.6 deg, background luma 0.153
# Same bake at 96 px / 8 spp, 160 / 16, 256 / 16, 256 / 64: glowing 0.102-0.103, hue
# 35.5-35.7. Frame 1: 0.109. Frames 12 and 31 (seed 7): 0.082, 0.080. voxel_size 0.02 /
# 0.04: 0.059 / 0.070 (the camera frames a larger bounding box). --kelvin 2000 / 3000:
# 0.057 / 0.130, hue 30.7 / 36.7; --flame-strength 5: 0.047, hue 27.6; --density 3 / 10:
# 0.107 / 0.099, hue 32.3 / 27.2; --density 0: 0.096, hue 38.5 (emission ignores
# density). Cases that must fail measured:
#   --no-emission (same smoke, no blackbody)          glowing 0.000
#   density-only bake (flame.toml minus the flame and temperature grids), at the fire
#   defaults and at albedo 0.8 / density 10           glowing 0.000
#   marble.vdb (brown and cream, lit, no emission)    glowing 0.000
#   --kelvin 1500 --flame-strength 1 (too dim)        glowing 0.000
#   --kelvin 1200 --flame-strength 100 (deep red)     glowing 0.007, hue 23.9
#   --kelvin 8000 --flame-strength 1 (dim, pale)      glowing 0.009
#   --density 0 --no-emission (empty picture)         volume pixels 0.000
# So the glow minimum sits at 0.6x the lowest passing variant (0.047) and 3x the highest
# failing control (0.009), under a third of what the test measures; the hue window leaves 12 degrees
# below and 21 above everything that passed (27.2-38.5). Not caught: a temperature grid
# that fails to reach the shader. Cycles then uses --kelvin everywhere, which still looks
# like fire: with Temperature Attribute set to a missing name it measured glowing 0.144,
# hue 49.0, a pass.
EMISSION_MIN_VOLUME_FRACTION = 0.05
EMISSION_MIN_GLOW_FRACTION = 0.03
GLOW_MIN_RB = 0.30
GLOW_MIN_LUMA = 0.30
GLOW_MIN_HUE = 15.0
GLOW_MAX_HUE = 60.0


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    p = argparse.ArgumentParser(prog="blender -b --factory-startup -P scripts/blender_render.py --")
    p.add_argument("--vdb", required=True, help="OpenVDB file written by vdbake")
    p.add_argument("--out", required=True, help="PNG to write")
    p.add_argument("--samples", type=int, default=16, help="Cycles samples per pixel")
    p.add_argument("--resolution", type=int, default=256, help="square image size in pixels")
    p.add_argument("--density", type=float,
                   help="multiplier on the density grid (1 = grid value per metre). Default "
                        "10, which makes a 2 m block read as solid stone with soft edges; 1 "
                        "for a fire (a file with flame/temperature grids), where more "
                        "smoke makes the glow duller and redder")
    p.add_argument("--kelvin", type=float, default=2500.0,
                   help="colour temperature in K of a temperature grid value of 1.0 "
                        "(Blender multiplies the grid by the Temperature socket)")
    p.add_argument("--flame-strength", type=float, default=20.0,
                   help="Blackbody Intensity = flame grid x this. Brightness only: the "
                        "colour comes from the temperature. Cycles' physical blackbody "
                        "is dim at flame temperatures (at 2500 K about 0.7 per metre)")
    p.add_argument("--smoke", type=float,
                   help="gray albedo used when the file has no `color` grid: default 0.8, "
                        "or 0.3 (sooty smoke) for a fire")
    p.add_argument("--stats", metavar="JSON",
                   help="write the picture's coverage (fraction of pixels off the background, as "
                        "--check counts them) and mean pixel value (RGB, 0..1, whole frame) to JSON: "
                        "tests/blender_versions.sh compares Blenders with them")
    p.add_argument("--check", action="store_true",
                   help="after rendering, fail unless the volume is visible and colored")
    seq = p.add_mutually_exclusive_group()
    seq.add_argument("--sequence", dest="sequence", action="store_true", default=None,
                     help="load --vdb as one frame of a numbered sequence (name_0001.vdb, "
                          "name_0002.vdb, ...) and fail if it is not one; the default is to "
                          "do so when the name is numbered and its neighbours exist")
    seq.add_argument("--no-sequence", dest="sequence", action="store_false",
                     help="load only the --vdb file even if it is part of a sequence")
    p.add_argument("--frame", type=int,
                   help="scene frame to render; with a sequence, frame N shows name_000N.vdb "
                        "(default: the number in the --vdb name, else 1)")
    p.add_argument("--no-emission", action="store_true",
                   help="leave blackbody emission off even when the file has flame or "
                        "temperature grids (a control for --check-emission)")
    p.add_argument("--check-emission", action="store_true",
                   help="after rendering, fail unless the volume is visible and glows: a "
                        "part of the frame bright and warm (fire)")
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


def find_sequence(path):
    """(first, last, number of path) of the run of consecutive files numbered like path
    (name_0001.vdb, name_0002.vdb, ... with the same digit count), or None when the name
    carries no frame number. Blender takes the last run of digits before the extension
    as the frame number and substitutes the frame into it at the same width."""
    folder, base = os.path.split(os.path.abspath(path))
    m = re.match(r"^(.*?)(\d+)(\.vdb)$", base)
    if not m:
        return None
    prefix, digits, ext = m.groups()
    pattern = re.compile(re.escape(prefix) + r"(\d{%d})" % len(digits) + re.escape(ext) + "$")
    numbers = {int(m2.group(1)) for m2 in map(pattern.match, os.listdir(folder)) if m2}
    n = first = last = int(digits)
    while first - 1 in numbers:
        first -= 1
    while last + 1 in numbers:
        last += 1
    return first, last, n


def numbered(path, n):
    """path with its frame number replaced by n at the same width (flame_0001.vdb, 2 ->
    flame_0002.vdb), the file Blender reads for frame n of the sequence."""
    return re.sub(r"(\d+)(\.vdb)$", lambda m: "%0*d%s" % (len(m.group(1)), n, m.group(2)), path)


def load_volume(path, sequence, frame):
    # Blender 3.4 has no bpy.data.volumes.load(); a Volume data-block pointed at the file
    # is what object.volume_import makes too, minus the operator's context requirements.
    scene = bpy.context.scene
    name = os.path.splitext(os.path.basename(path))[0]
    vol = bpy.data.volumes.new(name)
    vol.filepath = os.path.abspath(path)

    run = find_sequence(path) if sequence is not False else None
    if sequence and (run is None or run[0] == run[1]):
        raise RuntimeError("--sequence: %s is not one of several numbered files "
                           "(name_0001.vdb, name_0002.vdb, ...)" % path)
    if run and run[0] < run[1]:
        first, last, n = run
        # Blender shows file number (scene frame - frame_start + 1 + frame_offset) while
        # scene frame - frame_start + 1 lies in 1..frame_duration (mode Clip: no volume
        # outside). frame_start = first and frame_offset = first - 1 make scene frame N
        # show file N for any first number; for a sequence from 0001 this is Start 1,
        # Offset 0, what Import OpenVDB with Detect Sequences sets up.
        vol.is_sequence = True
        vol.frame_start = first
        vol.frame_offset = first - 1
        vol.frame_duration = last - first + 1
        vol.sequence_mode = "CLIP"
        if frame is None:
            frame = n
        if not first <= frame <= last:
            raise RuntimeError("--frame %d is outside the sequence's files %d..%d"
                               % (frame, first, last))
        print("blender_render: sequence %s .. %s (Start %d, Offset %d, Frames %d)"
              % (numbered(name + ".vdb", first), numbered(name + ".vdb", last),
                 vol.frame_start, vol.frame_offset, vol.frame_duration))
    if frame is None:
        frame = 1
    ob = bpy.data.objects.new(name, vol)
    scene.collection.objects.link(ob)
    scene.frame_start = scene.frame_end = frame
    scene.frame_set(frame)
    # The bpy module (4.2) evaluated the new object at frame 0 without this.
    bpy.context.view_layer.update()

    # The evaluated volume holds the grids of the scene's current frame.
    ev = ob.evaluated_get(bpy.context.evaluated_depsgraph_get()).data
    if not ev.grids.load():
        # The bpy module 4.2 keeps the failed load of an evaluation before the frame was set
        # (file 0 of the sequence); loading once more reads the current frame's file.
        ev.grids.unload()
    if not ev.grids.load():
        raise RuntimeError("Blender could not read %s at frame %d: %s"
                           % (path, frame, ev.grids.error_message or "no file for this frame"))
    loaded = ev.grids.frame_filepath
    print("blender_render: frame %d shows %s" % (frame, loaded))
    if vol.is_sequence:
        # Check the mapping really is frame N -> file N, not an off-by-one neighbour.
        want = numbered(os.path.abspath(path), frame)
        if os.path.abspath(loaded) != want:
            raise RuntimeError("frame %d loaded %s, expected %s" % (frame, loaded, want))
    grids = {g.name: g.data_type for g in ev.grids}
    print("blender_render: grids %s" % ", ".join("%s (%s)" % kv for kv in sorted(grids.items())))
    if "density" not in grids:
        raise RuntimeError("%s has no `density` grid; nothing to render" % loaded)
    return ob, grids


def make_material(grids, density_scale, kelvin, emission=True, flame_strength=1.0, smoke=0.8):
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
        print("blender_render: no `color` grid, rendering with a gray albedo of %g" % smoke)
        pv.inputs["Color"].default_value = (smoke, smoke, smoke, 1.0)
    pv.inputs["Color Attribute"].default_value = ""

    # Fire: blackbody emission. Cycles' Principled Volume emits, per metre,
    #   blackbody_color(T) * sigma_SB / pi * 1e-6 * mix(1, T^4, Blackbody Intensity)
    # with T = Temperature socket (kelvin) * the grid named in Temperature Attribute, and
    # independent of density. So: temperature (0..1) x --kelvin is the colour temperature,
    # and flame (0..1, how much fire) x --flame-strength, through an Attribute node and a
    # Multiply, is Blackbody Intensity. The physical factor is small (0.7 at 2500 K, 0.09
    # at 1500 K), hence the strength. A file with only one of the two grids uses it for
    # both roles.
    emit_by = "flame" if "flame" in grids else "temperature" if "temperature" in grids else None
    temp_by = "temperature" if "temperature" in grids else emit_by
    if emit_by and not emission:
        print("blender_render: emission off (--no-emission)")
    elif emit_by:
        attr = nt.nodes.new("ShaderNodeAttribute")
        attr.location = (-600, -250)
        attr.attribute_type = "GEOMETRY"
        attr.attribute_name = emit_by
        mul = nt.nodes.new("ShaderNodeMath")
        mul.location = (-400, -250)
        mul.operation = "MULTIPLY"
        mul.inputs[1].default_value = flame_strength
        nt.links.new(attr.outputs["Fac"], mul.inputs[0])
        nt.links.new(mul.outputs["Value"], pv.inputs["Blackbody Intensity"])
        pv.inputs["Temperature Attribute"].default_value = temp_by
        pv.inputs["Temperature"].default_value = kelvin
        print("blender_render: blackbody emission, intensity from `%s`, temperature from "
              "`%s` (1.0 = %g K)" % (emit_by, temp_by, kelvin))
    if not emit_by or not emission:
        pv.inputs["Blackbody Intensity"].default_value = 0.0
    return mat


def world_bbox(ob):
    # A Volume object's bound_box is only valid once the depsgraph has evaluated it.
    bpy.context.view_layer.update()
    ev = ob.evaluated_get(bpy.context.evaluated_depsgraph_get())
    corners = [ob.matrix_world @ Vector(c) for c in ev.bound_box]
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


def frame_stats(path):
    """{"coverage", "mean"} of a rendered PNG: the fraction of pixels off the background (the
    corners' mean, PIXEL_DIFF as in check_image) and the mean of all R, G, B values."""
    img = bpy.data.images.load(os.path.abspath(path))
    w, h = img.size
    ch = img.channels
    px = img.pixels[:]
    bpy.data.images.remove(img)
    rgb = [px[i:i + 3] for i in range(0, w * h * ch, ch)]
    k = max(2, w // 20)
    corner = [rgb[y * w + x] for x0 in (0, w - k) for y0 in (0, h - k)
              for x in range(x0, x0 + k) for y in range(y0, y0 + k)]
    bg = [sum(c[i] for c in corner) / len(corner) for i in range(3)]
    covered = sum(1 for c in rgb if max(abs(c[i] - bg[i]) for i in range(3)) > PIXEL_DIFF)
    return {"coverage": covered / (w * h), "mean": sum(sum(c) for c in rgb) / (3 * w * h),
            "blender": bpy.app.version_string}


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


def check_emission(path):
    img = bpy.data.images.load(os.path.abspath(path))
    w, h = img.size
    ch = img.channels
    px = img.pixels[:]
    bpy.data.images.remove(img)
    if w == 0 or h == 0:
        raise RuntimeError("%s is empty" % path)

    def rgb(x, y):
        i = (y * w + x) * ch
        return px[i], px[i + 1], px[i + 2]

    def luma(c):  # Rec. 709 weights on the PNG's sRGB values: a brightness, not photometry
        return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]

    k = max(2, w // 20)
    corner = [rgb(x, y) for x0 in (0, w - k) for y0 in (0, h - k)
              for x in range(x0, x0 + k) for y in range(y0, y0 + k)]
    bg = [sum(c[i] for c in corner) / len(corner) for i in range(3)]
    bg_luma = luma(bg)

    n_vol = n_glow = 0
    glow_sum = [0.0, 0.0, 0.0]
    peak = 0.0
    for y in range(h):
        for x in range(w):
            c = rgb(x, y)
            if max(abs(c[i] - bg[i]) for i in range(3)) <= PIXEL_DIFF:
                continue
            n_vol += 1
            peak = max(peak, luma(c))
            if c[0] - c[2] >= GLOW_MIN_RB and luma(c) - bg_luma >= GLOW_MIN_LUMA:
                n_glow += 1
                for i in range(3):
                    glow_sum[i] += c[i]
    total = w * h
    vol_frac = n_vol / total
    glow_frac = n_glow / total
    glow_mean = [v / n_glow if n_glow else 0.0 for v in glow_sum]

    print("blender_render: emission check %s (%dx%d)" % (path, w, h))
    print("  background       rgb (%.3f, %.3f, %.3f), luma %.3f" % (tuple(bg) + (bg_luma,)))
    print("  volume pixels    %.3f of the frame  (min %.2f)" % (vol_frac, EMISSION_MIN_VOLUME_FRACTION))
    print("  peak luma        %.3f" % peak)
    print("  glowing pixels   %.3f of the frame  (min %.3f; R-B >= %.2f and luma >= background + %.2f)"
          % (glow_frac, EMISSION_MIN_GLOW_FRACTION, GLOW_MIN_RB, GLOW_MIN_LUMA))
    r, g, b = glow_mean
    # HSV hue of the glowing pixels' mean colour: 0 red, 30 orange, 60 yellow (degrees).
    hue = 60.0 * (g - b) / (r - b) if r > g >= b and r > b else float("nan")
    print("  glow mean rgb    (%.3f, %.3f, %.3f), hue %.1f deg  (%g..%g)"
          % (r, g, b, hue, GLOW_MIN_HUE, GLOW_MAX_HUE))

    failures = []
    if vol_frac < EMISSION_MIN_VOLUME_FRACTION:
        failures.append("volume covers only %.3f of the image (< %.2f): not visible"
                        % (vol_frac, EMISSION_MIN_VOLUME_FRACTION))
    if glow_frac < EMISSION_MIN_GLOW_FRACTION:
        failures.append("no fire: only %.4f of the image glows bright and warm (< %.3f); "
                        "is blackbody emission wired to the flame/temperature grids?"
                        % (glow_frac, EMISSION_MIN_GLOW_FRACTION))
    elif not GLOW_MIN_HUE <= hue <= GLOW_MAX_HUE:  # nan compares false: fails too
        failures.append("the glow is not orange-yellow: hue %.1f deg outside %g..%g "
                        "(is --kelvin or the temperature grid off?)"
                        % (hue, GLOW_MIN_HUE, GLOW_MAX_HUE))
    return failures


def main():
    args = parse_args()
    if not os.path.isfile(args.vdb):
        raise RuntimeError("no such file: %s" % args.vdb)
    if not bpy.app.build_options.openvdb:
        raise RuntimeError("this Blender was built without OpenVDB")

    clear_scene()
    ob, grids = load_volume(args.vdb, args.sequence, args.frame)
    fire = "flame" in grids or "temperature" in grids
    density = args.density if args.density is not None else 1.0 if fire else 10.0
    smoke = args.smoke if args.smoke is not None else 0.3 if fire else 0.8
    print("blender_render: density x %g%s" % (density, " (fire defaults)" if fire else ""))
    ob.data.materials.append(make_material(grids, density, args.kelvin,
                                           emission=not args.no_emission,
                                           flame_strength=args.flame_strength, smoke=smoke))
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

    if args.stats:
        import json
        stats = frame_stats(args.out)
        print("blender_render: coverage %.3f, mean pixel %.4f" % (stats["coverage"], stats["mean"]))
        with open(args.stats, "w") as f:
            json.dump(stats, f)
    failures = []
    if args.check:
        failures += check_image(args.out)
    if args.check_emission:
        failures += check_emission(args.out)
    if args.check or args.check_emission:
        if failures:
            for f in failures:
                print("blender_render: CHECK FAILED: " + f, file=sys.stderr)
            sys.exit(1)
        print("blender_render: check passed")


def leave(code):
    """Exit without Python's shutdown: the bpy module (4.2) can crash in it after a render."""
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


if __name__ == "__main__":
    try:
        main()
        leave(0)
    except SystemExit as e:
        leave(e.code if isinstance(e.code, int) else 1)
    except BaseException:
        traceback.print_exc()
        print("blender_render: FAILED", file=sys.stderr)
        leave(1)
