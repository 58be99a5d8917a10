"""Settings, preferences and panels (3D Viewport sidebar tab "vdbake", and the volume's
Object Data properties)."""

import os

import bpy

from . import bake, live, ops, params, runner

QUALITY_ITEMS = [
    ("draft", "Draft", "Band limited at twice the voxel spacing: fastest"),
    ("preview", "Preview", "One sample per voxel, every octave"),
    ("final", "Final", "Band limited, 2x2x2 samples per voxel"),
    ("reference", "Reference", "Every octave, 4x4x4 samples, double kernels: slowest"),
]


def _bundled_items(self, context):
    return [(n, n, "Bundled recipe %s.toml" % n) for n in bake.bundled_recipes()] or [("", "(none)", "")]


class VDBAKE_Preferences(bpy.types.AddonPreferences):
    bl_idname = __package__

    executable: bpy.props.StringProperty(
        name="vdbake executable", subtype="FILE_PATH",
        description="Path of the vdbake program; empty: $VDBAKE, then PATH, then the repository's build/vdbake",
        update=lambda self, context: runner.close_standbys())  # a live preview's standby runs the old one

    def draw(self, context):
        self.layout.prop(self, "executable")
        draw_executable_status(self.layout)


def draw_executable_status(layout):
    prefs = bpy.context.preferences.addons[__package__].preferences
    exe = runner.find_executable(prefs.executable)
    try:
        layout.label(text="%s (%s)" % (runner.check_executable(exe), exe), icon="CHECKMARK")
        return True
    except runner.VdbakeError as e:
        layout.label(text=str(e), icon="ERROR")
        return False


class VDBAKE_PG_settings(bpy.types.PropertyGroup):
    source: bpy.props.EnumProperty(name="Recipe", items=[
        ("BUNDLED", "Bundled", "A recipe shipped with the add-on"),
        ("FILE", "File", "A .toml file"),
        ("TEXT", "Text", "A Text datablock: the recipe travels inside the .blend")], default="BUNDLED")
    bundled: bpy.props.EnumProperty(name="Bundled recipe", items=_bundled_items)
    recipe_file: bpy.props.StringProperty(name="Recipe file", subtype="FILE_PATH")
    text: bpy.props.PointerProperty(name="Text", type=bpy.types.Text)
    quality: bpy.props.EnumProperty(name="Quality", items=QUALITY_ITEMS, default="preview")
    resolution: bpy.props.IntProperty(name="Resolution", default=0, min=0, soft_max=1024,
                                      description="Voxels along the longest side; 0: the recipe's voxel size")
    frames: bpy.props.StringProperty(name="Frames", description="12 or 10-20; empty: every frame of the recipe")
    output_dir: bpy.props.StringProperty(name="Output", subtype="DIR_PATH",
                                         description="Bakes go to OUTPUT/NAME/; empty: //vdbake/ (a temporary folder for an unsaved .blend)")
    live_preview: bpy.props.BoolProperty(name="Live Preview", description="Re-bake a draft on every parameter edit",
                                         update=lambda self, context: live.on_toggle(self, context))
    live_resolution: bpy.props.IntProperty(name="Live Resolution", default=bake.LIVE_RESOLUTION_CAP, min=8, max=512,
                                           description="Largest resolution of a live preview bake")
    overrides: bpy.props.CollectionProperty(type=ops.VDBAKE_PG_override)
    progress: bpy.props.FloatProperty(name="Progress", subtype="PERCENTAGE", min=0, max=100, precision=0)
    status: bpy.props.StringProperty()
    last_error: bpy.props.StringProperty()
    last_error_line: bpy.props.StringProperty()
    last_output: bpy.props.StringProperty()
    last_slices: bpy.props.StringProperty()  # the last bake's EXR slices, one path a line
    loaded_recipe: bpy.props.StringProperty()


def draw_panel(layout, context):
    s = context.scene.vdbake
    if not draw_executable_status(layout):
        return
    col = layout.column()
    col.prop(s, "source", expand=True)
    if s.source == "BUNDLED":
        col.prop(s, "bundled", text="")
    elif s.source == "FILE":
        col.prop(s, "recipe_file", text="")
    else:
        col.prop(s, "text", text="")
    col.prop(s, "quality")
    col.prop(s, "resolution")
    col.prop(s, "frames")
    col.prop(s, "output_dir")
    if not s.output_dir and not bpy.data.filepath:
        col.label(text="Unsaved .blend: bakes go to a temporary folder", icon="INFO")
    row = layout.row(align=True)
    if ops.RUNNING:
        row.prop(s, "progress", text="Baking", slider=True)
        row.operator("vdbake.cancel", icon="CANCEL")
    else:
        row.operator("vdbake.bake", icon="RENDER_STILL")
    layout.operator("vdbake.import_parts", text="Import Farm Parts...", icon="OUTLINER_COLLECTION")
    if s.status:
        layout.label(text=s.status)
    if s.last_error:
        box = layout.box()
        box.alert = True
        for i in range(0, len(s.last_error), 60):
            box.label(text=s.last_error[i:i + 60], icon="ERROR" if i == 0 else "BLANK1")
        if s.last_error_line:
            box.label(text=s.last_error_line, icon="TEXT")
    layout.separator()
    row = layout.row()
    row.prop(s, "live_preview", toggle=True, icon="PLAY")
    row.prop(s, "live_resolution", text="Max")
    draw_params(layout, context)
    slices = bake.last_slices(s)
    if slices:
        box = layout.box()
        row = box.row()
        row.label(text="Slices (Blender images)")
        row.operator("vdbake.open_slices", text="Open All", icon="IMAGE_DATA").filepath = ""
        for path in slices[:6]:
            box.operator("vdbake.open_slices", text=os.path.basename(path), icon="IMAGE_DATA").filepath = path
        if len(slices) > 6:
            box.label(text="... and %d more" % (len(slices) - 6))


def draw_params(layout, context):
    s = context.scene.vdbake
    row = layout.row(align=True)
    row.operator("vdbake.load_params", icon="FILE_REFRESH")
    row.operator("vdbake.clear_overrides", text="", icon="LOOP_BACK")
    row.operator("vdbake.apply_overrides", icon="FILE_TICK")
    if not params.PARAMS or not hasattr(context.scene, "vdbake_params"):
        return
    p = context.scene.vdbake_params
    edited = {o.name.split("=", 1)[0] for o in s.overrides}
    group = None
    col = layout.column(align=True)
    for ident, entry in params.PARAMS:
        g = entry.get("group", "recipe")
        if g != group:
            group = g
            col.label(text=g)
        row = col.row(align=True)
        row.prop(p, ident, text=entry.get("label", entry["key"]).split(".")[-1])
        if entry["key"] in edited:
            row.label(text="", icon="MODIFIER_ON")


class VDBAKE_PT_view3d(bpy.types.Panel):
    bl_label = "vdbake"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "vdbake"

    def draw(self, context):
        draw_panel(self.layout, context)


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
        draw_panel(self.layout, context)


CLASSES = (VDBAKE_Preferences, VDBAKE_PG_settings, VDBAKE_PT_view3d, VDBAKE_PT_volume_data)
