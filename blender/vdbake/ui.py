"""Settings, preferences and panels. The same panel tree shows in two places: the 3D Viewport
sidebar (tab "vdbake") and a Volume's Object Data properties. Each is one main panel (recipe,
Bake, status) with sub-panels (Bake Settings, Live Preview, Parameters, Slices), laid out with
Blender's property split so labels keep their own column and are not cut short at the default
window size (docs/blender_panel.png). A new setting goes into `draw_bake_settings` (or a
sub-panel of its own: add a draw function to SUBPANELS)."""

import os

import bpy

from . import bake, bake_options, compat, live, ops, params, runner

_quality_items = []  # Blender keeps no reference to dynamic enum items: this list does


def _quality_enum(self, context):
    """The Quality menu from `vdbake list --json` (bake_options.quality_entries)."""
    try:
        entries, _ = bake_options.quality_entries(bake.executable())
    except (runner.VdbakeError, KeyError, ValueError):
        entries = [(bake_options.RECIPE, "Recipe", "The recipe's own [quality] table (no --quality passed)", 0)]
    _quality_items[:] = entries
    return _quality_items


def _bundled_items(self, context):
    return [(n, n, "Bundled recipe %s.toml" % n) for n in bake.bundled_recipes()] or [("", "(none)", "")]


class VDBAKE_Preferences(bpy.types.AddonPreferences):
    bl_idname = compat.ADDON

    executable: bpy.props.StringProperty(
        name="vdbake executable", subtype="FILE_PATH",
        description="Path of the vdbake program; empty: $VDBAKE, then PATH, then the repository's build/vdbake",
        update=lambda self, context: runner.close_standbys())  # a live preview's standby runs the old one

    def draw(self, context):
        self.layout.prop(self, "executable")
        draw_executable_status(self.layout, always=True)


def draw_executable_status(layout, always=False):
    """Says what is wrong with the executable (or, with `always`, which one runs); True when usable."""
    exe = runner.find_executable(compat.preferences().executable)
    try:
        version = runner.check_executable(exe)
    except runner.VdbakeError as e:
        box = layout.box()
        box.alert = True
        draw_wrapped(box, str(e), bpy.context, icon="ERROR")
        return False
    if always:
        layout.label(text="%s (%s)" % (version, exe), icon="CHECKMARK")
    return True


def _tokens(text, per_line):
    """(piece, glue) of `text`: words glued by a space; a word longer than a line (a path) cut
    after its separators, its pieces glued by nothing."""
    for word in text.split():
        glue = " "
        while len(word) > per_line:
            cut = max(word.rfind("/", 0, per_line), word.rfind("\\", 0, per_line))
            if cut <= 0:
                break
            yield word[:cut + 1], glue
            word, glue = word[cut + 1:], ""
        yield word, glue


def draw_wrapped(layout, text, context, icon="NONE"):
    """`text` in lines that fit the region (Blender cuts a long label short)."""
    width = context.region.width if context.region else 300
    scale = context.preferences.system.ui_scale or 1.0  # 0 in background mode (no window)
    per_line = max(16, int(width / (7 * scale)) - 4)
    line, lines = "", []
    for piece, glue in _tokens(text, per_line):
        if line and len(line) + len(glue) + len(piece) > per_line:
            lines.append(line)
            line = piece
        else:
            line = (line + glue + piece) if line else piece
    lines.append(line)
    for i, l in enumerate(lines):
        layout.label(text=l, icon=icon if i == 0 else "BLANK1")


class VDBAKE_PG_settings(bpy.types.PropertyGroup):
    source: bpy.props.EnumProperty(name="Recipe", items=[
        ("BUNDLED", "Bundled", "A recipe shipped with the add-on"),
        ("FILE", "File", "A .toml file"),
        ("TEXT", "Text", "A Text datablock: the recipe travels inside the .blend")], default="BUNDLED")
    bundled: bpy.props.EnumProperty(name="Bundled recipe", items=_bundled_items)
    recipe_file: bpy.props.StringProperty(name="Recipe file", subtype="FILE_PATH")
    text: bpy.props.PointerProperty(name="Text", type=bpy.types.Text)
    # Dynamic items store their number: 2 is `preview`, vdbake's default (bake_options.py).
    quality: bpy.props.EnumProperty(name="Quality", items=_quality_enum, default=2,
                                    description="How the bake samples: the recipe's own [quality], a preset, or a target error")
    target_error: bpy.props.StringProperty(name="Target Error", default="0.01",
                                           description="--target-error: the largest error allowed, E or grid=E,... "
                                                       "(vdbake picks supersampling and band limit)")
    resolution: bpy.props.IntProperty(name="Resolution", default=0, min=0, soft_max=1024,
                                      description="Voxels along the longest side; 0: the recipe's voxel size")
    frames: bpy.props.StringProperty(name="Frames", description="12 or 10-20; empty: every frame of the recipe")
    output_dir: bpy.props.StringProperty(name="Output", subtype="DIR_PATH",
                                         description="Bakes go to OUTPUT/NAME/; empty: //vdbake/ (a temporary folder for an unsaved .blend)")
    write_usd: bpy.props.BoolProperty(name="Also write USD",
                                      description="Write NAME.usda beside the bake (vdbake bake --usd): a USD Volume prim "
                                                  "with one OpenVDBAsset per grid, time-sampled for a sequence (docs/outputs.md)")
    live_preview: bpy.props.BoolProperty(name="Live Preview", description="Re-bake a draft on every parameter edit",
                                         update=lambda self, context: live.on_toggle(self, context))
    live_resolution: bpy.props.IntProperty(name="Max Resolution", default=bake.LIVE_RESOLUTION_CAP, min=8, max=512,
                                           description="Largest resolution of a live preview bake")
    overrides: bpy.props.CollectionProperty(type=ops.VDBAKE_PG_override)
    progress: bpy.props.FloatProperty(name="Progress", subtype="PERCENTAGE", min=0, max=100, precision=0)
    status: bpy.props.StringProperty()
    last_error: bpy.props.StringProperty()
    last_error_line: bpy.props.StringProperty()
    last_output: bpy.props.StringProperty()
    last_slices: bpy.props.StringProperty()  # the last bake's EXR slices, one path a line
    last_usd: bpy.props.StringProperty()  # the .usda the last bake wrote, or ""
    loaded_recipe: bpy.props.StringProperty()


def _split(layout):
    col = layout.column()
    col.use_property_split = True
    col.use_property_decorate = False
    return col


def draw_main(layout, context):
    s = context.scene.vdbake
    if not draw_executable_status(layout):
        return
    layout.row().prop(s, "source", expand=True)
    if s.source == "BUNDLED":
        layout.prop(s, "bundled", text="")
    elif s.source == "FILE":
        layout.prop(s, "recipe_file", text="")
    else:
        layout.prop(s, "text", text="")
    row = layout.row(align=True)
    row.scale_y = 1.3
    if ops.RUNNING:
        compat.draw_progress(row, s, "progress", s.progress, "Baking")
        row.operator("vdbake.cancel", text="", icon="CANCEL")
    else:
        row.operator("vdbake.bake", icon="RENDER_STILL")
    layout.operator("vdbake.import_parts", text="Import Farm Parts...", icon="OUTLINER_COLLECTION")
    if not s.output_dir and not bpy.data.filepath:
        draw_wrapped(layout, "Unsaved .blend: bakes go to a temporary folder", context, icon="INFO")
    if s.status:
        draw_wrapped(layout, s.status, context, icon="INFO")
    if s.last_usd:
        draw_wrapped(layout, "USD: " + s.last_usd, context, icon="FILE")
    if s.last_error:
        box = layout.box()
        box.alert = True
        draw_wrapped(box, s.last_error, context, icon="ERROR")
        if s.last_error_line:
            draw_wrapped(box, s.last_error_line, context, icon="TEXT")


def draw_bake_settings(layout, context):
    s = context.scene.vdbake
    col = _split(layout)
    col.prop(s, "quality")
    if s.quality == bake_options.TARGET_ERROR:
        col.prop(s, "target_error", text="Error")
    col.prop(s, "resolution")
    col.prop(s, "frames")
    col.prop(s, "output_dir")
    # The checkbox's label sits in the narrow value column: "Also write" goes in the label column.
    col.row(heading="Also Write").prop(s, "write_usd", text="USD")


def draw_live_header(layout, context):
    layout.prop(context.scene.vdbake, "live_preview", text="")


def draw_live(layout, context):
    s = context.scene.vdbake
    col = _split(layout)
    col.active = s.live_preview
    col.prop(s, "live_resolution")


def draw_params(layout, context):
    s = context.scene.vdbake
    row = layout.row(align=True)
    row.operator("vdbake.load_params", text="Load", icon="FILE_REFRESH")
    row.operator("vdbake.clear_overrides", text="Reset", icon="LOOP_BACK")
    row.operator("vdbake.apply_overrides", text="Apply", icon="FILE_TICK")
    if not params.PARAMS or not hasattr(context.scene, "vdbake_params"):
        return
    p = context.scene.vdbake_params
    edited = {o.name.split("=", 1)[0] for o in s.overrides}
    group, col = None, None
    for ident, entry in params.PARAMS:
        g = entry.get("group", "recipe")
        if g != group:
            group = g
            box = layout.box()
            box.label(text=g)
            col = _split(box)
        row = col.row(align=True)
        row.prop(p, ident, text=entry.get("label", entry["key"]).split(".")[-1])
        row.label(text="", icon="MODIFIER_ON" if entry["key"] in edited else "BLANK1")


def draw_slices(layout, context):
    slices = bake.last_slices(context.scene.vdbake)
    layout.operator("vdbake.open_slices", text="Open All", icon="IMAGE_DATA").filepath = ""
    col = layout.column(align=True)
    for path in slices[:6]:
        col.operator("vdbake.open_slices", text=os.path.basename(path), icon="IMAGE_DATA").filepath = path
    if len(slices) > 6:
        col.label(text="... and %d more" % (len(slices) - 6))


def _has_slices(context):
    return bool(bake.last_slices(context.scene.vdbake))


# (id suffix, label, draw, header draw or None, poll or None, closed by default)
SUBPANELS = [
    ("settings", "Bake Settings", draw_bake_settings, None, None, False),
    ("live", "Live Preview", draw_live, draw_live_header, None, True),
    ("params", "Parameters", draw_params, None, None, False),
    ("slices", "Slices", draw_slices, None, _has_slices, True),
]


class VDBAKE_PT_view3d(bpy.types.Panel):
    bl_label = "vdbake"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "vdbake"

    def draw(self, context):
        draw_main(self.layout, context)


class VDBAKE_PT_volume_data(bpy.types.Panel):
    bl_label = "vdbake"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "data"
    bl_order = -1  # above the built-in Volume panels: bake settings are what a vdbake volume is about

    @classmethod
    def poll(cls, context):
        return context.object is not None and context.object.type == "VOLUME"

    def draw(self, context):
        draw_main(self.layout, context)


def _subpanel(parent, suffix, label, draw, draw_header, poll, closed):
    def usable(context):
        return parent.poll(context) if hasattr(parent, "poll") else True

    body = {
        "bl_label": label,
        "bl_space_type": parent.bl_space_type,
        "bl_region_type": parent.bl_region_type,
        "bl_parent_id": parent.__name__,
        "bl_options": {"DEFAULT_CLOSED"} if closed else set(),
        "poll": classmethod(lambda cls, context: usable(context) and (poll is None or poll(context))),
        "draw": lambda self, context: draw(self.layout, context),
    }
    for attr in ("bl_category", "bl_context"):
        if hasattr(parent, attr):
            body[attr] = getattr(parent, attr)
    if draw_header is not None:
        body["draw_header"] = lambda self, context: draw_header(self.layout, context)
    return type("%s_%s" % (parent.__name__, suffix), (bpy.types.Panel,), body)


SUBPANEL_CLASSES = tuple(_subpanel(parent, *spec) for parent in (VDBAKE_PT_view3d, VDBAKE_PT_volume_data)
                         for spec in SUBPANELS)

CLASSES = (VDBAKE_Preferences, VDBAKE_PG_settings, VDBAKE_PT_view3d, VDBAKE_PT_volume_data) + SUBPANEL_CLASSES
