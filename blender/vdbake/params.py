"""The recipe's own parameters as Blender properties. `vdbake recipe --json` is the single
source (values, types, locations; field parameters carry their declaration from the registry,
the one `vdbake list --json` prints): the add-on builds a PropertyGroup class from it, typed
and soft-ranged, and registers it as Scene.vdbake_params. Editing one writes an override
(`key=value`, one item of Scene.vdbake.overrides); nothing here parses TOML."""

import json
import math

import bpy

# (identifier, entry) of the registered class, in panel order; entry is the JSON object.
PARAMS = []
_registered = None
_on_change = []  # callbacks (context, key) run after an edit became an override


def toml_value(entry, value):
    """The override text of a property value, as TOML."""
    t = entry["type"]
    if t == "bool":
        return "true" if value else "false"
    if t == "int":
        return str(int(value))
    if t == "float":
        return repr(float(value))
    if t == "vec3":
        return "[" + ", ".join(repr(float(v)) for v in value) + "]"
    return json.dumps(str(value))  # a JSON string is a valid TOML basic string


def set_override(overrides, key, text):
    for item in overrides:
        if item.name.split("=", 1)[0] == key:
            item.name = key + "=" + text
            return
    overrides.add().name = key + "=" + text


def _update(ident):
    def update(self, context):
        entry = dict(PARAMS)[ident]
        set_override(context.scene.vdbake.overrides, entry["key"], toml_value(entry, getattr(self, ident)))
        for cb in _on_change:
            cb(context, entry["key"])
    return update


def _finite(x, fallback):
    return x if isinstance(x, (int, float)) and math.isfinite(x) else fallback


def _property(ident, entry):
    t = entry["type"]
    value = entry["value"]
    name = entry.get("label", entry["key"])
    desc = entry.get("doc", "") + ("  (recipe %s)" % entry["location"] if entry.get("location") else "  (default)")
    common = dict(name=name, description=desc, update=_update(ident))
    if t in ("float", "int", "vec3"):
        lo, hi = _finite(entry.get("min"), -1e30), _finite(entry.get("max"), 1e30)
        slo, shi = _finite(entry.get("soft_min"), lo), _finite(entry.get("soft_max"), hi)
        if t == "int":
            lim = 2**31 - 1
            return bpy.props.IntProperty(default=int(value), min=int(max(lo, -lim)), max=int(min(hi, lim)),
                                         soft_min=int(max(slo, -lim)), soft_max=int(min(shi, lim)), **common)
        if t == "vec3":
            return bpy.props.FloatVectorProperty(size=3, default=tuple(float(v) for v in value), min=lo, max=hi,
                                                 soft_min=slo, soft_max=shi, precision=4, **common)
        return bpy.props.FloatProperty(default=float(value), min=lo, max=hi, soft_min=slo, soft_max=shi,
                                       precision=4, **common)
    if t == "bool":
        return bpy.props.BoolProperty(default=bool(value), **common)
    if t == "choice":
        items = [(c, c, "") for c in entry["choices"]]
        return bpy.props.EnumProperty(items=items, default=value, **common)
    return bpy.props.StringProperty(default=str(value), **common)


def editable_entries(recipe):
    """Every value of the resolved recipe a user may edit, labelled for the panel: the seed,
    field parameters, grid thresholds, the look ([render]). Ramps stay in the recipe text (no property type fits)."""
    out = []
    seed = dict(recipe["seed"], label="seed", doc="Recipe seed")
    out.append(seed)
    for f in recipe["fields"]:
        for p in f["params"]:
            if p["type"] in ("float", "int", "vec3", "bool", "choice", "string"):
                out.append(dict(p, label="%s.%s" % (f["name"], p["name"]), group=f["name"] + " (" + f["type"] + ")"))
    for g in recipe["grids"]:
        th = g.get("threshold")
        if th:
            out.append(dict(th, label="%s threshold" % g["name"], group="grids", doc="Voxels below are inactive"))
    for name, entry in recipe.get("render", {}).items():  # the look: the material's values
        out.append(dict(entry, label="render." + name, group="look ([render])"))
    return out


def register_recipe(recipe):
    """Builds and registers the property class for `recipe` (a dict from `recipe --json`)."""
    global _registered
    unregister_recipe()
    PARAMS.clear()
    annotations = {}
    for i, entry in enumerate(editable_entries(recipe)):
        ident = "p%03d" % i
        PARAMS.append((ident, entry))
        annotations[ident] = _property(ident, entry)
    cls = type("VDBAKE_PG_recipe_params", (bpy.types.PropertyGroup,), {"__annotations__": annotations})
    bpy.utils.register_class(cls)
    bpy.types.Scene.vdbake_params = bpy.props.PointerProperty(type=cls)
    _registered = cls


def unregister_recipe():
    global _registered
    if _registered is not None:
        del bpy.types.Scene.vdbake_params
        bpy.utils.unregister_class(_registered)
        _registered = None


def apply_overrides_to_properties(scene):
    """After loading: properties show the overrides already in the list (without re-firing)."""
    if _registered is None:
        return
    by_key = {item.name.split("=", 1)[0]: item.name.split("=", 1)[1] for item in scene.vdbake.overrides if "=" in item.name}
    params = scene.vdbake_params
    for ident, entry in PARAMS:
        if entry["key"] in by_key:
            try:
                value = json.loads(by_key[entry["key"]])
                params[ident] = value  # ID-property write: no update callback
            except (ValueError, TypeError):
                pass
