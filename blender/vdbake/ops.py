"""Operators: bake (synchronous in background mode, a subprocess followed by a modal timer in
the UI), cancel, load the recipe's parameters, apply the overrides to the recipe, open the
bake's slices as images, import a farm part set as one collection."""

import os

import bpy

from . import bake, bake_options, importer, params, runner

# The one final bake running from the UI: {"job", "tracker", "timer"}; cancel terminates it.
RUNNING = {}


def abandon_running(wait=5.0):
    """Ends the UI's bake (SIGTERM, then waits up to `wait` s for vdbake to remove its
    temporaries) and forgets it, so the next Bake can start. For a modal operator Blender
    aborted (cancel) and for a file load (load_post), where nothing would ever drain it."""
    job = RUNNING.get("job")
    RUNNING.clear()
    if job is not None:
        job.cancel()
        job.wait(wait)


@bpy.app.handlers.persistent
def on_load_post(*_args):
    """Loading a file ends the window's modal handlers; if Blender did not call cancel() (the
    operator's timer and state belong to the old file), this still clears the running bake."""
    if RUNNING:
        abandon_running()


class VDBAKE_PG_override(bpy.types.PropertyGroup):
    """One override, `key=value` in its name (the operator takes [{"name": "key=value"}])."""


def _fail(op, settings, source, message):
    bake.record_error(settings, source, message)
    settings.status = "Bake failed"
    op.report({"ERROR"}, message)
    return {"CANCELLED"}


class VDBAKE_OT_bake(bpy.types.Operator):
    """Bake the recipe with vdbake and import the result as a Volume object"""
    bl_idname = "vdbake.bake"
    bl_label = "Bake"
    bl_options = {"REGISTER"}

    recipe: bpy.props.StringProperty(name="Recipe", description="Recipe file (.toml); empty: the scene's vdbake settings", subtype="FILE_PATH")
    quality: bpy.props.StringProperty(name="Quality", description="A --quality choice (draft, preview, final, reference), "
                                      "RECIPE (the recipe's own [quality]) or TARGET_ERROR; empty: the scene's")
    target_error: bpy.props.StringProperty(name="Target Error", description="--target-error: E or grid=E,...; "
                                           "with quality TARGET_ERROR (or empty quality); empty: the scene's")
    frames: bpy.props.StringProperty(name="Frames", description="12 or 10-20; empty: the scene's (all frames when that is empty too)")
    resolution: bpy.props.IntProperty(name="Resolution", default=-1, min=-1, description="Voxels along the longest side; 0: the recipe's; -1: the scene's")
    overrides: bpy.props.CollectionProperty(type=VDBAKE_PG_override, name="Overrides", description="key=value items, after the scene's")
    usd: bpy.props.BoolProperty(name="Also write USD", options={"SKIP_SAVE"},
                                description="Write NAME.usda beside the bake (--usd); unset: the scene's")

    def _prepare(self, context, source):
        settings = context.scene.vdbake
        exe = bake.executable()
        info = runner.run_json(exe, ["recipe"] + source.args() + ["--json"], source.stdin_text)
        quality, target_error = self.quality, self.target_error
        if not quality:
            quality = bake_options.TARGET_ERROR if target_error else settings.quality
        if quality == bake_options.TARGET_ERROR and not target_error:
            target_error = settings.target_error
        quality_flags = bake_options.bake_flags(quality, target_error)
        frames = self.frames or settings.frames
        resolution = self.resolution if self.resolution >= 0 else settings.resolution
        overrides = ([] if self.recipe else [o.name for o in settings.overrides]) + [o.name for o in self.overrides]
        out = bake.output_dir(settings, info["name"])
        usd = self.usd if self.properties.is_property_set("usd") else settings.write_usd
        args = bake.bake_args(source, out, quality_flags, frames, resolution, overrides, usd=usd)
        info["render"] = bake.render_with_overrides(info.get("render"), overrides)
        return exe, info, args

    def execute(self, context):
        settings = context.scene.vdbake
        if RUNNING:
            self.report({"ERROR"}, "a bake is already running")
            return {"CANCELLED"}
        source = None
        try:
            source = bake.recipe_source(settings, self.recipe)
            exe, info, args = self._prepare(context, source)
        except runner.VdbakeError as e:
            return _fail(self, settings, source, str(e))
        if not self.recipe and not params.PARAMS:
            params.register_recipe(info)
            params.apply_overrides_to_properties(context.scene)
        job = runner.BakeJob(exe, args, source.stdin_text).start()
        tracker = bake.Tracker(job, source, info["name"], render=info.get("render"))
        settings.progress = 0.0
        settings.status = "Baking %s" % info["name"]
        if bpy.app.background:
            # No modal timers in -b: wait here, so scripts and tests get the result at once.
            job.wait()
            return self._finish(context, tracker)
        self._timer = context.window_manager.event_timer_add(0.1, window=context.window)
        RUNNING.update(job=job, tracker=tracker, timer=self._timer)
        context.window_manager.modal_handler_add(self)
        return {"RUNNING_MODAL"}

    def _finish(self, context, tracker):
        try:
            ob, message = bake.finish(context, tracker)
        except RuntimeError as e:
            return _fail(self, context.scene.vdbake, tracker.source, str(e))
        if message:
            self.report({"WARNING"} if message == "cancelled" else {"ERROR"}, message)
            return {"CANCELLED"}
        self.report({"INFO"}, context.scene.vdbake.status)
        return {"FINISHED"}

    def modal(self, context, event):
        tracker = RUNNING.get("tracker")
        if event.type == "ESC" and RUNNING:
            RUNNING["job"].cancel()
        if event.type != "TIMER" or tracker is None:
            return {"PASS_THROUGH"}
        tracker.drain()
        context.scene.vdbake.progress = tracker.progress
        for area in context.screen.areas if context.screen else []:
            if area.type in ("VIEW_3D", "PROPERTIES"):
                area.tag_redraw()
        if not tracker.job.done.is_set():
            return {"PASS_THROUGH"}
        context.window_manager.event_timer_remove(self._timer)
        RUNNING.clear()
        return self._finish(context, tracker)

    def cancel(self, context):
        """Blender aborted the modal (a file load, the window closing): end the bake with it."""
        try:
            context.window_manager.event_timer_remove(self._timer)
        except (AttributeError, ReferenceError, RuntimeError):
            pass  # the window manager went with the old file
        abandon_running()


class VDBAKE_OT_cancel(bpy.types.Operator):
    """Stop the running bake (vdbake removes its temporary files; the last good volume stays)"""
    bl_idname = "vdbake.cancel"
    bl_label = "Cancel"

    @classmethod
    def poll(cls, context):
        return bool(RUNNING)

    def execute(self, context):
        RUNNING["job"].cancel()
        return {"FINISHED"}


class VDBAKE_OT_load_params(bpy.types.Operator):
    """Read the recipe's parameters (vdbake recipe --json) into editable properties"""
    bl_idname = "vdbake.load_params"
    bl_label = "Load Parameters"

    def execute(self, context):
        settings = context.scene.vdbake
        source = None
        try:
            exe = bake.executable()
            source = bake.recipe_source(settings)
            info = runner.run_json(exe, ["recipe"] + source.args() + ["--json"], source.stdin_text)
        except runner.VdbakeError as e:
            return _fail(self, settings, source, str(e))
        params.register_recipe(info)
        params.apply_overrides_to_properties(context.scene)
        settings.loaded_recipe = info["name"]
        settings.last_error = settings.last_error_line = ""
        return {"FINISHED"}


class VDBAKE_OT_clear_overrides(bpy.types.Operator):
    """Forget the parameter edits (the recipe's own values apply again)"""
    bl_idname = "vdbake.clear_overrides"
    bl_label = "Reset"

    def execute(self, context):
        context.scene.vdbake.overrides.clear()
        return bpy.ops.vdbake.load_params()


class VDBAKE_OT_apply_overrides(bpy.types.Operator):
    """Write the edited values into the recipe (vdbake set: each value rewritten in place,
    comments and order kept)"""
    bl_idname = "vdbake.apply_overrides"
    bl_label = "Apply to Recipe"

    @classmethod
    def poll(cls, context):
        return len(context.scene.vdbake.overrides) > 0

    def execute(self, context):
        settings = context.scene.vdbake
        source = None
        try:
            exe = bake.executable()
            source = bake.recipe_source(settings)
            if settings.source == "BUNDLED":
                raise runner.VdbakeError("bundled recipes are read-only; bake from a copy (a file or a Text)")
            edits = [o.name for o in settings.overrides]
            out = runner.run_text(exe, ["set"] + source.args() + edits, source.stdin_text)
            if source.stdin_text is not None:
                settings.text.from_string(out)
        except runner.VdbakeError as e:
            return _fail(self, settings, source, str(e))
        settings.overrides.clear()
        self.report({"INFO"}, "wrote %d value%s into %s" % (len(edits), "" if len(edits) == 1 else "s", source.display))
        return bpy.ops.vdbake.load_params()


class VDBAKE_OT_open_slices(bpy.types.Operator):
    """Open the bake's EXR slices as Blender images (shown in an open Image Editor). Slices
    carry density as Y, color as RGB, and without density their first float grid (flame,
    temperature) as Y too: the layers Blender's Image Editor shows"""
    bl_idname = "vdbake.open_slices"
    bl_label = "Open Slices"

    filepath: bpy.props.StringProperty(name="Slice", subtype="FILE_PATH", description="One slice; empty: every slice of the last bake")

    def execute(self, context):
        paths = [bpy.path.abspath(self.filepath)] if self.filepath else bake.last_slices(context.scene.vdbake)
        paths = [p for p in paths if os.path.isfile(p)]
        if not paths:
            self.report({"ERROR"}, "no slices: bake a recipe with [[preview]] slices first")
            return {"CANCELLED"}
        images = []
        for path in paths:
            img = bpy.data.images.load(path, check_existing=True)
            img.reload()  # a re-bake rewrote the file: show its pixels, not the cached ones
            images.append(img)
        for area in context.screen.areas if context.screen else []:
            if area.type == "IMAGE_EDITOR":
                area.spaces.active.image = images[0]
        self.report({"INFO"}, "opened %d slice%s" % (len(images), "" if len(images) == 1 else "s"))
        return {"FINISHED"}


class VDBAKE_OT_import_parts(bpy.types.Operator):
    """Import a farm part set (NAME.partIIofNN[_FFFF].vdb) as one collection of Volume objects
    sharing one material"""
    bl_idname = "vdbake.import_parts"
    bl_label = "Import Parts"

    filepath: bpy.props.StringProperty(name="Part", subtype="FILE_PATH", description="Any part file of the set")
    filter_glob: bpy.props.StringProperty(default="*.part*of*.vdb", options={"HIDDEN"})

    def invoke(self, context, event):
        context.window_manager.fileselect_add(self)
        return {"RUNNING_MODAL"}

    def execute(self, context):
        try:
            coll = importer.import_parts(context, bpy.path.abspath(self.filepath))
        except (ValueError, RuntimeError) as e:
            self.report({"ERROR"}, str(e))
            context.scene.vdbake.last_error = str(e)
            return {"CANCELLED"}
        context.scene.vdbake.status = "Imported %s: %d parts" % (coll.name, len(coll.objects))
        self.report({"INFO"}, context.scene.vdbake.status)
        return {"FINISHED"}


CLASSES = (VDBAKE_PG_override, VDBAKE_OT_bake, VDBAKE_OT_cancel, VDBAKE_OT_load_params,
           VDBAKE_OT_clear_overrides, VDBAKE_OT_apply_overrides, VDBAKE_OT_open_slices, VDBAKE_OT_import_parts)
