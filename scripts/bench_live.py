"""Live-preview latency in a windowed Blender (the live path runs on UI timers, which -b does
not run). scripts/bench_live starts it under Xvfb:

    blender --factory-startup -noaudio --python scripts/bench_live.py -- \
        --zip build/vdbake_blender.zip --vdbake build/vdbake --out DIR [--edits 12] [--no-standby] [--screenshot PNG]

Turns Live Preview on for the bundled marble at 128^3, then edits a parameter (turbulence
frequency) --edits times, each after the previous preview reached the viewport, and prints per
edit (ms): launch (edit -> vdbake started, or the command handed to the waiting standby
vdbake), vdbake's own bake and write seconds, the rest of the
process until it reported the frame written (start-up, recipe, tree assembly), the wait until
Blender's main loop took the event (timers run only between redraws), Blender's reload, then
the wait for the next viewport draw and that draw itself (PRE_VIEW -> POST_VIEW, the first
draw showing the new grids); `reloaded` and `drawn` are the totals from the edit. Also prints
the load average, the GL renderer and the viewport anti-aliasing preference."""

import argparse
import gpu
import json
import os
import statistics
import sys
import time
import traceback

import bpy

A = None
DRAWS = []      # (PRE_VIEW time, POST_VIEW time) of each viewport draw
_draw_began = [None]
RESULTS = []
LOAD = []


def parse():
    argv = sys.argv[sys.argv.index("--") + 1:]
    p = argparse.ArgumentParser()
    p.add_argument("--zip", required=True)
    p.add_argument("--vdbake", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--edits", type=int, default=12)
    p.add_argument("--screenshot")
    p.add_argument("--no-standby", action="store_true",
                   help="every preview bake starts its own vdbake process (VDBAKE_STANDBY=0), as before standbys")
    p.add_argument("--viewport-aa", help="set Preferences > Viewport > Anti-Aliasing (OFF, FXAA, 5, 8, 11, 16, 32)")
    return p.parse_args(argv)


def on_draw_begin():
    _draw_began[0] = time.monotonic()


def on_draw_end():
    DRAWS.append((_draw_began[0], time.monotonic()))


def setup():
    if A.no_standby:
        os.environ["VDBAKE_STANDBY"] = "0"
    bpy.ops.preferences.addon_install(filepath=os.path.abspath(A.zip), overwrite=True)
    bpy.ops.preferences.addon_enable(module="vdbake")
    bpy.context.preferences.addons["vdbake"].preferences.executable = os.path.abspath(A.vdbake)
    for ob in list(bpy.data.objects):
        bpy.data.objects.remove(ob, do_unlink=True)
    s = bpy.context.scene.vdbake
    s.source = "BUNDLED"
    s.bundled = "marble"
    s.output_dir = os.path.join(os.path.abspath(A.out), "bake") + os.sep
    s.live_resolution = 128
    bpy.ops.vdbake.load_params()
    s.live_preview = True
    if A.viewport_aa:
        bpy.context.preferences.system.viewport_aa = A.viewport_aa
    bpy.types.SpaceView3D.draw_handler_add(on_draw_begin, (), "WINDOW", "PRE_VIEW")
    bpy.types.SpaceView3D.draw_handler_add(on_draw_end, (), "WINDOW", "POST_VIEW")
    for window in bpy.context.window_manager.windows:
        for area in window.screen.areas:
            if area.type == "VIEW_3D":
                area.spaces[0].show_region_ui = True
                area.spaces[0].shading.type = "SOLID"
            if area.type == "PROPERTIES":
                area.spaces[0].context = "DATA"


def driver():
    """A generator the timer steps: one edit, wait for it in the viewport, record, repeat."""
    from vdbake import live, params
    ident = {e["key"]: i for i, e in params.PARAMS}["fields.turb.frequency"]
    scene = bpy.context.scene
    for n in range(A.edits + 1):  # edit 0 creates the object: not counted
        before = len(live.HISTORY)
        value = 2.0 + 0.25 * (n % 8)
        setattr(scene.vdbake_params, ident, (value, value, value))
        deadline = time.monotonic() + 30
        while len(live.HISTORY) == before:
            if time.monotonic() > deadline:
                raise RuntimeError("no preview reached the viewport in 30 s: %s" % scene.vdbake.last_error)
            yield 0.005
        h = live.HISTORY[-1]
        while not any(begin > h["reloaded"] for begin, _ in DRAWS):
            yield 0.002
        h["draw_began"], h["drawn"] = next(d for d in DRAWS if d[0] > h["reloaded"])
        # Viewport draws that ran between the edit and the swap: on a software-rendered
        # viewport each takes CPU from vdbake.
        during = [(begin, end) for begin, end in DRAWS if end > h["changed"] and begin < h["seen"]]
        h["draws_before"] = len(during)
        h["draws_before_seconds"] = sum(end - begin for begin, end in during)
        h["draws_before_first"] = during[0][0] - h["changed"] if during else None
        if n:
            RESULTS.append(h)
        # Each edit comes from an idle viewport, as a user's would: Blender's progressive
        # anti-aliasing redraws several times after a change; wait until 0.3 s pass without a
        # draw (at most 10 s).
        settle = time.monotonic() + 10
        while time.monotonic() < settle and DRAWS and time.monotonic() - DRAWS[-1][1] < 0.3:
            yield 0.05
    if A.screenshot:
        # Live previews leave the selection alone: make the volume active, so the Properties
        # editor's Object Data tab is the volume's.
        ob = bpy.data.objects["marble"]
        ob.select_set(True)
        bpy.context.view_layer.objects.active = ob
        yield 0.5  # the Properties editor offers the Object Data tab once it saw the active volume
        for area in bpy.context.window_manager.windows[0].screen.areas:
            if area.type == "PROPERTIES":
                area.spaces[0].context = "DATA"
        # The whole window: the viewport with the live volume and the Properties editor's
        # Object Data tab with the vdbake panel on top.
        # Blender 3.4 has no Python way to pick the sidebar's tab or move a panel above the
        # built-in ones, so for the picture the built-in Volume panels are unregistered and
        # the vdbake panel is what the Object Data tab shows.
        for name in ("DATA_PT_volume_grids", "DATA_PT_volume_file", "DATA_PT_volume_viewport_display",
                     "DATA_PT_volume_viewport_display_slicing", "DATA_PT_volume_render", "DATA_PT_custom_props_volume"):
            cls = getattr(bpy.types, name, None)
            if cls is not None:
                bpy.utils.unregister_class(cls)
        for area in bpy.context.window_manager.windows[0].screen.areas:
            area.tag_redraw()
        yield 0.5
        window = bpy.context.window_manager.windows[0]
        with bpy.context.temp_override(window=window, screen=window.screen, area=window.screen.areas[0]):
            bpy.ops.screen.screenshot(filepath=os.path.abspath(A.screenshot))
    report()


def report():
    rows = []
    for h in RESULTS:
        vdbake = h["frame_received"] - h["started"]
        rows.append(dict(launch=h["started"] - h["changed"], bake=h["bake_seconds"], write=h["write_seconds"],
                         process=vdbake - h["bake_seconds"] - h["write_seconds"], vdbake=vdbake,
                         to_main=h["seen"] - h["frame_received"], reload=h["reloaded"] - h["seen"],
                         to_draw=h["draw_began"] - h["reloaded"], draw=h["drawn"] - h["draw_began"],
                         reloaded=h["reloaded"] - h["changed"], drawn=h["drawn"] - h["changed"], voxels=h["voxels"],
                         draws_before=h["draws_before"], draws_before_seconds=h["draws_before_seconds"],
                         draws_before_first=h["draws_before_first"], standby=h["standby"]))
    keys = ["launch", "vdbake", "bake", "write", "process", "to_main", "reload", "to_draw", "draw", "reloaded", "drawn"]
    print("bench_live: %d edits of marble at 128^3 (live preview, draft, no previews), %d active voxels"
          % (len(rows), rows[0]["voxels"] if rows else 0))
    print("bench_live: load average %s at the start, %s at the end; GL %s; viewport_aa %s"
          % (LOAD[0], " ".join("%.2f" % x for x in os.getloadavg()), gpu.platform.renderer_get(),
             bpy.context.preferences.system.viewport_aa))
    print("bench_live: %d of %d preview bakes ran in a standby vdbake (--no-standby: none)"
          % (sum(r["standby"] for r in rows), len(rows)))
    print("  %-9s %8s %8s %8s" % ("ms", "median", "min", "max"))
    for k in keys:
        v = [1000 * r[k] for r in rows]
        print("  %-9s %8.1f %8.1f %8.1f" % (k, statistics.median(v), min(v), max(v)))
    print("  viewport draws between the edit and the swap: median %s (max %d), %.0f ms of drawing (median)"
          % (statistics.median(r["draws_before"] for r in rows), max(r["draws_before"] for r in rows),
             1000 * statistics.median(r["draws_before_seconds"] for r in rows)))
    with open(os.path.join(A.out, "bench_live.json"), "w") as f:
        json.dump(rows, f, indent=1)
    bpy.ops.wm.quit_blender()


def main():
    global A
    A = parse()
    LOAD.append(" ".join("%.2f" % x for x in os.getloadavg()))
    os.makedirs(A.out, exist_ok=True)
    steps = {"gen": None}

    def tick():
        try:
            if steps["gen"] is None:
                setup()
                steps["gen"] = driver()
                return 0.5
            return next(steps["gen"])
        except StopIteration:
            return None
        except BaseException:
            traceback.print_exc()
            os._exit(1)

    bpy.app.timers.register(tick, first_interval=1.0)


main()
