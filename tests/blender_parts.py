"""Render a frame's farm parts side by side and its merged file, and compare the pictures.

    blender -b --factory-startup --python-exit-code 1 -P tests/blender_parts.py -- \
        --merged OUT/marble.vdb --parts OUT/marble.part01of04.vdb ... --out-dir DIR \
        --voxel-size V [--resolution 160] [--samples 16] [--density 10] [--closeup VOXELS] \
        [--max-seam-ratio F] [--max-elsewhere-ratio F] [--max-seam-bias F] [--controls]

One scene (scripts/blender_render.py's material, camera, lights, world and Cycles settings),
rendered at the same samples and seed (noise.png excepted):
  merged.png       the merged .vdb as one Volume object
  noise.png        the same with another seed: what sampling noise alone moves a pixel by
  parts.png        every part as its own Volume object, one shared material, no overlap
The camera frames the merged file's bounding box in every render (or, --closeup, looks square
onto a face where the seams cross it, a voxel then many pixels wide). Each pixel is classed
"seam" when it lies within SEAM_RADIUS_VOXELS of a seam (a plane between two parts, where it
meets a face of the volume turned to the camera), else "elsewhere"; the comparison prints
the max and mean |parts - merged| of each class (16-bit PNG values 0..1, max over channels)
beside the noise render's, and fails (exit 1) when a figure exceeds its limit. With
--controls two broken renders must fail the same comparison: the part nearest the camera
left out, and that part moved one voxel off its neighbours.
"""

import argparse
import math
import os
import sys
import traceback

import bpy
from bpy_extras.object_utils import world_to_camera_view
from mathutils import Vector

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
import blender_render as br  # noqa: E402  (needs the path above)

# Pixels within this distance of a projected seam line count as "seam": 1.5 voxels (Cycles'
# trilinear lookup reaches one voxel across a border) but at least 3 px, for the line's
# rasterisation. Framing the whole bake, a voxel is about 1.1 px (marble at voxel_size 0.025 at
# 160 px), so 3 px; in a --closeup, 1.5 voxels.
SEAM_RADIUS_VOXELS = 1.5
SEAM_RADIUS_MIN_PX = 3.0


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    p = argparse.ArgumentParser(prog="blender -b --factory-startup -P tests/blender_parts.py --")
    p.add_argument("--merged", required=True, help="the frame's merged .vdb")
    p.add_argument("--parts", nargs="+", required=True, help="the frame's part files")
    p.add_argument("--out-dir", required=True, help="where the PNGs go")
    p.add_argument("--resolution", type=int, default=160)
    p.add_argument("--samples", type=int, default=16)
    p.add_argument("--density", type=float, default=10.0,
                   help="multiplier on the density grid (scripts/blender_render.py's default 10)")
    p.add_argument("--voxel-size", type=float, required=True, help="the bake's voxel size (world units)")
    p.add_argument("--max-seam-ratio", type=float, default=float("inf"),
                   help="limit on mean |parts - merged| / mean |noise - merged| over the seam pixels")
    p.add_argument("--max-elsewhere-ratio", type=float, default=float("inf"),
                   help="the same over the other pixels")
    p.add_argument("--max-seam-bias", type=float, default=float("inf"),
                   help="limit on |mean (parts - merged)| over the seam pixels (0..1)")
    p.add_argument("--closeup", type=float, metavar="VOXELS",
                   help="look square onto a face where the seams cross it, VOXELS voxels across "
                        "(the default frames the whole bake)")
    p.add_argument("--controls", action="store_true",
                   help="also render part 1 left out and part 1 one voxel off; both must fail")
    return p.parse_args(argv)


def volume_object(path):
    vol = bpy.data.volumes.new(os.path.splitext(os.path.basename(path))[0])
    vol.filepath = os.path.abspath(path)
    ob = bpy.data.objects.new(vol.name, vol)
    bpy.context.scene.collection.objects.link(ob)
    ev = ob.evaluated_get(bpy.context.evaluated_depsgraph_get()).data
    if not ev.grids.load():
        raise RuntimeError("Blender could not read %s: %s" % (path, ev.grids.error_message))
    return ob, {g.name: g.data_type for g in ev.grids}


def render(path, seed):
    scene = bpy.context.scene
    scene.cycles.seed = seed
    scene.render.filepath = os.path.abspath(path)
    if os.path.exists(path):
        os.remove(path)  # a picture left by an earlier run must not pass for this one
    bpy.ops.render.render(write_still=True)
    if not os.path.isfile(path):
        raise RuntimeError("render finished but %s was not written" % path)
    img = bpy.data.images.load(os.path.abspath(path))
    w, h, ch = img.size[0], img.size[1], img.channels
    px = img.pixels[:]
    bpy.data.images.remove(img)
    return w, h, [px[i * ch:i * ch + 3] for i in range(w * h)]


def seams(boxes, tolerance):
    """The planes between parts: (axis, coordinate), from the parts' world boxes. Two parts
    meet where one's upper face and the other's lower face lie within `tolerance` (Blender
    snaps bounding boxes to 8^3 leaves; parts are leaf aligned, so they are a voxel apart)."""
    found = set()
    for lo_a, hi_a in boxes:
        for lo_b, _ in boxes:
            for axis in range(3):
                if abs(hi_a[axis] - lo_b[axis]) < tolerance:
                    found.add((axis, round((hi_a[axis] + lo_b[axis]) / 2, 6)))
    return sorted(found)


def seam_segments(planes, lo, hi, cam_pos):
    """World segments where each seam plane cuts a face of the box [lo, hi] seen from cam_pos."""
    segs = []
    for axis, c in planes:
        for face_axis in range(3):
            if face_axis == axis:
                continue
            for side, v in ((-1, lo[face_axis]), (1, hi[face_axis])):
                if (cam_pos[face_axis] - v) * side <= 0:
                    continue  # the face is turned away from the camera
                other = 3 - axis - face_axis
                a, b = Vector(lo), Vector(lo)
                a[axis] = b[axis] = c
                a[face_axis] = b[face_axis] = v
                a[other], b[other] = lo[other], hi[other]
                segs.append((a, b))
    return segs


def closeup_camera(planes, lo, hi, voxels, voxel_size):
    """A camera square onto a face of the box, centred where the seams cross it, showing
    `voxels` voxels across: a seam then spans many pixels. The face is one a seam crosses, of
    those the overview camera sees, best lit by the key light first: +z, -y, +x (the key
    light's direction is (-0.6, -1, 1.2): +x gets only the fill). Returns pixels per voxel."""
    scene = bpy.context.scene
    seam_axes = {a for a, _ in planes}
    face = next(a for a in (2, 1, 0) if seam_axes - {a})
    side = -1 if face == 1 else 1
    centre = (lo + hi) / 2
    for a, c in planes:
        if a != face:
            centre[a] = c
    centre[face] = hi[face] if side > 0 else lo[face]
    normal = Vector((0, 0, 0))
    normal[face] = side
    cam = scene.camera
    half_angle = cam.data.angle / 2
    dist = voxels * voxel_size / 2 / math.tan(half_angle)
    cam.location = centre + normal * dist
    cam.rotation_euler = (-normal).to_track_quat("-Z", "Z" if face != 2 else "Y").to_euler()
    cam.data.clip_start = dist * 0.1
    cam.data.clip_end = dist + (hi - lo).length * 2
    print("blender_parts: close-up of the %s%s face at (%.3f, %.3f, %.3f), %g voxels across"
          % ("+" if side > 0 else "-", "xyz"[face], centre.x, centre.y, centre.z, voxels))
    return scene.render.resolution_x / voxels


def seam_mask(segs, w, h, radius):
    scene = bpy.context.scene
    cam = scene.camera
    lines = []
    for a, b in segs:
        pa, pb = (world_to_camera_view(scene, cam, p) for p in (a, b))
        lines.append(((pa.x * w, pa.y * h), (pb.x * w, pb.y * h)))
    mask = []
    for y in range(h):
        for x in range(w):
            px, py = x + 0.5, y + 0.5  # the pixel's centre; image rows run bottom to top, as PNG pixels load
            best = float("inf")
            for (ax, ay), (bx, by) in lines:
                dx, dy = bx - ax, by - ay
                t = max(0.0, min(1.0, ((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy or 1.0)))
                best = min(best, ((px - ax - t * dx) ** 2 + (py - ay - t * dy) ** 2) ** 0.5)
            mask.append(best <= radius)
    return mask


def stats(a, b, mask, want):
    """(pixels, max |a - b|, mean |a - b|, mean a - b) over the pixels whose mask is `want`;
    per pixel the channel of largest |difference|, and for the signed mean the mean channel
    (noise averages out of it; a seam that darkens or brightens does not)."""
    pairs = [(p, q) for p, q, m in zip(a, b, mask) if m == want]
    if not pairs:
        return 0, 0.0, 0.0, 0.0
    diffs = [max(abs(p[i] - q[i]) for i in range(3)) for p, q in pairs]
    signed = sum(sum(p) - sum(q) for p, q in pairs) / 3
    return len(pairs), max(diffs), sum(diffs) / len(pairs), signed / len(pairs)


def load_parts(paths, grids, mat):
    obs, boxes = [], []
    for path in paths:
        ob, part_grids = volume_object(path)
        if sorted(part_grids) != sorted(grids):
            raise RuntimeError("%s has grids %s, the merged file %s" % (path, sorted(part_grids), sorted(grids)))
        ob.data.materials.append(mat)
        obs.append(ob)
        boxes.append(br.world_bbox(ob))
    return obs, boxes


def compare(label, img, img_merged, img_noise, mask, limits):
    """Prints the figures of `img` against the merged render beside sampling noise's, and
    returns the limits it breaks."""
    figures = {}
    for name, other in ((label, img), ("noise", img_noise)):
        for where, want in (("seam", True), ("elsewhere", False)):
            n, mx, mean, bias = stats(other, img_merged, mask, want)
            figures[name, where] = (mx, mean, bias)
            print("blender_parts: %-8s vs merged, %-9s (%5d px): max |diff| %.4f, mean %.5f, mean signed %+.5f"
                  " (x255: %.1f, %.2f, %+.2f)" % (name, where, n, mx, mean, bias, mx * 255, mean * 255, bias * 255))
    seam_ratio = figures[label, "seam"][1] / max(figures["noise", "seam"][1], 1e-9)
    else_ratio = figures[label, "elsewhere"][1] / max(figures["noise", "elsewhere"][1], 1e-9)
    bias = figures[label, "seam"][2]
    print("blender_parts: %s: mean |diff| / noise's: seam %.3f, elsewhere %.3f; seam bias %+.5f"
          % (label, seam_ratio, else_ratio, bias))
    broken = []
    if seam_ratio > limits.max_seam_ratio:
        broken.append("%s: seam pixels differ %.2fx as much as sampling noise moves them (> %g)"
                      % (label, seam_ratio, limits.max_seam_ratio))
    if else_ratio > limits.max_elsewhere_ratio:
        broken.append("%s: pixels away from the seams differ %.2fx as much as sampling noise (> %g)"
                      % (label, else_ratio, limits.max_elsewhere_ratio))
    if abs(bias) > limits.max_seam_bias:
        broken.append("%s: seam pixels are %+.4f brighter on average (|bias| > %g)" % (label, bias, limits.max_seam_bias))
    return broken


def main():
    args = parse_args()
    if not bpy.app.build_options.openvdb:
        raise RuntimeError("this Blender was built without OpenVDB")
    br.clear_scene()
    merged, grids = volume_object(args.merged)
    mat = br.make_material(grids, args.density, 2500.0, emission=False, smoke=0.8)
    merged.data.materials.append(mat)
    lo, hi = br.world_bbox(merged)
    obs, boxes = load_parts(args.parts, grids, mat)
    # Faces of neighbouring parts lie within a voxel; any gap under a quarter of the thinnest
    # part's side tells neighbours from parts that only share a plane far off.
    planes = seams(boxes, 0.25 * min(min(hb[i] - lb[i] for i in range(3)) for lb, hb in boxes))
    if not planes:
        raise RuntimeError("the parts' boxes share no face: not one frame's parts?")
    br.add_camera_and_light(lo, hi)
    os.makedirs(args.out_dir, exist_ok=True)
    br.setup_render(os.path.join(args.out_dir, "merged.png"), args.samples, args.resolution)
    scene = bpy.context.scene
    scene.render.image_settings.color_depth = "16"  # finer than 8 bits: the seams' figures are small
    voxel_px = args.resolution / ((hi - lo).length / args.voxel_size)  # about, for the overview
    if args.closeup:
        voxel_px = closeup_camera(planes, lo, hi, args.closeup, args.voxel_size)
    radius = max(SEAM_RADIUS_MIN_PX, SEAM_RADIUS_VOXELS * voxel_px)

    for ob in obs:
        ob.hide_render = True
    w, h, img_merged = render(os.path.join(args.out_dir, "merged.png"), 0)
    _, _, img_noise = render(os.path.join(args.out_dir, "noise.png"), 1)
    merged.hide_render = True
    for ob in obs:
        ob.hide_render = False
    _, _, img_parts = render(os.path.join(args.out_dir, "parts.png"), 0)

    mask = seam_mask(seam_segments(planes, lo, hi, scene.camera.location), w, h, radius)
    print("blender_parts: %d parts, seam planes %s; %d of %d pixels within %.1f px of a seam"
          % (len(args.parts), ", ".join("%s=%g" % ("xyz"[a], c) for a, c in planes), sum(mask), w * h, radius))
    failures = compare("parts", img_parts, img_merged, img_noise, mask, args)

    if args.controls:
        # The comparison must catch what a broken farm would show: a part missing, and a part
        # one voxel out of place (a gap along each seam above it, its texture shifted). The part
        # is the one nearest the camera, so that it is in view.
        cam_pos = scene.camera.location
        near = min(range(len(obs)), key=lambda i: ((boxes[i][0] + boxes[i][1]) / 2 - cam_pos).length)
        ob, (lo_n, hi_n) = obs[near], boxes[near]
        ob.hide_render = True
        _, _, img = render(os.path.join(args.out_dir, "control_missing.png"), 0)
        ob.hide_render = False
        if not compare("missing", img, img_merged, img_noise, mask, args):
            failures.append("control: the render without part %d passed the comparison" % (near + 1))
        for axis in range(3):
            if any(a == axis and abs(c - hi_n[axis]) < 0.25 * (hi_n[axis] - lo_n[axis]) for a, c in planes):
                ob.location[axis] -= args.voxel_size
        print("blender_parts: control: part %d moved by (%g, %g, %g)" % ((near + 1,) + tuple(ob.location)))
        _, _, img = render(os.path.join(args.out_dir, "control_shifted.png"), 0)
        if not compare("shifted", img, img_merged, img_noise, mask, args):
            failures.append("control: the render with part %d one voxel off passed the comparison" % (near + 1))

    for f in failures:
        print("blender_parts: CHECK FAILED: " + f, file=sys.stderr)
    if failures:
        sys.exit(1)
    print("blender_parts: check passed" + (" (and both controls failed it)" if args.controls else ""))


if __name__ == "__main__":
    try:
        main()
    except SystemExit:
        raise
    except BaseException:
        traceback.print_exc()
        print("blender_parts: FAILED", file=sys.stderr)
        sys.exit(1)
