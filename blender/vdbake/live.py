"""Live preview: while the toggle is on, each parameter edit (debounced) bakes a draft at a
capped resolution into its own folder and swaps it into the viewport. A newer edit cancels the
preview bake still running. Runs on bpy.app.timers (the UI's event loop; never in -b)."""

import time

import bpy

from . import bake, params, runner

DEBOUNCE = 0.05   # seconds of quiet after an edit before a preview bake starts
POLL = 0.01       # seconds between looks at a running preview bake

STATE = {"pending": None, "tracker": None, "changed_at": None}
# One record per preview bake that reached the viewport (the benchmark reads these):
# changed (the edit), started, exited (vdbake done), reloaded (Blender has the new grids),
# bake/write seconds as vdbake measured them.
HISTORY = []


def on_change(context, key):
    if not context.scene.vdbake.live_preview:
        return
    now = time.monotonic()
    STATE["pending"] = now
    STATE["changed_at"] = now  # latency counts from the last edit, the one the preview shows
    if not bpy.app.timers.is_registered(_tick):
        bpy.app.timers.register(_tick, first_interval=DEBOUNCE)


def _start(context):
    settings = context.scene.vdbake
    exe = bake.executable()
    source = bake.recipe_source(settings)
    info = runner.run_json(exe, ["recipe"] + source.args() + ["--json"], source.stdin_text)
    dims = max(info["domain"]["dims"])
    resolution = settings.resolution if settings.resolution > 0 else dims
    resolution = min(resolution, settings.live_resolution or bake.LIVE_RESOLUTION_CAP)
    frames = settings.frames or ""
    anim = info.get("animation")
    if anim and not frames:
        # One frame: the scene's, clamped to the recipe's.
        frames = str(min(max(context.scene.frame_current, anim["first"]), anim["last"]))
    out = bake.output_dir(settings, info["name"], live=True)
    args = bake.bake_args(source, out, "draft", frames, resolution, [o.name for o in settings.overrides], live=True)
    job = runner.BakeJob(exe, args + ["--force"], source.stdin_text).start()
    return bake.Tracker(job, source, info["name"])


def _tick():
    context = bpy.context
    settings = context.scene.vdbake
    now = time.monotonic()
    tracker = STATE["tracker"]
    if STATE["pending"] is not None and now - STATE["pending"] >= DEBOUNCE:
        changed = STATE["changed_at"]
        STATE["pending"] = None
        if tracker is not None:
            tracker.job.cancel()  # a newer edit wins
        try:
            tracker = _start(context)
            tracker.changed_at = changed
        except runner.VdbakeError as e:
            bake.record_error(settings, None, str(e))
            tracker = None
        STATE["tracker"] = tracker
    if tracker is not None:
        tracker.drain()
        if tracker.job.done.is_set():
            STATE["tracker"] = None
            if not tracker.job.cancelled:
                _swap_in(context, tracker)
    if STATE["tracker"] is None and STATE["pending"] is None:
        return None
    return POLL if STATE["pending"] is None else max(POLL, DEBOUNCE - (now - STATE["pending"]))


def _swap_in(context, tracker):
    exited = time.monotonic()
    try:
        ob, message = bake.finish(context, tracker)
    except RuntimeError as e:
        bake.record_error(context.scene.vdbake, tracker.source, str(e))
        return
    if message:
        return
    reloaded = time.monotonic()
    frame = tracker.frame_events[-1] if tracker.frame_events else {}
    HISTORY.append(dict(changed=tracker.changed_at, started=tracker.started, exited=exited, reloaded=reloaded,
                        bake_seconds=frame.get("bake_seconds", 0.0), write_seconds=frame.get("write_seconds", 0.0),
                        voxels=sum(g["active_voxels"] for g in frame.get("grids", []))))
    context.scene.vdbake.status = "Live preview: %.0f ms from the edit" % (1000 * (reloaded - tracker.changed_at))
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
    STATE.update(pending=None, tracker=None, changed_at=None)
