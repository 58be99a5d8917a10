"""Blender (as the bpy module, 4.2 or newer) imports a .usda vdbake wrote and finds the volume.

usage: python blender_usd_import.py LAYER SPEC_JSON
SPEC: {"grids": [NAME...], "files": {FRAME: PATH}} (a still: {"none": PATH})
Imports LAYER with Blender's USD importer into an empty scene, then checks: one Volume object,
and at each frame the file Blender loads is that frame's .vdb and holds every grid.
"""
import json
import os
import sys

import bpy


def fail(msg):
    sys.stderr.write("blender_usd_import: %s\n" % msg)
    sys.exit(1)


layer, spec = sys.argv[1], json.loads(sys.argv[2])
bpy.ops.wm.read_factory_settings(use_empty=True)
if "FINISHED" not in bpy.ops.wm.usd_import(filepath=layer):
    fail("usd_import did not finish")
volumes = [o for o in bpy.data.objects if o.type == "VOLUME"]
if len(volumes) != 1:
    fail("%d volume objects after the import (objects: %s)" % (len(volumes), [(o.name, o.type) for o in bpy.data.objects]))
volume = volumes[0].data
still = list(spec["files"]) == ["none"]
frames = [None] if still else sorted(int(f) for f in spec["files"])
if not still and not volume.is_sequence:
    fail("the volume is not a sequence")
for frame in frames:
    if frame is not None:
        bpy.context.scene.frame_set(frame)
    grids = volume.grids
    if not grids.load():
        fail("frame %s: Blender cannot load %s: %s" % (frame, grids.frame_filepath, grids.error_message))
    expected = spec["files"]["none" if frame is None else str(frame)]
    got = bpy.path.abspath(grids.frame_filepath)
    if os.path.realpath(got) != os.path.realpath(expected):
        fail("frame %s: Blender loads %s, expected %s" % (frame, got, expected))
    names = sorted(g.name for g in grids)
    if names != sorted(spec["grids"]):
        fail("frame %s: grids %s, expected %s" % (frame, names, sorted(spec["grids"])))
# Blender's importer also makes an Empty per OpenVDBAsset prim (a UsdVol field is Xformable),
# named after the prim and parented to the volume; the flame's field `flame` takes that name
# first, so its Volume object is `flame.001` (docs/blender.md, "USD").
empties = sorted(o.name for o in bpy.data.objects if o.type == "EMPTY")
print("blender_usd_import: Blender %s imported %s: volume %s, grids %s, %s; empties %s" % (
    bpy.app.version_string, os.path.basename(layer), volumes[0].name, ", ".join(sorted(spec["grids"])),
    "still" if still else "frames %d-%d" % (frames[0], frames[-1]), ", ".join(empties) or "none"))
