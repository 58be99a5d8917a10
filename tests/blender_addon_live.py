"""The add-on's UI path in a windowed Blender (tests/blender_addon_live.sh runs it under Xvfb;
the modal bake and the live preview run on the UI's timers, which `blender -b` never runs):

    blender --factory-startup -noaudio --python-exit-code 1 --python tests/blender_addon_live.py -- \
        --zip build/vdbake_blender.zip --vdbake build/vdbake --work DIR

Checks: the Bake button's modal operator bakes and imports into OUTPUT/marble/; with Live
Preview on, a parameter edit re-bakes into OUTPUT/marble_live/ (the final bake's file stays byte
for byte), swaps the new file into the same object, and the grids Blender loaded hold other
voxels; a newer edit cancels a preview bake still running, which leaves no file or temporary
behind and never reaches the viewport. Preview bakes run in the standby vdbake started ahead
(when Live Preview is switched on, and again after each preview bake exits); switching Live
Preview off, changing the executable preference and disabling the add-on close it (exit 0).
The Quality menu's Recipe bakes a recipe whose [quality] holds target_error; loading a file
during a bake ends it and clears the running state (cancel() and the load_post handler)."""

import argparse
import hashlib
import os
import sys
import time
import traceback

import bpy

FAILURES = []
A = None


def check(cond, what):
    print(("  ok   " if cond else "  FAIL ") + what, flush=True)
    if not cond:
        FAILURES.append(what)


def parse():
    argv = sys.argv[sys.argv.index("--") + 1:]
    p = argparse.ArgumentParser()
    p.add_argument("--zip", required=True)
    p.add_argument("--vdbake", required=True)
    p.add_argument("--work", required=True)
    return p.parse_args(argv)


def digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def loaded_density(ob):
    """(file Blender loaded for `ob`, a fingerprint of its density voxels read with pyopenvdb)."""
    import pyopenvdb
    ev = ob.evaluated_get(bpy.context.evaluated_depsgraph_get()).data
    ev.grids.load()
    path = bpy.path.abspath(ev.grids.frame_filepath)
    grid = pyopenvdb.read(path, "density")
    acc = grid.getConstAccessor()
    lo, hi = grid.evalActiveVoxelBoundingBox()
    samples = tuple(round(acc.getValue((lo[0] + (hi[0] - lo[0]) * i // 7, lo[1] + (hi[1] - lo[1]) * i // 5,
                                        lo[2] + (hi[2] - lo[2]) * i // 3)), 6) for i in range(8))
    return path, (grid.activeVoxelCount(), tuple(hi), samples)


def wait_for(cond, seconds, what):
    """Yields (to the UI loop) until cond() holds; fails the test after `seconds`."""
    deadline = time.monotonic() + seconds
    while not cond():
        if time.monotonic() > deadline:
            raise RuntimeError("timed out after %d s waiting for %s (panel: %r %r)" % (
                seconds, what, bpy.context.scene.vdbake.status, bpy.context.scene.vdbake.last_error))
        yield 0.02


def standby_proc(exe):
    from vdbake import runner
    standby = runner._standby.get(exe)
    return standby.proc if standby is not None and standby.proc.poll() is None else None


def live_quality(scene, s, ident):
    """A live preview keeps the Quality choice: Target Error passes its value (before the fix
    every preview passed --quality draft), Recipe with a recipe whose [quality] holds
    target_error passes no sampling flag (a draft against it is exit 2), and a preset previews
    as a draft."""
    from vdbake import live, params

    def preview(key_ident, value, what):
        before = len(live.HISTORY)
        setattr(scene.vdbake_params, key_ident, value)
        tracker = live.STATE["tracker"]
        cmd = tracker.job.cmd if tracker is not None else []
        yield from wait_for(lambda: live.STATE["tracker"] is None and live.STATE["pending"] is None, 60, what)
        return cmd, len(live.HISTORY) > before

    s.quality, s.target_error = "TARGET_ERROR", "0.1"
    cmd, shown = yield from preview(ident, (3.0, 3.0, 3.0), "the Target Error preview")
    check(shown and s.last_error == "" and "--target-error" in cmd and cmd[cmd.index("--target-error") + 1] == "0.1"
          and "--quality" not in cmd, "Quality Target Error 0.1: the preview passes --target-error 0.1 (%s, %r)"
          % (" ".join(cmd[2:]), s.last_error))
    targeted = bpy.data.texts.new("targeted_live.toml")
    targeted.from_string('name = "targeted"\n[domain]\nmin = [-1, -1, -1]\nmax = [1, 1, 1]\nresolution = 24\n'
                         '[quality]\ntarget_error = 0.05\n'
                         '[fields.n]\ntype = "fbm"\nfrequency = 3.0\n[grids.density]\nfield = "n"\n')
    s.source, s.text, s.quality = "TEXT", targeted, "RECIPE"
    s.overrides.clear()
    bpy.ops.vdbake.load_params()
    n_ident = {e["key"]: i for i, e in params.PARAMS}["fields.n.frequency"]
    cmd, shown = yield from preview(n_ident, (4.0, 4.0, 4.0), "the Recipe preview of a target_error recipe")
    check(shown and s.last_error == "" and "--quality" not in cmd and "--target-error" not in cmd,
          "Quality Recipe, [quality] target_error: the preview passes no sampling flag (%s, %r)"
          % (" ".join(cmd[2:]), s.last_error))
    s.source, s.quality = "BUNDLED", "final"
    s.overrides.clear()
    bpy.ops.vdbake.load_params()
    cmd, shown = yield from preview(ident, (2.75, 2.75, 2.75), "the preview with a preset")
    check(shown and "--quality" in cmd and cmd[cmd.index("--quality") + 1] == "draft",
          "Quality Final: the preview is a draft (%s)" % " ".join(cmd[2:]))


def steps():
    from vdbake import fresh_path, live, ops, params, runner
    exe = os.path.abspath(A.vdbake)
    scene = bpy.context.scene
    s = scene.vdbake
    out = os.path.join(os.path.abspath(A.work), "out")
    s.output_dir = out + os.sep
    s.source = "BUNDLED"
    s.bundled = "marble"

    # The Bake button: the modal operator with its timer, as a click runs it.
    window = bpy.context.window_manager.windows[0]
    area = next(a for a in window.screen.areas if a.type == "VIEW_3D")
    with bpy.context.temp_override(window=window, screen=window.screen, area=area):
        r = bpy.ops.vdbake.bake(quality="draft", resolution=32)
    check(r == {"RUNNING_MODAL"}, "the Bake operator runs modal in the UI (%s)" % r)
    yield from wait_for(lambda: not ops.RUNNING, 60, "the final bake")
    final = os.path.join(out, "marble", "marble.vdb")
    ob = bpy.data.objects.get("marble")
    check(ob is not None and os.path.isfile(final), "the final bake wrote marble/marble.vdb and made the object")
    check(fresh_path.original(bpy.path.abspath(ob.data.filepath)) == final, "the object reads the final bake (%s)"
          % ob.data.filepath)
    final_digest = digest(final)
    final_mtime = os.stat(final).st_mtime_ns
    path0, voxels0 = loaded_density(ob)

    # The Quality menu's Recipe: a recipe whose [quality] holds target_error bakes from the Bake
    # button (no --quality passed, which would conflict with it: exit 2 before the fix).
    targeted = bpy.data.texts.new("targeted.toml")
    targeted.from_string('name = "targeted"\n[domain]\nmin = [-1, -1, -1]\nmax = [1, 1, 1]\nresolution = 24\n'
                         '[quality]\ntarget_error = 0.05\n'
                         '[fields.n]\ntype = "fbm"\nfrequency = 3.0\n[grids.density]\nfield = "n"\n')
    s.source, s.text, s.quality = "TEXT", targeted, "RECIPE"
    with bpy.context.temp_override(window=window, screen=window.screen, area=area):
        r = bpy.ops.vdbake.bake()
    yield from wait_for(lambda: not ops.RUNNING, 60, "the Recipe-quality bake")
    check(r == {"RUNNING_MODAL"} and s.last_error == "" and bpy.data.objects.get("targeted") is not None,
          "Quality Recipe bakes a target_error recipe from the Bake button (%r)" % s.last_error)
    s.source = "BUNDLED"  # the bakes below pass quality="draft"

    # A file loaded during a bake: Blender ends the modal (cancel()) and load_post clears the
    # running state and ends vdbake; before the fix every later Bake said "a bake is already
    # running" until Blender restarted.
    with bpy.context.temp_override(window=window, screen=window.screen, area=area):
        r = bpy.ops.vdbake.bake(quality="draft", resolution=400)
    check(r == {"RUNNING_MODAL"} and bool(ops.RUNNING), "a slow bake runs modal")
    job, tracker = ops.RUNNING.get("job"), ops.RUNNING.get("tracker")
    # The modal drains the events: its progress says the bake is evaluating.
    yield from wait_for(lambda: job is None or tracker.progress > 0 or job.done.is_set(), 60, "the slow bake to start")
    check(job is not None and not job.done.is_set(), "the slow bake is running when the file loads")
    bpy.ops.wm.read_homefile(use_empty=True)
    yield 0.2
    check(not ops.RUNNING, "loading a file clears the running bake")
    yield from wait_for(lambda: job is None or job.done.is_set(), 30, "vdbake to exit after the file load")
    check(job is not None and job.cancelled and job.returncode not in (None, 0),
          "the bake's vdbake ended with the file (exit %s)" % (job.returncode if job else None))
    scene = bpy.context.scene
    s = scene.vdbake
    s.output_dir = out + os.sep
    s.source, s.bundled = "BUNDLED", "marble"
    window = bpy.context.window_manager.windows[0]
    area = next(a for a in window.screen.areas if a.type in ("VIEW_3D", "PROPERTIES", "OUTLINER", "INFO")) \
        if window.screen.areas else None
    with bpy.context.temp_override(window=window, screen=window.screen, area=area):
        r = bpy.ops.vdbake.bake(quality="draft", resolution=32)
    check(r == {"RUNNING_MODAL"}, "a new bake starts after the file load (%s)" % r)
    yield from wait_for(lambda: not ops.RUNNING, 60, "the bake after the file load")
    ob = bpy.data.objects.get("marble")
    check(ob is not None and s.last_error == "", "the bake after the file load imported marble (%r)" % s.last_error)
    final_digest = digest(final)
    final_mtime = os.stat(final).st_mtime_ns
    path0, voxels0 = loaded_density(ob)

    # Live preview: an edit re-bakes into marble_live/ and swaps it into the same object (at
    # the final bake's resolution, so only the edit changes the voxels).
    bpy.ops.vdbake.load_params()
    ident = {e["key"]: i for i, e in params.PARAMS}["fields.turb.frequency"]
    s.live_resolution = 32
    s.live_preview = True
    waiting = standby_proc(exe)
    check(waiting is not None, "switching Live Preview on starts a standby vdbake")
    ob.select_set(False)  # the user looks at something else: a preview leaves the selection alone
    bpy.context.view_layer.objects.active = None
    before = len(live.HISTORY)
    setattr(scene.vdbake_params, ident, (3.5, 3.5, 3.5))
    yield from wait_for(lambda: len(live.HISTORY) > before, 60, "the live preview of the first edit")
    h = live.HISTORY[-1]
    live_vdb = os.path.join(out, "marble_live", "marble.vdb")
    check(h["vdb"] == live_vdb and os.path.isfile(live_vdb), "the preview went to marble_live/ (%s)" % h["vdb"])
    check(h["standby"], "the standby ran the first edit's bake")
    check(digest(final) == final_digest and os.stat(final).st_mtime_ns == final_mtime,
          "the final bake's file is untouched")
    check(bpy.data.objects.get("marble") == ob and len([o for o in bpy.data.objects if o.type == "VOLUME"]) == 1,
          "the preview reuses the volume object")
    path1, voxels1 = loaded_density(ob)
    check(fresh_path.original(path1) == live_vdb, "Blender loaded the preview file (%s)" % path1)
    check(voxels1 != voxels0, "the loaded grids changed (%s -> %s)" % (voxels0[:2], voxels1[:2]))
    check(not ob.select_get() and bpy.context.view_layer.objects.active is None, "the preview kept the selection")
    check(s.status.startswith("Live preview:") and s.last_error == "", "the panel reports the preview (%r)" % s.status)

    # A second edit: another preview, other voxels again, in the standby started once the first
    # edit's bake had exited.
    yield from wait_for(lambda: live.STATE["tracker"] is None, 30, "the first preview bake to exit")
    check(standby_proc(exe) not in (None, waiting), "a new standby waits once the preview bake exited")
    before = len(live.HISTORY)
    setattr(scene.vdbake_params, ident, (1.5, 1.5, 1.5))
    yield from wait_for(lambda: len(live.HISTORY) > before, 60, "the live preview of the second edit")
    path2, voxels2 = loaded_density(ob)
    check(fresh_path.original(path2) == live_vdb and path2 != path1 and voxels2 not in (voxels0, voxels1), "a second edit shows other voxels")
    check(live.HISTORY[-1]["standby"], "the second edit's bake ran in the new standby")

    # A burst of edits (a slider drag): the first bakes at once, the rest wait for 50 ms of
    # quiet, and the preview that stays is the last edit's.
    yield from wait_for(lambda: live.STATE["tracker"] is None, 30, "the preview bake to exit")
    before = len(live.HISTORY)
    setattr(scene.vdbake_params, ident, (2.0, 2.0, 2.0))
    first_edit_done = time.monotonic()
    setattr(scene.vdbake_params, ident, (2.25, 2.25, 2.25))
    check(live.STATE["pending"] is not None, "an edit right after another waits for quiet")
    yield from wait_for(lambda: live.STATE["tracker"] is None and live.STATE["pending"] is None
                        and len(live.HISTORY) > before, 60, "the burst's preview")
    check(live.HISTORY[-1]["changed"] >= first_edit_done, "the preview shown is the burst's last edit")
    check([o.name for o in s.overrides] == ["fields.turb.frequency=[2.25, 2.25, 2.25]"], "one override, the last value")

    # A newer edit cancels the preview bake still running: a slow one (320^3), then, once it
    # is evaluating, a fast one (24^3).
    yield from wait_for(lambda: live.STATE["tracker"] is None, 30, "the preview bake to exit")
    s.resolution = s.live_resolution = 320  # above the recipe's 160: the scene's resolution asks for it
    before = len(live.HISTORY)
    setattr(scene.vdbake_params, ident, (2.5, 2.5, 2.5))
    slow = live.STATE["tracker"]
    check(slow is not None, "the edit started a preview bake at once")
    yield from wait_for(lambda: slow.progress > 0 or slow.job.done.is_set(), 60,
                        "the slow preview bake to start evaluating")
    check(not slow.job.done.is_set(), "the slow preview bake is still running when the next edit comes")
    check(slow.job.via_standby, "the slow preview bake runs in a standby")
    s.resolution, s.live_resolution = 0, 24
    setattr(scene.vdbake_params, ident, (4.5, 4.5, 4.5))
    yield from wait_for(lambda: slow.job.done.is_set(), 30, "the cancelled bake to exit")
    check(slow.job.cancelled and slow.job.returncode == 143, "the newer edit cancelled it (SIGTERM, exit %s)"
          % slow.job.returncode)
    yield from wait_for(lambda: len(live.HISTORY) > before, 60, "the preview of the newer edit")
    yield from wait_for(lambda: live.STATE["tracker"] is None, 30, "the newer preview bake to exit")
    check(len(live.HISTORY) == before + 1, "only the newer edit reached the viewport (%d previews)"
          % (len(live.HISTORY) - before))
    left = sorted(f for f in os.listdir(os.path.join(out, "marble_live")) if f != fresh_path.LINK_DIR)
    check(left == ["marble.vdb"], "no partial file or temporary left in marble_live/ (%s)" % left)
    path3, voxels3 = loaded_density(ob)
    check(fresh_path.original(path3) == live_vdb and voxels3[1] == (23, 23, 23), "the viewport shows the newer 24^3 preview (%s)"
          % (voxels3[1],))
    check(digest(final) == final_digest, "the final bake's file is still untouched")
    yield from live_quality(scene, s, ident)

    # Closing the standby: Live Preview off, a changed executable preference, the add-on
    # disabled; each time the waiting process exits 0 (its stdin closed before a command).
    prefs = bpy.context.preferences.addons["vdbake"].preferences
    for what, close in (
            ("switching Live Preview off", lambda: setattr(s, "live_preview", False)),
            ("changing the executable preference",
             lambda: setattr(prefs, "executable", os.path.join(os.path.dirname(exe), ".", os.path.basename(exe)))),
            ("disabling the add-on", lambda: bpy.ops.preferences.addon_disable(module="vdbake"))):
        if standby_proc(exe) is None:
            s.live_preview = True  # switching it on starts one
        waiting = standby_proc(exe)
        check(waiting is not None, "a standby waits before %s" % what)
        if waiting is None:
            continue
        close()
        yield from wait_for(lambda: waiting.poll() is not None, 10, "the standby to exit after %s" % what)
        check(waiting.returncode == 0, "%s closes the standby (exit %s)" % (what, waiting.returncode))


def main():
    global A
    A = parse()
    state = {"gen": None}

    def tick():
        try:
            if state["gen"] is None:
                bpy.ops.preferences.addon_install(filepath=os.path.abspath(A.zip), overwrite=True)
                bpy.ops.preferences.addon_enable(module="vdbake")
                bpy.context.preferences.addons["vdbake"].preferences.executable = os.path.abspath(A.vdbake)
                for ob in list(bpy.data.objects):
                    bpy.data.objects.remove(ob, do_unlink=True)
                state["gen"] = steps()
            return next(state["gen"])
        except StopIteration:
            pass
        except BaseException:
            traceback.print_exc()
            FAILURES.append("exception")
        print("blender_addon_live: %s" % ("%d check(s) failed" % len(FAILURES) if FAILURES else "all checks passed"),
              flush=True)
        os._exit(1 if FAILURES else 0)

    # persistent: the steps load a file (wm.read_homefile), which drops non-persistent timers.
    bpy.app.timers.register(tick, first_interval=0.5, persistent=True)


main()
