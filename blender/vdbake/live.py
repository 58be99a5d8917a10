"""Live preview: while the toggle is on, each parameter edit (debounced) bakes a draft (or what
the Quality choice needs instead: bake_options.live_flags) at a capped resolution into its own
folder and swaps it into the viewport. A newer edit cancels the preview bake still running.
Runs on bpy.app.timers (the UI's event loop; never in -b).

Where the time goes (scripts/bench_live measures it): Blender runs its timers only between
redraws, and after an edit it redraws the whole window (a property edit notifies NC_WINDOW),
which with a software-rendered viewport takes hundreds of milliseconds. So the work that does
not need bpy happens outside the timer: an isolated edit starts vdbake from the property's
update callback itself, before that redraw; the recipe's name and domain (`vdbake recipe
--json`, a process of its own) are read once per recipe text, not per edit; and the preview is
swapped in as soon as vdbake reports the frame written (the file is complete and renamed into
place then), without waiting for the process to exit.

vdbake's own start-up is off that path too: a process started for the edit spends ~80-110 ms
(from Blender's large address space: the spawn, then the dynamic loader binding Debian's
libopenvdb's 65 k symbols, then static initialisation) before it reads the recipe, on the same
2 cores as the bake and the redraw. So a standby vdbake (`vdbake --standby`, runner.Standby)
waits with all that done, and the edit hands it the bake's command line. The next one starts
only when no preview bake is running or due (from the timer, once the bake exited), so its
start-up never competes with a bake; an edit that finds none (the previous bake was cancelled
mid-run, or VDBAKE_STANDBY=0) starts vdbake itself as before."""

import os
import time

import bpy

from . import bake, bake_options, importer, params, runner

DEBOUNCE = 0.05   # seconds: an edit this soon after the previous one waits for this much quiet
POLL = 0.01       # seconds between looks at a running preview bake

STATE = {"pending": None, "tracker": None, "last_edit": None}
# One record per preview bake that reached the viewport (the benchmark and the tests read
# these): changed (the edit), started (vdbake launched), frame_received (the reader thread read
# vdbake's "frame" event), seen (the main thread took it), reloaded (Blender has the new
# grids), the .vdb, bake/write seconds as vdbake measured them, whether a standby ran it.
HISTORY = []
_recipe_info = {}  # recipe identity -> `vdbake recipe --json`


def _identity(source):
    """What the recipe's resolved JSON depends on: its text (a Text datablock) or its file."""
    if source.stdin_text is not None:
        return ("-", tuple(source.extra), source.stdin_text)
    try:
        st = os.stat(source.arg)
        return (source.arg, tuple(source.extra), st.st_mtime_ns, st.st_size)
    except OSError:
        return None  # vdbake says what is wrong with it


def recipe_info(exe, source):
    key = _identity(source)
    info = _recipe_info.get(key) if key is not None else None
    if info is None:
        info = runner.run_json(exe, ["recipe"] + source.args() + ["--json"], source.stdin_text)
        if key is not None:
            _recipe_info.clear()  # one recipe at a time is live
            _recipe_info[key] = info
    return info


def on_toggle(settings, context):
    """Live Preview switched on: read the recipe now, so the first edit does not wait for it."""
    if not settings.live_preview:
        runner.close_standbys()
        return
    try:
        exe = bake.executable()
        recipe_info(exe, bake.recipe_source(settings))
        if not bpy.app.background:
            runner.prepare_standby(exe)
    except runner.VdbakeError as e:
        bake.record_error(settings, None, str(e))


def on_change(context, key):
    if not context.scene.vdbake.live_preview or bpy.app.background:
        return  # -b runs no timers: nothing would ever swap a preview in
    now = time.monotonic()
    isolated = STATE["last_edit"] is None or now - STATE["last_edit"] >= DEBOUNCE
    STATE["last_edit"] = now
    if isolated:
        # Leading edge: a lone edit (a click, a typed value, the first step of a drag) bakes at
        # once. Edits that follow within DEBOUNCE (the rest of a drag) wait for quiet.
        STATE["pending"] = None
        _restart(context, now)
    else:
        STATE["pending"] = now
    if not bpy.app.timers.is_registered(_tick):
        bpy.app.timers.register(_tick, first_interval=POLL)


def _start(context):
    settings = context.scene.vdbake
    exe = bake.executable()
    source = bake.recipe_source(settings)
    info = recipe_info(exe, source)
    dims = max(info["domain"]["dims"])
    resolution = settings.resolution if settings.resolution > 0 else dims
    resolution = min(resolution, settings.live_resolution or bake.LIVE_RESOLUTION_CAP)
    frames = settings.frames or ""
    anim = info.get("animation")
    if anim and not frames:
        # One frame: the scene's, clamped to the recipe's.
        frames = str(min(max(context.scene.frame_current, anim["first"]), anim["last"]))
    out = bake.output_dir(settings, info["name"], live=True)
    quality_flags = bake_options.live_flags(settings.quality, settings.target_error, info.get("target_error"))
    args = bake.bake_args(source, out, quality_flags, frames, resolution, [o.name for o in settings.overrides], live=True)
    job = runner.BakeJob(exe, args + ["--force"], source.stdin_text).start(runner.take_standby(exe))
    return bake.Tracker(job, source, info["name"], started=job.started_at,
                       render=bake.render_with_overrides(info.get("render"), [o.name for o in settings.overrides]))


def _restart(context, changed):
    """Cancels the preview bake still running (a newer edit wins) and starts one for `changed`."""
    settings = context.scene.vdbake
    old = STATE["tracker"]
    if old is not None:
        old.job.cancel()
    try:
        tracker = _start(context)
        tracker.changed_at = changed
        tracker.swapped = False
    except runner.VdbakeError as e:
        bake.record_error(settings, None, str(e))
        tracker = None
    STATE["tracker"] = tracker


def _tick():
    context = bpy.context
    now = time.monotonic()
    if STATE["pending"] is not None and now - STATE["pending"] >= DEBOUNCE:
        changed = STATE["pending"]
        STATE["pending"] = None
        _restart(context, changed)
    tracker = STATE["tracker"]
    if tracker is not None:
        tracker.drain()
        if tracker.frames and not tracker.swapped and not tracker.job.cancelled:
            tracker.swapped = True
            _swap_in(context, tracker)
        if tracker.job.done.is_set():
            STATE["tracker"] = None
            message = tracker.failed_message()
            if message and message != "cancelled":
                bake.record_error(context.scene.vdbake, tracker.source, message)
    if STATE["tracker"] is None and STATE["pending"] is None:
        # No preview bake running or due: the next edit's standby starts now, when its start-up
        # takes no CPU from a bake.
        if context.scene.vdbake.live_preview:
            try:
                runner.prepare_standby(bake.executable())
            except runner.VdbakeError:
                pass  # the next edit's bake says what is wrong
        return None
    if STATE["pending"] is None:
        return POLL
    return max(POLL, DEBOUNCE - (now - STATE["pending"]))


def _swap_in(context, tracker):
    """Imports the preview vdbake just reported written: the same Volume object as the final
    bake, pointed at the preview file through a path Blender has not read (fresh_path)."""
    seen = time.monotonic()
    settings = context.scene.vdbake
    number, vdb, voxels = tracker.frames[-1]
    try:
        importer.import_bake(context, tracker.name, [(number, vdb, voxels)], False, select=False,
                             render=tracker.render)
    except RuntimeError as e:
        bake.record_error(settings, tracker.source, str(e))
        return
    reloaded = time.monotonic()
    frame = tracker.frame_events[-1]
    HISTORY.append(dict(changed=tracker.changed_at, started=tracker.started, frame_received=frame["received"],
                        seen=seen, reloaded=reloaded, vdb=vdb, bake_seconds=frame.get("bake_seconds", 0.0),
                        write_seconds=frame.get("write_seconds", 0.0), voxels=voxels, standby=tracker.job.via_standby))
    settings.last_error = settings.last_error_line = ""
    settings.status = "Live preview: %.0f ms from the edit" % (1000 * (reloaded - tracker.changed_at))
    for window in context.window_manager.windows:
        for area in window.screen.areas:
            if area.type == "VIEW_3D":
                area.tag_redraw()


def register():
    params._on_change.append(on_change)


def unregister():
    if on_change in params._on_change:
        params._on_change.remove(on_change)
    if bpy.app.timers.is_registered(_tick):
        bpy.app.timers.unregister(_tick)
    if STATE["tracker"] is not None:
        STATE["tracker"].job.cancel()
    runner.close_standbys()
    STATE.update(pending=None, tracker=None, last_edit=None)
    _recipe_info.clear()
