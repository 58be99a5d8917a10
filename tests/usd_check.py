"""Opens a .usda vdbake wrote with Pixar's usd-core and checks it against what the test expects.

usage: usd_check.py LAYER SPEC_JSON
SPEC: {"prim": NAME, "fields": {GRID: [fieldDataType, vectorDataRoleHint or null]},
       "files": {FRAME: PATH} (a still: {"none": PATH}), "loop": bool or null,
       "extent": [[x0, y0, z0], [x1, y1, z1]], "metersPerUnit": M, "upAxis": "Y"|"Z", "fps": F,
       "unbaked": true when the files need not exist yet (a farm's layer)}
Exit 0 when every check holds, else 1 with the first difference on stderr.
"""
import json
import os
import sys

from pxr import Sdf, Usd, UsdGeom, UsdVol


def fail(msg):
    sys.stderr.write("usd_check: %s\n" % msg)
    sys.exit(1)


def main():
    layer_path, spec = sys.argv[1], json.loads(sys.argv[2])
    # The text must parse as a layer on its own (Sdf), then compose as a stage (Usd).
    if Sdf.Layer.FindOrOpen(layer_path) is None:
        fail("Sdf cannot open %s" % layer_path)
    stage = Usd.Stage.Open(layer_path)
    if stage is None:
        fail("cannot open %s" % layer_path)
    default = stage.GetDefaultPrim()
    if not default or default.GetName() != spec["prim"]:
        fail("default prim %r, expected %r" % (default.GetName() if default else None, spec["prim"]))
    volume = UsdVol.Volume(default)
    if not volume or default.GetTypeName() != "Volume":
        fail("%s is a %s, not a Volume" % (default.GetPath(), default.GetTypeName()))
    if abs(UsdGeom.GetStageMetersPerUnit(stage) - spec["metersPerUnit"]) > 1e-12:
        fail("metersPerUnit %r" % UsdGeom.GetStageMetersPerUnit(stage))
    if UsdGeom.GetStageUpAxis(stage) != spec["upAxis"]:
        fail("upAxis %r" % UsdGeom.GetStageUpAxis(stage))
    for key in ("metersPerUnit", "upAxis"):
        if not stage.HasAuthoredMetadata(key):
            fail("%s is not stated in the layer" % key)

    fields = volume.GetFieldPaths()
    names = {}
    for rel_name, path in fields.items():
        asset = UsdVol.OpenVDBAsset(stage.GetPrimAtPath(path))
        if not asset:
            fail("field %s -> %s is not an OpenVDBAsset" % (rel_name, path))
        names[asset.GetFieldNameAttr().Get()] = asset
    if sorted(names) != sorted(spec["fields"]):
        fail("fields %s, expected %s" % (sorted(names), sorted(spec["fields"])))

    still = list(spec["files"]) == ["none"]
    frames = [] if still else sorted(int(f) for f in spec["files"])
    for grid, (data_type, role) in spec["fields"].items():
        asset = names[grid]
        if asset.GetFieldDataTypeAttr().Get() != data_type:
            fail("%s fieldDataType %r, expected %r" % (grid, asset.GetFieldDataTypeAttr().Get(), data_type))
        hint = asset.GetVectorDataRoleHintAttr()
        got_role = hint.Get() if hint.HasAuthoredValue() else None
        if got_role != role:
            fail("%s vectorDataRoleHint %r, expected %r" % (grid, got_role, role))
        attr = asset.GetFilePathAttr()
        samples = attr.GetTimeSamples()
        if still:
            if samples:
                fail("%s: a still has time samples %s" % (grid, samples))
            checks = [(Usd.TimeCode.Default(), spec["files"]["none"])]
        else:
            if [int(s) for s in samples] != frames or any(s != int(s) for s in samples):
                fail("%s: time samples %s, expected frames %s" % (grid, samples, frames))
            checks = [(Usd.TimeCode(f), spec["files"][str(f)]) for f in frames]
        for time, expected in checks:
            value = attr.Get(time)
            if value.path.startswith("/"):
                fail("%s: absolute path %s (paths are relative to the layer)" % (grid, value.path))
            if spec.get("unbaked"):  # a farm's layer, before the frames exist: the anchored path
                got = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(layer_path)), value.path))
                if got != os.path.normpath(expected):
                    fail("%s at %s: %r names %r, expected %r" % (grid, time, value.path, got, expected))
            elif os.path.realpath(value.resolvedPath) != os.path.realpath(expected):
                fail("%s at %s: %r resolves to %r, expected %r" % (grid, time, value.path, value.resolvedPath, expected))

    extent = volume.GetExtentAttr().Get()
    if extent is None or len(extent) != 2:
        fail("no extent")
    for i in range(2):
        for a in range(3):
            if abs(extent[i][a] - spec["extent"][i][a]) > 1e-5 * max(1.0, abs(spec["extent"][i][a])):
                fail("extent %s, expected %s" % (extent, spec["extent"]))

    custom = stage.GetRootLayer().customLayerData.get("vdbake", {})
    if spec.get("loop") is not None and custom.get("loop") != spec["loop"]:
        fail("loop %r, expected %r (customLayerData %r)" % (custom.get("loop"), spec["loop"], custom))
    if not still:
        if stage.GetStartTimeCode() != frames[0] or stage.GetEndTimeCode() != frames[-1]:
            fail("time codes %s-%s" % (stage.GetStartTimeCode(), stage.GetEndTimeCode()))
        if abs(stage.GetTimeCodesPerSecond() - spec["fps"]) > 1e-12:
            fail("timeCodesPerSecond %s" % stage.GetTimeCodesPerSecond())
    print("usd_check: %s ok: Volume %s, %d fields, %s" % (layer_path, spec["prim"], len(names),
                                                         "still" if still else "frames %d-%d" % (frames[0], frames[-1])))


main()
