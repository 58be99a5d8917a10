"""Every difference between the Blenders the add-on runs in (Debian's 3.4, 4.2 LTS, 4.5 LTS,
5.0; docs/blender.md) is handled here, so the rest of the add-on reads the same everywhere.

- Module name: a legacy add-on is `vdbake`, an extension (4.2+) `bl_ext.<repository>.vdbake`;
  preferences are keyed by `ADDON` (this package's name), never by a literal.
- Where the add-on may write: bakes go where the user says, beside the .blend, or (an unsaved
  .blend) into a temporary folder; never into the add-on's own folder, which an extension
  update replaces (tests/blender_addon.py checks the installed folder is left as installed).
- Volume grids: `Volume.grids` with load()/unload(), frame_filepath, error_message and
  active_index in every version (checked by tests/blender_addon.py in each).
- Principled Volume sockets: looked up by identifier first, then by name, so a renamed label
  (4.x renamed several Principled BSDF labels) cannot break the material.
- Material.use_nodes: 5.0 deprecates it (materials always use nodes); set it only before.
- `bgl` (removed in 5.0) and EEVEE's engine name (BLENDER_EEVEE_NEXT in 4.2-4.5,
  BLENDER_EEVEE before and in 5.0): the add-on draws nothing itself and sets no engine, so it
  needs neither; `eevee_engine()` is here for the scripts and tests that do.
- Progress: `layout.progress()` exists from 4.0; 3.4 shows a PERCENTAGE slider.
"""

import bpy

ADDON = __package__  # "vdbake" or "bl_ext.user_default.vdbake"
VERSION = bpy.app.version


def is_extension():
    return ADDON.startswith("bl_ext.")


def preferences(context=None):
    return (context or bpy.context).preferences.addons[ADDON].preferences


def set_use_nodes(idblock):
    if VERSION < (5, 0, 0):
        idblock.use_nodes = True


def socket(node, name):
    """The input socket `name` of `node`, by identifier (stable) or by its label."""
    for s in node.inputs:
        if s.identifier == name:
            return s
    return node.inputs[name]


def grids_load(volume):
    """Loads the grids of an evaluated Volume; returns (ok, frame file, error message)."""
    ok = volume.grids.load()
    return ok, volume.grids.frame_filepath, volume.grids.error_message


def draw_progress(layout, owner, prop, percent, text):
    if VERSION >= (4, 0, 0):
        layout.progress(factor=percent / 100.0, type="BAR", text="%s %.0f%%" % (text, percent))
    else:
        layout.prop(owner, prop, text=text, slider=True)


def eevee_engine():
    return "BLENDER_EEVEE_NEXT" if (4, 2, 0) <= VERSION < (5, 0, 0) else "BLENDER_EEVEE"
