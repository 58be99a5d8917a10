"""The Blender add-on end to end, in headless Blender (tests/blender_addon.sh runs it), in
Debian's 3.4 and in each `bpy` module of scripts/blender-env:

    blender -b --factory-startup -noaudio --python-exit-code 1 -P tests/blender_addon.py -- ARGS
    $(scripts/blender-env 4.5 | tail -n 1) tests/blender_addon.py -- ARGS
    ARGS: --zip build/vdbake_blender.zip --vdbake build/vdbake --source . --work DIR

Validates the manifest with the Blender's own extension code (4.2+), installs the zip as that
Blender installs it (legacy add-on in 3.4, extension in 4.2+; tests/blender_harness.py), bakes bundled recipes through bpy.ops.vdbake.bake, and checks
what a user gets: the object, its grids, the material's links and values, a sequence's frame
mapping, a Cycles render showing the volume and its colour, a parameter edit that changes the
file and the render, errors (bad value, broken recipe, missing executable) that keep the last
good volume, a Text datablock recipe on stdin, the Quality menu (from `vdbake list --json`:
Recipe passes no --quality, Target Error passes --target-error), a cancelled bake that leaves
no file, and that the add-on's installed folder is byte for byte as installed at the end."""

import argparse
import hashlib
import json
import os
import subprocess
import sys
import time

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import blender_harness as harness  # noqa: E402

FAILURES = []
CHECKS = [0]


def check(cond, what):
    CHECKS[0] += 1
    print(("  ok   " if cond else "  FAIL ") + what)
    if not cond:
        FAILURES.append(what)


def args():
    argv = harness.script_args()
    p = argparse.ArgumentParser()
    p.add_argument("--zip", required=True)
    p.add_argument("--vdbake", required=True)
    p.add_argument("--source", required=True)
    p.add_argument("--work", required=True)
    return p.parse_args(argv)


def digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def expect_error(fn, needle, what):
    try:
        fn()
    except RuntimeError as e:
        check(needle in str(e), "%s: error says %r (got %r)" % (what, needle, str(e).strip()))
        return str(e)
    check(False, "%s: raised an error" % what)
    return ""


def grid_plane_values(vdb, grid_name, z):
    """The active values of `grid_name` on the voxel plane through z, read with Debian's
    pyopenvdb in Debian's Python (a subprocess: the bpy module's Python has no pyopenvdb, and
    Blender's own OpenVDB must not share a process with Debian's)."""
    code = ("import json, sys, pyopenvdb\n"
            "g = pyopenvdb.read(sys.argv[1], sys.argv[2])\n"
            "k = int(round(g.transform.worldToIndex((0.0, 0.0, float(sys.argv[3])))[2]))\n"
            "print(json.dumps([v['value'] for v in g.citerOnValues() if v['min'][2] <= k <= v['max'][2]]))\n")
    out = subprocess.run(["/usr/bin/python3", "-c", code, vdb, grid_name, str(z)], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def render(path, samples=8, size=96):
    """Renders the scene's camera to `path`; returns the pixels."""
    import blender_render as br  # scripts/blender_render.py: the scene and checks tests already trust
    br.setup_render(path, samples, size)
    bpy.ops.render.render(write_still=True)
    img = bpy.data.images.load(path)
    px = list(img.pixels[:])
    bpy.data.images.remove(img)
    return px


class Recorder:
    """A stand-in for a panel's layout: keeps the label texts a draw function makes."""

    def __init__(self, labels):
        object.__setattr__(self, "labels", labels)

    def label(self, text="", **_kw):
        self.labels.append(text)

    def __getattr__(self, _name):
        return lambda *_a, **_kw: Recorder(self.labels)


def panel_labels(ui):
    """The main panel's labels as drawn now, wrapped lines joined again."""
    labels = []
    ui.draw_main(Recorder(labels), bpy.context)
    return " ".join(labels)


def saved_paths(fresh, vol, path, link, work):
    """A saved .blend points at the bake's own file, the open session at its link again; a link
    folder of an ended process goes at the next import, this process's stay (undo)."""
    blend = os.path.join(work, "saved.blend")
    bpy.ops.wm.save_as_mainfile(filepath=blend, copy=True, relative_remap=False)
    check(bpy.path.abspath(vol.filepath) == link, "after saving, the volume reads its link again (%s)" % vol.filepath)
    probe = ("import bpy\nprint('SAVED', [bpy.path.abspath(v.filepath) for v in bpy.data.volumes])\n")
    out = subprocess.run([sys.executable, "-c", "import bpy\nbpy.ops.wm.open_mainfile(filepath=%r)\n%s" % (blend, probe)]
                         if harness.EXTENSIONS else ["blender", "-b", "--factory-startup", "-noaudio", blend,
                                                     "--python-expr", probe], capture_output=True, text=True)
    line = next((l for l in out.stdout.splitlines() if l.startswith("SAVED")), "")
    check(line == "SAVED %s" % [path], "the saved .blend points at the bake's own file (%s)" % (line or out.stderr[-300:]))
    # pid_max is one above the largest pid the kernel hands out: no process has it, ever.
    with open("/proc/sys/kernel/pid_max") as f:
        ended = int(f.read())
    links = os.path.dirname(fresh.link_folder_of(link))
    stale = os.path.join(links, "%s-%d.1" % (fresh.HOST, ended))
    # Another host's folder of the same pid stays: its process cannot be asked from here.
    elsewhere = os.path.join(links, "elsewhere-%d.1" % ended)
    os.makedirs(stale)
    os.makedirs(elsewhere)
    return stale, elsewhere


def quality_menu(s, text, src, name):
    """Recipe passes no --quality (a recipe with [quality] target_error bakes); a preset against
    that recipe is refused; Target Error passes --target-error and needs its value."""
    s.source = "TEXT"
    s.overrides.clear()
    targeted = bpy.data.texts.new("targeted.toml")
    targeted.from_string('name = "targeted"\n[domain]\nmin = [-1, -1, -1]\nmax = [1, 1, 1]\nresolution = 24\n'
                         '[quality]\ntarget_error = 0.05\n'
                         '[fields.n]\ntype = "fbm"\nfrequency = 3.0\n[grids.density]\nfield = "n"\n')
    s.text = targeted
    items = [e[0] for e in harness.module(name, "ui")._quality_enum(s, bpy.context)]
    check(items[0] == "RECIPE" and items[-1] == "TARGET_ERROR" and "draft" in items and "reference" in items,
          "the Quality menu: Recipe, the presets, Target Error (%s)" % items)
    s.quality = "RECIPE"
    r = bpy.ops.vdbake.bake()
    check(r == {"FINISHED"} and s.last_error == "", "Quality Recipe bakes a recipe with [quality] target_error (%r)"
          % s.last_error)
    s.quality = "preview"
    expect_error(lambda: bpy.ops.vdbake.bake(), "both choose the sampling", "a preset against the recipe's target_error")
    s.text = text  # the marble without a [quality] table
    text.from_string(src)
    s.quality = "TARGET_ERROR"
    s.target_error = "0.05"
    s.resolution = 24
    r = bpy.ops.vdbake.bake()
    check(r == {"FINISHED"} and s.last_error == "", "Quality Target Error 0.05 bakes (%r)" % s.last_error)
    s.target_error = ""
    expect_error(lambda: bpy.ops.vdbake.bake(), "give the error", "Target Error without a value")


def main():
    a = args()
    sys.path.insert(0, os.path.join(a.source, "scripts"))
    import blender_render as br

    print("  Blender %s (%s)" % (bpy.app.version_string, "extension" if harness.EXTENSIONS else "legacy add-on"))
    harness.reset_to_factory()
    if harness.EXTENSIONS:
        rc, out = harness.validate_manifest(os.path.abspath(a.zip))
        check(rc == 0 and "Success" in out, "Blender's extension validate accepts the zip (exit %s: %s)"
              % (rc, " | ".join(out.strip().splitlines())))
    # Install and enable the zip, as a user would (into the throw-away user folders).
    name = harness.install(a.zip)
    addon = harness.module(name)
    check(hasattr(bpy.ops.vdbake, "bake"), "add-on %s installed from the zip and enabled" % name)
    check(addon.compat.ADDON == name, "preferences are keyed by the module's own name (%s)" % addon.compat.ADDON)
    addon_dir = os.path.dirname(addon.__file__)
    installed = harness.folder_digest(addon_dir)
    check("blender_manifest.toml" in installed and "recipes/marble.toml" in installed,
          "the installed folder holds the manifest and the bundled recipes (%d files)" % len(installed))
    params = harness.module(name, "params")
    runner = harness.module(name, "runner")
    prefs = bpy.context.preferences.addons[name].preferences
    br.clear_scene()
    scene = bpy.context.scene
    s = scene.vdbake

    # A missing executable is a clear error.
    prefs.executable = os.path.join(a.work, "no", "vdbake")
    expect_error(lambda: bpy.ops.vdbake.bake(), "vdbake executable not found", "missing executable")
    check("not found" in s.last_error, "missing executable shown in the panel's error")
    prefs.executable = os.path.abspath(a.vdbake)
    s.output_dir = os.path.join(a.work, "out") + os.sep

    # Bake a bundled recipe through the operator.
    s.source = "BUNDLED"
    s.bundled = "marble"
    t0 = time.time()
    r = bpy.ops.vdbake.bake(quality="draft", resolution=48)
    print("  marble baked and imported in %.2f s" % (time.time() - t0))
    check(r == {"FINISHED"}, "bake returns FINISHED")
    ob = bpy.context.view_layer.objects.active
    check(ob is not None and ob.type == "VOLUME" and ob.name == "marble", "the active object is the Volume `marble`")
    vol = ob.data
    fresh = harness.module(name, "fresh_path")
    link1 = bpy.path.abspath(vol.filepath)
    path = fresh.original(link1)
    check(path.endswith(os.path.join("out", "marble", "marble.vdb")) and os.path.isfile(link1) and os.path.samefile(link1, path)
          and fresh.link_folder_of(link1) is not None,
          "volume reads out/marble/marble.vdb through a link in out/marble/.vdbake-links/ (%s)" % link1)
    ev = ob.evaluated_get(bpy.context.evaluated_depsgraph_get()).data
    ev.grids.load()
    grids = {g.name: g.data_type for g in ev.grids}
    check(grids == {"density": "FLOAT", "color": "VECTOR_FLOAT"}, "grids density FLOAT, color VECTOR_FLOAT (%s)" % grids)
    check(not vol.is_sequence, "a still recipe is no sequence")
    check([g.name for g in ev.grids][ev.grids.active_index] == "density", "the viewport draws density (active grid %d of %s)"
          % (ev.grids.active_index, [g.name for g in ev.grids]))
    mat = vol.materials[0]
    nodes = mat.node_tree.nodes
    pv = next(n for n in nodes if n.bl_idname == "ShaderNodeVolumePrincipled")
    check(pv.inputs["Density Attribute"].default_value == "density", "Principled Volume reads `density`")
    check(abs(pv.inputs["Density"].default_value - 300.0) < 1e-6, "marble reads as a solid: density x 300 ([render] default)")
    links = {(l.from_node.bl_idname, l.from_node.attribute_name if l.from_node.bl_idname == "ShaderNodeAttribute" else "",
              l.to_socket.name) for l in mat.node_tree.links}
    check(("ShaderNodeAttribute", "color", "Color") in links, "an Attribute node `color` feeds Color")
    check(("ShaderNodeVolumePrincipled", "", "Volume") in links, "Principled Volume feeds the output's Volume")
    check(pv.inputs["Blackbody Intensity"].default_value == 0.0, "no emission without fire grids")
    check(ob.display_type == "TEXTURED", "a small volume is drawn, not its bounds")

    # Cycles shows the volume and its colour (the checks of scripts/blender_render.py).
    lo, hi = br.world_bbox(ob)
    br.add_camera_and_light(lo, hi)
    png1 = os.path.join(a.work, "marble1.png")
    px1 = render(png1)
    failures = br.check_image(png1)
    check(not failures, "render shows a visible, coloured volume %s" % failures)
    first = digest(path)

    # A parameter edit: a typed property becomes an override; the re-bake changes file and render.
    r = bpy.ops.vdbake.load_params()
    idents = {e["key"]: i for i, e in params.PARAMS}
    check("fields.turb.frequency" in idents and "seed" in idents and "grids.density.threshold" in idents,
          "parameters loaded: field parameters, seed, grid threshold")
    entry = dict(params.PARAMS)[idents["fields.turb.octaves"]]
    check(entry["type"] == "float" and entry["value"] == 6 and entry["location"] == "15:11",
          "octaves is a float 6 at 15:11 (%s %s %s)" % (entry["type"], entry["value"], entry["location"]))
    rna = scene.vdbake_params.bl_rna.properties[idents["fields.turb.octaves"]]
    check(rna.type == "FLOAT" and rna.hard_min == 0.0 and rna.hard_max == 64.0, "octaves property typed and ranged")
    seed_rna = scene.vdbake_params.bl_rna.properties[idents["seed"]]
    check(seed_rna.type == "INT", "the seed is an integer property")
    setattr(scene.vdbake_params, idents["fields.turb.frequency"], (5.0, 5.0, 5.0))
    check([o.name for o in s.overrides] == ["fields.turb.frequency=[5.0, 5.0, 5.0]"],
          "the edit became one override (%s)" % [o.name for o in s.overrides])
    r = bpy.ops.vdbake.bake(quality="draft", resolution=48)
    check(r == {"FINISHED"}, "re-bake with the override")
    check(bpy.context.view_layer.objects.active == ob and len([o for o in bpy.data.objects if o.type == "VOLUME"]) == 1,
          "the re-bake reused the volume object")
    second = digest(path)
    check(second != first, "the re-baked file changed")
    link2 = bpy.path.abspath(vol.filepath)
    check(fresh.link_folder_of(link2) not in (None, fresh.link_folder_of(link1)) and os.path.samefile(link2, path),
          "the re-bake points the volume at a path Blender has not read (%s)" % link2)
    px2 = render(os.path.join(a.work, "marble2.png"))
    diff = sum(abs(x - y) for x, y in zip(px1, px2)) / len(px1)
    # Fails in 4.5 and 5.0 when the volume keeps its path: Blender caches files by path.
    check(diff > 0.005, "the render changed (mean |difference| %.4f)" % diff)
    stale, elsewhere = saved_paths(fresh, vol, path, link2, a.work)

    # A bad value and a broken recipe: errors with their location; the last good volume stays.
    expect_error(lambda: bpy.ops.vdbake.bake(quality="draft", resolution=48, overrides=[{"name": "fields.turb.octaves=-3"}]),
                 "--set fields.turb.octaves=-3", "bad parameter value")
    check(digest(path) == second and bpy.path.abspath(ob.data.filepath) == link2, "bad value: the last good volume stays")
    text = bpy.data.texts.new("broken.toml")
    src = open(os.path.join(a.source, "recipes", "marble.toml")).read()
    text.from_string(src.replace("octaves = 6", "octaves = \"six\""))
    s.source = "TEXT"
    s.text = text
    s.overrides.clear()
    expect_error(lambda: bpy.ops.vdbake.bake(quality="draft", resolution=48), "broken.toml:15:", "broken recipe in a Text")
    check(s.last_error_line == 'line 15: octaves = "six"', "the panel shows the recipe line (%r)" % s.last_error_line)
    check(digest(path) == second and ob.name in bpy.data.objects, "broken recipe: the last good volume stays")

    # A Text datablock recipe that is fine bakes through stdin (name from the recipe).
    text.from_string(src.replace("frequency = 2.0", "frequency = 3.0"))
    r = bpy.ops.vdbake.bake(quality="draft", resolution=48)
    check(r == {"FINISHED"} and digest(path) not in (first, second), "a Text recipe bakes on stdin")
    check(not os.path.exists(stale) and os.path.isdir(fresh.link_folder_of(link1)),
          "an import removes an ended process's link folder, keeps this one's (undo may need them)")
    check(os.path.isdir(elsewhere), "an import keeps another host's link folder (its process cannot be asked)")
    check(s.last_error == "", "a good bake clears the last error")

    # Apply to recipe on the Text: vdbake set rewrites the value in place.
    bpy.ops.vdbake.load_params()
    idents = {e["key"]: i for i, e in params.PARAMS}
    setattr(scene.vdbake_params, idents["fields.turb.octaves"], 4.0)
    bpy.ops.vdbake.apply_overrides()
    want = src.replace("frequency = 2.0", "frequency = 3.0").replace("octaves = 6", "octaves = 4.0")
    check(text.as_string().rstrip("\n") == want.rstrip("\n"), "apply to recipe rewrote only that value in the Text")
    check(len(s.overrides) == 0, "applied overrides are cleared")

    # A looping sequence: scene frame N shows file N, and past the end the loop repeats.
    s.source = "BUNDLED"
    s.bundled = "flame"
    r = bpy.ops.vdbake.bake(quality="draft", resolution=24, overrides=[{"name": "animation.frames=[1, 4]"}], usd=True)
    check(r == {"FINISHED"}, "flame sequence baked")
    usda = os.path.join(s.output_dir, "flame", "flame.usda")
    layer = open(usda).read() if os.path.isfile(usda) else ""
    check(s.last_usd == usda and 'def Volume "flame"' in layer and all("./flame_%04d.vdb" % f in layer for f in range(1, 5)),
          "Also write USD: flame.usda written, its Volume time-sampled over frames 1-4, its path stored (%r)" % s.last_usd)
    shown = panel_labels(harness.module(name, "ui"))
    check(("USD:" + usda) in shown.replace(" ", ""), "the panel shows the .usda path (%s)" % shown)
    fob = bpy.data.objects["flame"]
    fv = fob.data
    check(fv.is_sequence and fv.frame_start == 1 and fv.frame_offset == 0 and fv.frame_duration == 4,
          "sequence start 1, offset 0, 4 frames")
    check(fv.sequence_mode == "REPEAT", "a looping recipe repeats")
    for frame, want in ((1, 1), (2, 2), (4, 4), (5, 1), (7, 3)):
        scene.frame_set(frame)
        fev = fob.evaluated_get(bpy.context.evaluated_depsgraph_get()).data
        fev.grids.load()
        got = os.path.basename(fev.grids.frame_filepath)
        check(got == "flame_%04d.vdb" % want, "scene frame %d shows flame_%04d.vdb (%s)" % (frame, want, got))
    fgrids = {g.name: g.data_type for g in fev.grids}
    check(fgrids == {"density": "FLOAT", "flame": "FLOAT", "temperature": "FLOAT"}, "fire grids %s" % fgrids)
    fm = fv.materials[0]
    fpv = next(n for n in fm.node_tree.nodes if n.bl_idname == "ShaderNodeVolumePrincipled")
    check(fpv.inputs["Temperature Attribute"].default_value == "temperature", "temperature drives the blackbody colour")
    flinks = {(l.from_node.name, l.to_socket.name) for l in fm.node_tree.links}
    check(("flame_strength", "Blackbody Intensity") in flinks and ("flame", "Value") in flinks,
          "flame x strength feeds Blackbody Intensity %s" % sorted(flinks))
    check(fv.velocity_grid not in fgrids, "no velocity grid, no motion blur (%r)" % fv.velocity_grid)

    # Slices as Blender images: the flame's (density as Y, flame and temperature named).
    slices = [p for p in s.last_slices.split("\n") if p]
    check(len(slices) == 4 and all(os.path.isfile(p) and p.endswith("_slice0_y.exr") for p in slices),
          "the panel lists the flame's 4 EXR slices (%s)" % [os.path.basename(p) for p in slices])
    r = bpy.ops.vdbake.open_slices()
    images = {bpy.path.abspath(i.filepath): i for i in bpy.data.images}
    check(r == {"FINISHED"} and all(p in images for p in slices), "Open Slices loads them as Blender images")
    img = images.get(slices[0])
    peak = max(img.pixels[:]) if img is not None else 0.0
    check(img is not None and img.size[:] == (18, 24) and 0.1 < peak, "a flame slice shows non-zero values "
          "in Blender (%s, max %.3f)" % (tuple(img.size) if img else None, peak))

    # A recipe with temperature alone: its slice repeats the channel as Y, which Blender shows.
    temp = bpy.data.texts.new("hot.toml")
    temp.from_string('name = "hot"\n[domain]\nmin = [-1, -1, -1]\nmax = [1, 1, 1]\nresolution = 24\n'
                     '[fields.heat]\ntype = "expr"\nexpr = "clamp(1 - r, 0, 1)"\n'
                     '[grids.temperature]\nfield = "heat"\n[[preview]]\naxis = "z"\nat = 0.04\n')
    s.source = "TEXT"
    s.text = temp
    s.write_usd = True  # the panel's checkbox: the scene's setting
    r = bpy.ops.vdbake.bake(quality="draft")
    check(r == {"FINISHED"}, "temperature-only recipe baked")
    check(s.last_usd == os.path.join(s.output_dir, "hot", "hot.usda") and os.path.isfile(s.last_usd),
          "the scene's Also write USD passes --usd (%r)" % s.last_usd)
    s.write_usd = False
    hot = [p for p in s.last_slices.split("\n") if p]
    r = bpy.ops.vdbake.open_slices(filepath=hot[0] if hot else "")
    img = next((i for i in bpy.data.images if hot and bpy.path.abspath(i.filepath) == hot[0]), None)
    px = list(img.pixels[:]) if img is not None else []
    y = px[0::4]
    plane = grid_plane_values(os.path.join(s.output_dir, "hot", "hot.vdb"), "temperature", 0.04)
    check(r == {"FINISHED"} and img is not None and y and abs(max(y) - max(plane)) < 2e-3 and max(y) > 0.9,
          "a temperature slice shows its values in Blender (max %.4f, the grid's plane %.4f)"
          % (max(y) if y else 0.0, max(plane) if plane else 0.0))
    check(y == px[1::4] == px[2::4], "shown as gray (Y)")
    s.source = "BUNDLED"

    # A farm part set imports as one collection of volumes with one material.
    parts_dir = os.path.join(a.work, "parts")
    flame_recipe = os.path.join(a.source, "recipes", "flame.toml")
    for i in range(1, 5):
        subprocess.run([os.path.abspath(a.vdbake), "bake", flame_recipe, "-o", parts_dir, "--quality", "draft",
                        "--set", "domain.resolution=24", "--frames", "1-2", "--parts", "4", "--part", str(i),
                        "--progress", "none"], check=True, capture_output=True)
    r = bpy.ops.vdbake.import_parts(filepath=os.path.join(parts_dir, "flame.part03of04_0002.vdb"))
    coll = bpy.data.collections.get("flame parts")
    pobs = sorted(coll.objects, key=lambda o: o.name) if coll else []
    check(r == {"FINISHED"} and coll is not None and coll.name in scene.collection.children,
          "the part set is one collection in the scene")
    check([o.name for o in pobs] == ["flame.part%02dof04" % i for i in range(1, 5)] and all(o.type == "VOLUME" for o in pobs),
          "one volume object per part (%s)" % [o.name for o in pobs])
    mats = {o.data.materials[0].name if o.data.materials else None for o in pobs}
    check(len(mats) == 1 and None not in mats, "every part has the same material (%s)" % mats)
    pm = pobs[0].data.materials[0] if pobs and pobs[0].data.materials else None
    pmlinks = {(l.from_node.name, l.to_socket.name) for l in pm.node_tree.links} if pm else set()
    check(("flame_strength", "Blackbody Intensity") in pmlinks, "the parts' material is the fire material %s" % sorted(pmlinks))
    scene.frame_set(2)
    for o in pobs:
        pev = o.evaluated_get(bpy.context.evaluated_depsgraph_get()).data
        pev.grids.load()
        want = "%s_0002.vdb" % o.name
        check(o.data.is_sequence and o.data.frame_start == 1 and o.data.frame_duration == 2
              and os.path.basename(pev.grids.frame_filepath) == want
              and {g.name for g in pev.grids} == {"density", "flame", "temperature"},
              "%s: a 2-frame sequence, scene frame 2 shows %s with the fire grids" % (o.name, want))
    centers = {tuple(round(sum(c[i] for c in o.bound_box) / 8, 3) for i in range(3)) for o in pobs}
    check(len(centers) == 4, "the parts cover different boxes")
    check(bpy.data.objects.get("flame") is not None and bpy.data.objects["flame"].users_collection[0] != coll,
          "the single bake's flame object is not one of the parts")
    r = bpy.ops.vdbake.import_parts(filepath=os.path.join(parts_dir, "flame.part01of04_0001.vdb"))
    check(r == {"FINISHED"} and len([c for c in bpy.data.collections if c.get("vdbake_parts") == "flame"]) == 1
          and len(coll.objects) == 4, "importing the set again reuses the collection and its objects")
    os.remove(os.path.join(parts_dir, "flame.part02of04_0001.vdb"))
    os.remove(os.path.join(parts_dir, "flame.part02of04_0002.vdb"))
    expect_error(lambda: bpy.ops.vdbake.import_parts(filepath=os.path.join(parts_dir, "flame.part01of04_0001.vdb")),
                 "part 2 of 4 missing", "a part set with a part missing")
    scene.frame_set(1)

    # The Quality menu comes from `vdbake list --json` (bake_options): Recipe, the presets, Target Error.
    try:
        quality_menu(s, text, src, name)
    except (TypeError, RuntimeError, KeyError) as e:  # e.g. a vdbake without bake_options: fail, go on
        check(False, "the Quality menu: %s: %s" % (type(e).__name__, e))
    s.quality, s.resolution, s.source = "RECIPE", 0, "BUNDLED"
    check(s.last_usd == "" and not os.path.exists(os.path.join(s.output_dir, "targeted", "targeted.usda")),
          "without Also write USD no .usda is written and none is shown (%r)" % s.last_usd)

    # Cancel: SIGTERM leaves no file and no temporary behind.
    cancel_dir = os.path.join(a.work, "cancel")
    job = runner.BakeJob(os.path.abspath(a.vdbake), [os.path.join(a.source, "recipes", "marble.toml"), "-o", cancel_dir,
                                                     "--set", "domain.resolution=400", "--threads", "1"]).start()
    deadline = time.time() + 30
    seen = []
    while time.time() < deadline and not any(e.get("event") == "progress" for e in seen):
        seen += job.events()
        time.sleep(0.02)
    job.cancel()
    job.wait(30)
    left = sorted(os.listdir(cancel_dir)) if os.path.isdir(cancel_dir) else []
    check(job.done.is_set() and job.returncode != 0, "a cancelled bake stops (exit %s)" % job.returncode)
    check(left == [], "a cancelled bake leaves nothing in its folder (%s)" % left)

    check(harness.folder_digest(addon_dir) == installed, "the add-on's installed folder is unchanged (no writes into it)")
    print("blender_addon: %d checks in Blender %s" % (CHECKS[0], bpy.app.version_string))
    if FAILURES:
        print("blender_addon: %d check(s) failed" % len(FAILURES), file=sys.stderr)
        sys.exit(1)
    print("blender_addon: all checks passed")


harness.run(main)
