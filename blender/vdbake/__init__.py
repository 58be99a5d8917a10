"""vdbake for Blender: bake procedural volumes from a panel or a script, import them with
their material, and re-bake live while a parameter moves. docs/blender.md."""

bl_info = {
    "name": "vdbake",
    "author": "vdbake",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "3D Viewport > Sidebar > vdbake; Volume > Object Data",
    "description": "Bake procedural solid textures into OpenVDB volumes with vdbake",
    "category": "Import-Export",
}

import bpy

from . import fresh_path, live, ops, params, ui


def register():
    for cls in ops.CLASSES + ui.CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.Scene.vdbake = bpy.props.PointerProperty(type=ui.VDBAKE_PG_settings)
    bpy.app.handlers.load_post.append(ops.on_load_post)
    live.register()
    fresh_path.register()


def unregister():
    fresh_path.unregister()
    live.unregister()
    if ops.on_load_post in bpy.app.handlers.load_post:
        bpy.app.handlers.load_post.remove(ops.on_load_post)
    ops.abandon_running()
    params.unregister_recipe()
    del bpy.types.Scene.vdbake
    for cls in reversed(ops.CLASSES + ui.CLASSES):
        bpy.utils.unregister_class(cls)
