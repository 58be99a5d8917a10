"""Render a frame's farm parts side by side and its merged file, and compare the pictures.

    blender -b --factory-startup --python-exit-code 1 -P tests/blender_parts.py -- \
        --merged OUT/marble.vdb --parts OUT/marble.part01of04.vdb ... --out-dir DIR \
        [--resolution 160] [--samples 16] [--max-seam F --max-mean F --max-noise-ratio F]
        [--expect-fail]

One scene (scripts/blender_render.py's material, camera, lights, world and Cycles settings),
rendered three times at the same samples and seed:
  merged.png       the merged .vdb as one Volume object
  noise.png        the same with another seed: what sampling noise alone moves a pixel by
  parts.png        every part as its own Volume object, one shared material, no overlap
The camera frames the merged file's bounding box in every render. Each pixel is classed
"seam" when it lies within SEAM_RADIUS_PX of a seam (a plane between two parts, where it
meets a face of the volume turned to the camera), else "elsewhere"; the comparison prints
the max and mean |parts - merged| of each class (16-bit PNG values 0..1, max over channels)
beside the noise render's, and fails (exit 1) when a figure exceeds its limit. With
--expect-fail the comparison must fail (a control: parts missing must not pass).
"""

import argparse
import os
import sys
import traceback

import bpy
from bpy_extras.object_utils import world_to_camera_view
from mathutils import Vector

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
import blender_render as br  # noqa: E402  (needs the path above)

# Pixels within this distance of a projected seam line count as "seam". A voxel here is about
# 1.1 px (marble at voxel_size 0.025 framed at 160 px); Cycles' trilinear lookup reaches one voxel
# across a border, so 3 px covers the seam with room for the line's rasterisation.
SEAM_RADIUS_PX = 3.0


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    p = argparse.ArgumentParser(prog="blender -b --factory-startup -P tests/blender_parts.py --")
    p.add_argument("--merged", required=True, help="the frame's merged .vdb")
    p.add_argument("--parts", nargs="+", required=True, help="the frame's part files")
    p.add_argument("--out-dir", required=True, help="where the PNGs go")
    p.add_argument("--resolution", type=int, default=160)
    p.add_argument("--samples", type=int, default=16)
    p.add_argument("--max-seam", type=float, help="limit on the mean |difference| of seam pixels")
    p.add_argument("--max-mean", type=float, help="limit on the mean |difference| elsewhere")
    p.add_argument("--max-noise-ratio", type=float,
                   help="limit on (max |parts - merged| elsewhere) / (max |noise - merged| elsewhere)")
    p.add_argument("--expect-fail", action="store_true", help="the comparison must fail")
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


def seam_mask(segs, w, h):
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
            mask.append(best <= SEAM_RADIUS_PX)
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


def main():
    args = parse_args()
    if not bpy.app.build_options.openvdb:
        raise RuntimeError("this Blender was built without OpenVDB")
    br.clear_scene()
    merged, grids = volume_object(args.merged)
    mat = br.make_material(grids, 10.0, 2500.0, emission=False, smoke=0.8)
    merged.data.materials.append(mat)
    lo, hi = br.world_bbox(merged)
    br.add_camera_and_light(lo, hi)
    os.makedirs(args.out_dir, exist_ok=True)
    br.setup_render(os.path.join(args.out_dir, "merged.png"), args.samples, args.resolution)
    scene = bpy.context.scene
    scene.render.image_settings.color_depth = "16"  # finer than 8 bits: the seams' figures are small
    w, h, img_merged = render(os.path.join(args.out_dir, "merged.png"), 0)
    _, _, img_noise = render(os.path.join(args.out_dir, "noise.png"), 1)

    scene.collection.objects.unlink(merged)
    boxes = []
    for path in args.parts:
        ob, part_grids = volume_object(path)
        if sorted(part_grids) != sorted(grids):
            raise RuntimeError("%s has grids %s, the merged file %s" % (path, sorted(part_grids), sorted(grids)))
        ob.data.materials.append(mat)
        boxes.append(br.world_bbox(ob))
    _, _, img_parts = render(os.path.join(args.out_dir, "parts.png"), 0)

    # Faces of neighbouring parts lie within a voxel; any gap under a quarter of the thinnest
    # part's side tells neighbours from parts that only share a plane far off.
    planes = seams(boxes, 0.25 * min(min(hb[i] - lb[i] for i in range(3)) for lb, hb in boxes))
    mask = seam_mask(seam_segments(planes, lo, hi, scene.camera.location), w, h)
    print("blender_parts: %d parts, seam planes %s; %d of %d pixels within %g px of a seam"
          % (len(args.parts), ", ".join("%s=%g" % ("xyz"[a], c) for a, c in planes), sum(mask), w * h,
             SEAM_RADIUS_PX))
    figures = {}
    for label, other in (("parts", img_parts), ("noise", img_noise)):
        for where, want in (("seam", True), ("elsewhere", False)):
            n, mx, mean, bias = stats(other, img_merged, mask, want)
            figures[label, where] = (mx, mean)
            print("blender_parts: %-5s vs merged, %-9s (%5d px): max |diff| %.4f, mean %.5f, mean signed %+.5f"
                  " (x255: %.1f, %.2f, %+.2f)" % (label, where, n, mx, mean, bias, mx * 255, mean * 255, bias * 255))
    ratio = figures["parts", "elsewhere"][0] / max(figures["noise", "elsewhere"][0], 1e-9)
    print("blender_parts: max elsewhere, parts / noise: %.3f" % ratio)

    failures = []
    if args.max_seam is not None and figures["parts", "seam"][1] > args.max_seam:
        failures.append("seam pixels differ by %.5f on average (> %g)" % (figures["parts", "seam"][1], args.max_seam))
    if args.max_mean is not None and figures["parts", "elsewhere"][1] > args.max_mean:
        failures.append("pixels away from the seams differ by %.5f on average (> %g)"
                        % (figures["parts", "elsewhere"][1], args.max_mean))
    if args.max_noise_ratio is not None and ratio > args.max_noise_ratio:
        failures.append("away from the seams the parts differ %.2fx more than sampling noise (> %g)"
                        % (ratio, args.max_noise_ratio))
    for f in failures:
        print("blender_parts: %s: %s" % ("as expected" if args.expect_fail else "CHECK FAILED", f),
              file=sys.stderr)
    if args.expect_fail != bool(failures):
        if args.expect_fail:
            print("blender_parts: CHECK FAILED: the control passed the comparison", file=sys.stderr)
        sys.exit(1)
    print("blender_parts: check passed" + (" (the control failed it, as it must)" if args.expect_fail else ""))


if __name__ == "__main__":
    try:
        main()
    except SystemExit:
        raise
    except BaseException:
        traceback.print_exc()
        print("blender_parts: FAILED", file=sys.stderr)
        sys.exit(1)
