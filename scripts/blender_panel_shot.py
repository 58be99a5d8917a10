"""The picture of the add-on's panel for docs/blender_panel.png, in a windowed Blender 3.4 at
1280x800 under Xvfb (scripts/blender_panel_shot runs it): the marble baked and its parameters
loaded, the volume active, the 3D Viewport's sidebar on the vdbake tab and the Properties
editor's Object Data tab, every sub-panel open, then a screenshot of the whole window.

    blender -noaudio --python scripts/blender_panel_shot.py -- --zip ZIP --vdbake EXE --out PNG --work DIR
"""

import argparse
import os
import sys
import traceback

import bpy

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests"))
import blender_harness as harness  # noqa: E402


def steps(a):
    name = harness.install(a.zip)
    bpy.context.preferences.addons[name].preferences.executable = os.path.abspath(a.vdbake)
    for ob in list(bpy.data.objects):
        bpy.data.objects.remove(ob, do_unlink=True)
    s = bpy.context.scene.vdbake
    s.output_dir = os.path.join(a.work, "out") + os.sep
    s.source, s.bundled = "BUNDLED", "marble"
    s.write_usd = True  # the panel then shows the layer it wrote
    ops = harness.module(name, "ops")
    window = bpy.context.window_manager.windows[0]
    area = next(x for x in window.screen.areas if x.type == "VIEW_3D")
    with bpy.context.temp_override(window=window, screen=window.screen, area=area):
        bpy.ops.vdbake.bake(quality="draft", resolution=48)
    while ops.RUNNING:
        yield 0.1
    bpy.ops.vdbake.load_params()
    yield 0.5
    ob = bpy.data.objects["marble"]
    ob.select_set(True)
    bpy.context.view_layer.objects.active = ob
    yield 0.5  # the Properties editor offers the Object Data tab once it saw the active volume
    for area in window.screen.areas:
        if area.type == "PROPERTIES":
            area.spaces[0].context = "DATA"
        if area.type == "VIEW_3D":
            area.spaces[0].show_region_ui = True
    # Blender 3.4 has no Python way to pick the sidebar's tab or to move a panel above the
    # built-in ones: for the picture, the other sidebar tabs' panels and the built-in Volume
    # panels are unregistered, so the sidebar shows the vdbake tab and Object Data shows ours.
    for cls in list(bpy.types.Panel.__subclasses__()):
        space, region = getattr(cls, "bl_space_type", ""), getattr(cls, "bl_region_type", "")
        hide_sidebar = space == "VIEW_3D" and region == "UI" and getattr(cls, "bl_category", "") != "vdbake"
        hide_volume = cls.__name__.startswith("DATA_PT_volume") or cls.__name__ == "DATA_PT_custom_props_volume"
        if (hide_sidebar or hide_volume) and not cls.__name__.startswith("VDBAKE"):
            try:
                bpy.utils.unregister_class(cls)
            except RuntimeError:
                pass
    for area in window.screen.areas:
        area.tag_redraw()
    yield 1.0
    with bpy.context.temp_override(window=window, screen=window.screen, area=window.screen.areas[0]):
        bpy.ops.screen.screenshot(filepath=os.path.abspath(a.out))
    print("blender_panel_shot: wrote %s" % a.out, flush=True)


def main():
    p = argparse.ArgumentParser()
    for arg in ("--zip", "--vdbake", "--out", "--work"):
        p.add_argument(arg, required=True)
    a = p.parse_args(harness.script_args())
    state = {"gen": None}

    def tick():
        try:
            if state["gen"] is None:
                state["gen"] = steps(a)
            return next(state["gen"])
        except StopIteration:
            os._exit(0)
        except BaseException:
            traceback.print_exc()
            os._exit(1)

    bpy.app.timers.register(tick, first_interval=0.5)


main()
