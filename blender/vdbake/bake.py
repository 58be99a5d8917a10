"""What a bake needs from the scene settings, and what happens when it ends: the command
line, the recipe source (file, bundled, or a Text datablock on stdin), the output folder, and
the import of the frames the bake reported."""

import json
import os
import re
import tempfile
import time

import bpy

from . import compat, importer, runner

ADDON_DIR = os.path.dirname(__file__)
BUNDLED_DIR = os.path.join(ADDON_DIR, "recipes")
LIVE_RESOLUTION_CAP = 128


def executable():
    exe = runner.find_executable(compat.preferences().executable)
    runner.check_executable(exe)
    return exe


def bundled_recipes():
    if not os.path.isdir(BUNDLED_DIR):
        return []
    return sorted(os.path.splitext(f)[0] for f in os.listdir(BUNDLED_DIR) if f.endswith(".toml"))


class RecipeSource:
    """arg: the recipe argument of a vdbake command ("-" for stdin), with its stdin text and
    the options naming it; `path` is where errors point (a file, or the Text's name)."""

    def __init__(self, arg, extra=(), stdin_text=None, display=None, text_name=None):
        self.arg, self.extra, self.stdin_text = arg, list(extra), stdin_text
        self.display = display or arg
        self.text_name = text_name

    def args(self):
        return [self.arg] + self.extra

    def line(self, number):
        """Text of line `number` of the recipe (for the error display), or ""."""
        try:
            if self.stdin_text is not None:
                lines = self.stdin_text.splitlines()
            else:
                with open(self.arg, encoding="utf-8") as f:
                    lines = f.read().splitlines()
            return lines[number - 1].strip() if 0 < number <= len(lines) else ""
        except OSError:
            return ""


def recipe_source(settings, recipe_path=""):
    if recipe_path:
        return RecipeSource(bpy.path.abspath(recipe_path))
    if settings.source == "TEXT":
        if settings.text is None:
            raise runner.VdbakeError("choose a Text datablock holding the recipe")
        name = settings.text.name
        base = os.path.dirname(bpy.data.filepath) if bpy.data.filepath else os.getcwd()
        return RecipeSource("-", ["--recipe-name", name, "--base-dir", base], settings.text.as_string(),
                            display=name, text_name=name)
    if settings.source == "BUNDLED":
        if not settings.bundled:
            raise runner.VdbakeError("no bundled recipe chosen")
        return RecipeSource(os.path.join(BUNDLED_DIR, settings.bundled + ".toml"))
    if not settings.recipe_file:
        raise runner.VdbakeError("choose a recipe file (.toml)")
    return RecipeSource(bpy.path.abspath(settings.recipe_file))


def output_root(settings):
    """The folder bakes go under: the setting, else //vdbake/ beside the .blend, else (an
    unsaved .blend) a temporary folder."""
    if settings.output_dir:
        return bpy.path.abspath(settings.output_dir)
    if bpy.data.filepath:
        return bpy.path.abspath("//vdbake/")
    return os.path.join(tempfile.gettempdir(), "vdbake")


def output_dir(settings, name, live=False):
    """ROOT/NAME/ for bakes, ROOT/NAME_live/ for live previews (never over the final bake)."""
    return os.path.join(output_root(settings), name + ("_live" if live else ""))


def bake_args(source, out, quality_flags, frames, resolution, overrides, live=False, usd=False):
    """quality_flags: from bake_options.bake_flags (none: the recipe's own [quality]); usd:
    also write NAME.usda (`--usd`)."""
    args = source.args() + ["-o", out] + list(quality_flags)
    if usd:
        args.append("--usd")
    if frames:
        args += ["--frames", frames]
    if resolution > 0:
        args += ["--set", "domain.resolution=%d" % resolution]
    for o in overrides:
        args += ["--set", o]
    if live:
        args += ["--no-previews", "--no-fsync"]  # a preview is replaced by the next one: durability buys nothing
    return args


def render_with_overrides(render, overrides):
    """The recipe's [render] (`recipe --json` reads the recipe without --set) with the bake's
    `render.KEY=VALUE` overrides on top, as vdbake applied them (it has validated them by the
    time the bake succeeded; a value that is no JSON number or string is left to it)."""
    if not render:
        return render
    out = {k: dict(v) for k, v in render.items()}
    for o in overrides:
        key, _, text = o.partition("=")
        name = key[len("render."):] if key.startswith("render.") else None
        if name in out:
            try:
                out[name]["value"] = json.loads(text)
            except ValueError:
                pass
    return out


ERROR_LOCATION = re.compile(r"^(?P<file>.*?):(?P<line>\d+):(?P<col>\d+): ")


def record_error(settings, source, message):
    """Shows `message` in the panel with the recipe line it points at."""
    settings.last_error = message
    settings.last_error_line = ""
    m = ERROR_LOCATION.match(message)
    if m and source is not None:
        text = source.line(int(m.group("line")))
        if text:
            settings.last_error_line = "line %s: %s" % (m.group("line"), text)


class Tracker:
    """Follows one BakeJob's events: progress for the panel, the frames for the import."""

    def __init__(self, job, source, name, started=None, render=None):
        self.job, self.source, self.name = job, source, name
        self.render = render  # the recipe's [render] (recipe --json), for the material
        self.frames = []  # (number, vdb, active voxels)
        self.frame_events = []
        self.usd = None  # the .usda vdbake wrote (its "usd" event)
        self.error = None
        self.progress = 0.0
        self.frame_count = 1
        self.started = started if started is not None else time.monotonic()
        self.finished_at = None
        self.animation = None  # the recipe's, as vdbake resolved it (overrides included)

    def drain(self):
        for e in self.job.events():
            kind = e.get("event")
            if kind == "start":
                self.frame_count = max(1, len(e.get("frames", [])))
                self.animation = e.get("animation")
            elif kind == "progress" and e.get("total"):
                done = len(self.frames) + e["done"] / e["total"]
                self.progress = 100.0 * done / self.frame_count
            elif kind == "frame":
                voxels = sum(g["active_voxels"] for g in e.get("grids", [])) if not e.get("up_to_date") else 0
                self.frames.append((e["frame"], e["vdb"], voxels))
                self.frame_events.append(e)
                self.progress = 100.0 * len(self.frames) / self.frame_count
            elif kind == "usd":
                self.usd = e.get("path")
            elif kind == "error":
                self.error = e.get("message")
        if self.job.done.is_set() and self.finished_at is None:
            self.finished_at = time.monotonic()

    def failed_message(self):
        if self.job.cancelled:
            return "cancelled"
        if self.job.returncode != 0:
            return self.error or self.job.error_message()
        if not self.frames:
            return "vdbake finished without writing a frame"
        return None


def finish(context, tracker):
    """Imports a successful bake; records the error of a failed one (the last good volume stays).
    Returns (object or None, message)."""
    settings = context.scene.vdbake
    tracker.drain()
    message = tracker.failed_message()
    if message:
        if message != "cancelled":
            record_error(settings, tracker.source, message)
        settings.status = "Bake " + ("cancelled" if message == "cancelled" else "failed")
        return None, message
    frames = sorted(tracker.frames)
    # REPEAT only when the whole loop was baked: a loop's frame last + 1 is its frame first.
    anim = tracker.animation
    whole_loop = bool(anim and anim["loop"] and frames[0][0] == anim["first"] and frames[-1][0] == anim["last"])
    ob = importer.import_bake(context, tracker.name, frames, whole_loop, render=tracker.render)
    settings.last_error = ""
    settings.last_error_line = ""
    settings.status = "Baked %s: %d frame%s" % (tracker.name, len(frames), "" if len(frames) == 1 else "s")
    settings.progress = 100.0
    settings.last_output = os.path.dirname(frames[0][1])
    settings.last_usd = os.path.abspath(tracker.usd) if tracker.usd else ""
    settings.last_slices = "\n".join(p for e in tracker.frame_events for p in e.get("previews", []) if p.endswith(".exr"))
    return ob, None


def last_slices(settings):
    """The EXR slices the last bake reported (every frame's), in frame order."""
    return [p for p in settings.last_slices.split("\n") if p]
