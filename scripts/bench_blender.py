"""Blender peer of the vdbake fbm8 benchmark (scripts/bench runs it).

    blender -b --factory-startup -t THREADS --python scripts/bench_blender.py -- \
        --resolution 256 --repeats 5 [--scale 4 --detail 7]

A geometry-nodes modifier with a Volume Cube node over the unit cube whose density is a Noise
Texture (Blender's Perlin fBm: scale 4, detail 7 = 8 octaves, roughness 0.5, lacunarity fixed at
2 in 3.4, distortion 0), or with --texture voronoi a Voronoi Texture (F1, Euclidean, randomness 1). Only the depsgraph evaluation of that modifier is timed, not Blender's
start-up: the first evaluation, then each repeat after a change to an input that does not alter
the work (the Noise node's W, unused in 3D), which makes the depsgraph evaluate the tree again.

Prints one line per evaluation, `bench_blender: eval SECONDS`, then
`bench_blender: voxels=N repeats=R render_threads=T version=X grid=NAME`.

With --zip ZIP --vdbake EXE --recipe TOML (also as the bpy module of scripts/blender-env:
`python scripts/bench_blender.py -- ...`), the same process installs the add-on and times, in
turns with each evaluation above, its operator end to end: `bpy.ops.vdbake.bake(recipe=TOML,
resolution=N)` returns with the Volume object imported and its grids loaded (vdbake's start,
bake, write, Blender's read). Both are timed from one Python call to a loaded volume; the
node tree's time includes Blender making the grid from the field (Volume Cube), which is where
it has its voxels. Prints `bench_blender: vdbake SECONDS` per repeat.
"""

import argparse
import sys
import time

import bpy


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    ap = argparse.ArgumentParser(prog="bench_blender.py")
    ap.add_argument("--resolution", type=int, default=256)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--scale", type=float, default=4.0)
    ap.add_argument("--detail", type=float, default=7.0)
    ap.add_argument("--zip", help="the add-on zip (scripts/blender-addon): also time its Bake operator")
    ap.add_argument("--vdbake", help="the vdbake executable the add-on runs")
    ap.add_argument("--recipe", help="the recipe the operator bakes (recipes/bench/fbm8.toml)")
    ap.add_argument("--texture", choices=["noise", "voronoi"], default="noise",
                    help="noise: Noise Texture fBm (Fac); voronoi: Voronoi Texture F1 distance")
    return ap.parse_args(argv)


def fail(msg):
    print("bench_blender: error: " + msg, flush=True)
    sys.exit(1)


def build_scene(args):
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj, do_unlink=True)
    mesh = bpy.data.meshes.new("bench_carrier")
    obj = bpy.data.objects.new("bench_volume", mesh)
    bpy.context.scene.collection.objects.link(obj)

    tree = bpy.data.node_groups.new("bench_fbm8", "GeometryNodeTree")
    if hasattr(tree, "outputs"):  # Blender 3.x interface API
        tree.outputs.new("NodeSocketGeometry", "Geometry")
    else:  # 4.x
        tree.interface.new_socket("Geometry", in_out="OUTPUT", socket_type="NodeSocketGeometry")
    nodes, links = tree.nodes, tree.links
    try:
        cube = nodes.new("GeometryNodeVolumeCube")
    except RuntimeError:
        fail("this Blender has no Volume Cube geometry node (needs Blender >= 3.3)")
    out = nodes.new("NodeGroupOutput")
    if args.texture == "noise":
        noise = nodes.new("ShaderNodeTexNoise")
        noise.noise_dimensions = "3D"
        noise.inputs["Scale"].default_value = args.scale
        noise.inputs["Detail"].default_value = args.detail
        noise.inputs["Roughness"].default_value = 0.5
        noise.inputs["Distortion"].default_value = 0.0
        links.new(noise.outputs["Fac"], cube.inputs["Density"])
    else:
        noise = nodes.new("ShaderNodeTexVoronoi")
        noise.voronoi_dimensions = "3D"
        noise.feature = "F1"
        noise.distance = "EUCLIDEAN"
        noise.inputs["Scale"].default_value = args.scale
        noise.inputs["Randomness"].default_value = 1.0
        links.new(noise.outputs["Distance"], cube.inputs["Density"])
    cube.inputs["Background"].default_value = 0.0
    cube.inputs["Min"].default_value = (0.0, 0.0, 0.0)
    cube.inputs["Max"].default_value = (1.0, 1.0, 1.0)
    for axis in "XYZ":
        cube.inputs["Resolution " + axis].default_value = args.resolution
    links.new(cube.outputs["Volume"], out.inputs[0])

    mod = obj.modifiers.new("bench", "NODES")
    mod.node_group = tree
    return obj, noise


def evaluated_grid_name():
    """Name of the first grid of the evaluated volume (a check that a volume was made)."""
    dg = bpy.context.evaluated_depsgraph_get()
    for inst in dg.object_instances:
        ob = inst.object
        if ob.type == "VOLUME" and len(ob.data.grids):
            return ob.data.grids[0].name
    return None


def install_addon(args):
    """Installs the zip as this Blender installs it (tests/blender_harness.py); returns the
    function that runs one bake through the operator and checks the volume is loaded."""
    import os
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    sys.path.insert(0, os.path.join(root, "tests"))
    import blender_harness as harness
    name = harness.install(args.zip)
    bpy.context.preferences.addons[name].preferences.executable = os.path.abspath(args.vdbake)
    settings = bpy.context.scene.vdbake
    import tempfile
    work = tempfile.mkdtemp(prefix="bench_blender_")
    import atexit
    import shutil
    atexit.register(shutil.rmtree, work, True)
    count = [0]

    def bake():
        # A new folder each time: vdbake would skip a bake whose output is up to date.
        count[0] += 1
        settings.output_dir = os.path.join(work, str(count[0])) + os.sep
        r = bpy.ops.vdbake.bake(recipe=os.path.abspath(args.recipe), quality="preview", resolution=args.resolution)
        ob = bpy.context.view_layer.objects.active
        ev = ob.evaluated_get(bpy.context.evaluated_depsgraph_get()).data if ob is not None else None
        if r != {"FINISHED"} or ev is None or not ev.grids.load() or not len(ev.grids):
            fail("the vdbake operator did not load a volume (%s: %s)" % (r, settings.last_error))
        ob.hide_viewport = True  # the node tree's evaluation must not re-evaluate this object too
        return ob
    return bake


def main():
    args = parse_args()
    bake = install_addon(args) if args.zip else None
    obj, noise = build_scene(args)
    layer = bpy.context.view_layer
    if bake is not None:
        # Evaluate the node tree once, untimed: else the operator's import (which updates the
        # view layer) pays the tree's first evaluation in its own first turn.
        layer.update()
    times = []
    for r in range(args.repeats):
        if bake is not None:
            t0 = time.perf_counter()
            bake()
            print("bench_blender: vdbake %.6f" % (time.perf_counter() - t0), flush=True)
        w = noise.inputs.get("W")  # 4.5+ list no W socket in 3D: the update tag alone re-evaluates
        if w is not None:
            w.default_value = 0.001 * (r + 1)  # unused in 3D: same work
        obj.update_tag(refresh={"DATA"})  # make the depsgraph evaluate the modifier again
        t0 = time.perf_counter()
        layer.update()
        t1 = time.perf_counter()
        times.append(t1 - t0)
        print("bench_blender: eval %.6f" % (t1 - t0), flush=True)
    grid = evaluated_grid_name()
    if grid is None:
        fail("the modifier produced no volume grid")
    print("bench_blender: voxels=%d repeats=%d render_threads=%d version=%s grid=%s" % (
        args.resolution ** 3, args.repeats, bpy.context.scene.render.threads,
        bpy.app.version_string, grid), flush=True)

main()
