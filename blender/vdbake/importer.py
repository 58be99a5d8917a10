"""Bringing a bake into the scene: one Volume object per recipe, reused on every re-bake (its
material, transform and the user's edits stay) and pointed at the bake through a path Blender
has not read before (fresh_path: Blender 4.5+ caches files by path), sequences mapped so scene
frame N shows file N, and a Principled Volume material wired to the grids the bake wrote."""

import os
import re

import bpy

from . import compat, fresh_path

# Above this many active voxels the viewport draws the volume's bounding box only: drawing a
# heavy volume makes every viewport redraw slow, and the render still shows all of it.
BOUNDS_DISPLAY_VOXELS = 32_000_000

# The look when the recipe's [render] is not known (a farm part set imported from its files):
# the defaults of src/recipe/render_look.cpp by the grids alone (masks are not visible here).
FALLBACK_LOOKS = {
    "solid": dict(density=300.0, albedo=0.8, anisotropy=0.0, emission=0.0, kelvin=2500.0),
    "gas": dict(density=10.0, albedo=0.9, anisotropy=0.0, emission=0.0, kelvin=2500.0),
    "fire": dict(density=1.0, albedo=0.3, anisotropy=0.0, emission=20.0, kelvin=2500.0),
}


def look_values(render, grids):
    """{look, density, albedo, anisotropy, emission, kelvin} from `recipe --json`'s render
    table, or by the grids when there is none."""
    if render:
        return {k: v["value"] for k, v in render.items()}
    look = "fire" if "flame" in grids or "temperature" in grids else "solid" if "color" in grids else "gas"
    return dict(FALLBACK_LOOKS[look], look=look)


def _path_for_blender(path):
    """Relative to the .blend (//...) when it is saved, else absolute."""
    path = os.path.abspath(path)
    if bpy.data.filepath:
        try:
            return bpy.path.relpath(path)
        except ValueError:  # another drive (Windows)
            pass
    return path


def find_object(name):
    for ob in bpy.data.objects:
        if ob.type == "VOLUME" and ob.get("vdbake_recipe") == name:
            return ob
    return None


def import_bake(context, name, frames, loop, select=True, render=None):
    """frames: [(frame_number, vdb_path, active_voxels)] in frame order, from the bake's
    events; an unanimated recipe has one entry with frame number 0. `loop`: the frames are a
    whole looping recipe (REPEAT). `select`: make the object the active, only selected one
    (a live preview leaves the user's selection alone). `render`: the recipe's [render] table
    from `vdbake recipe --json`, which the material is built from. Returns the object."""
    ob = find_object(name)
    if ob is None:
        vol = bpy.data.volumes.new(name)
        ob = bpy.data.objects.new(name, vol)
        ob["vdbake_recipe"] = name
        context.scene.collection.objects.link(ob)
    vol = ob.data
    first_number, first_path, _ = frames[0]
    animated = len(frames) > 1 or first_number != 0
    # The grids are read from the first file as a single volume: at a scene frame outside the
    # sequence Blender would load none. The frame mapping comes after.
    vol.is_sequence = False
    vol.filepath = _path_for_blender(fresh_path.fresh_paths([f[1] for f in frames])[first_path])
    heavy = max(f[2] for f in frames) > BOUNDS_DISPLAY_VOXELS
    if ob.display_type != ("BOUNDS" if heavy else "TEXTURED"):
        ob.display_type = "BOUNDS" if heavy else "TEXTURED"
    grids = load_grids(context, ob)
    show_density(vol, grids)
    map_sequence(vol, [f[0] for f in frames] if animated else None, loop)
    if "velocity" in grids:
        vol.velocity_grid = "velocity"  # motion blur
    # Without one the name stays Blender's default ("velocity", no such grid: no motion blur);
    # setting "" would report "Could not find grid with name" in the status bar on every import.
    ensure_material(ob, grids, render)
    fresh_path.remove_unused(os.path.dirname(os.path.abspath(first_path)))
    if not select:
        return ob
    for other in context.view_layer.objects.selected:
        other.select_set(False)
    if ob.name in context.view_layer.objects:
        ob.select_set(True)
        context.view_layer.objects.active = ob
    return ob


def map_sequence(vol, numbers, loop):
    """numbers: the frame numbers of a sequence, or None for a single file."""
    vol.is_sequence = numbers is not None
    if numbers is None:
        return
    first, last = min(numbers), max(numbers)
    # Blender shows file (scene frame - frame_start + 1 + frame_offset); start = first and
    # offset = first - 1 make scene frame N show file N. REPEAT for looping recipes: frame
    # last + 1 equals frame first, so the cycle has no jump.
    vol.frame_start = first
    vol.frame_offset = first - 1
    vol.frame_duration = last - first + 1
    vol.sequence_mode = "REPEAT" if loop else "CLIP"


# A farm part: NAME.partIIofNN.vdb or NAME.partIIofNN_FFFF.vdb (README, "Farms").
PART_FILE = re.compile(r"^(?P<name>.+)\.part(?P<part>\d+)of(?P<count>\d+)(?:_(?P<frame>\d+))?\.vdb$")


def find_part_set(path):
    """From any file of a part set: (name, count, {part: {frame: path}}) with frame None for an
    unanimated recipe. Raises ValueError naming what is missing or inconsistent."""
    folder, base = os.path.split(os.path.abspath(path))
    m = PART_FILE.match(base)
    if not m:
        raise ValueError("%s is not a farm part (NAME.partIIofNN[_FFFF].vdb)" % base)
    name, count_text = m.group("name"), m.group("count")
    parts = {}
    for f in sorted(os.listdir(folder)):
        fm = PART_FILE.match(f)
        if fm and fm.group("name") == name and fm.group("count") == count_text:
            frame = int(fm.group("frame")) if fm.group("frame") is not None else None
            parts.setdefault(int(fm.group("part")), {})[frame] = os.path.join(folder, f)
    count = int(count_text)
    missing = [i for i in range(1, count + 1) if i not in parts]
    if missing:
        raise ValueError("%s: part%s %s of %d missing in %s" % (name, "s" if len(missing) > 1 else "",
                                                               ", ".join(map(str, missing)), count, folder))
    frames = set(parts[1])
    for i, by_frame in parts.items():
        if set(by_frame) != frames:
            odd = sorted(f for f in set(by_frame) ^ frames if f is not None)
            raise ValueError("%s: part %d of %d has other frames than part 1 (%s)" % (name, i, count, odd))
    return name, count, parts


def import_parts(context, path):
    """A farm part set as one collection (`NAME parts`) of Volume objects, one per part, all
    with one material, each mapped as a sequence like a single bake's. Re-importing reuses the
    collection, its objects and the material. Returns the collection."""
    name, count, parts = find_part_set(path)
    coll = next((c for c in bpy.data.collections if c.get("vdbake_parts") == name), None)
    if coll is None:
        coll = bpy.data.collections.new(name + " parts")
        coll["vdbake_parts"] = name
    if coll.name not in context.scene.collection.children:
        context.scene.collection.children.link(coll)
    objects, grids = [], {}
    links = fresh_path.fresh_paths([p for by_frame in parts.values() for p in by_frame.values()])
    for i in range(1, count + 1):
        by_frame = parts[i]
        numbers = sorted(f for f in by_frame if f is not None)
        first_path = by_frame[numbers[0]] if numbers else by_frame[None]
        m = PART_FILE.match(os.path.basename(first_path))
        label = "%s.part%sof%s" % (name, m.group("part"), m.group("count"))
        ob = next((o for o in coll.objects if o.get("vdbake_part") == i), None)
        if ob is None:
            ob = bpy.data.objects.new(label, bpy.data.volumes.new(label))
            ob["vdbake_part"] = i
            ob["vdbake_recipe"] = name + " parts"  # never taken for the single bake's object
            coll.objects.link(ob)
        vol = ob.data
        vol.is_sequence = False  # grids read from the first file, as in import_bake
        vol.filepath = _path_for_blender(links[first_path])
        part_grids = load_grids(context, ob)
        show_density(vol, part_grids)
        map_sequence(vol, numbers or None, False)
        grids.update(part_grids)
        if "velocity" in part_grids:
            vol.velocity_grid = "velocity"
        objects.append(ob)
    # One material from every part's grids: a part where a grid is empty may not hold it.
    mat = ensure_material(objects[0], grids)
    for ob in objects[1:]:
        if ob.data.materials[:] != [mat]:
            ob.data.materials.clear()
            ob.data.materials.append(mat)
    fresh_path.remove_unused(os.path.dirname(os.path.abspath(path)))
    return coll


def show_density(vol, grids):
    """The viewport (Solid and Workbench) draws the volume's active grid, the file's first by
    default; vdbake writes `color` before `density`, so without this a marble shows its colour
    vector as fog, and every re-bake converts three channels to a viewport texture, not one.
    The index is the file's grid order (`grids` is in it); the original volume has no grids
    loaded, so its getter reads 0, but the evaluated copy takes the stored value."""
    names = list(grids)
    if "density" in names:
        vol.grids.active_index = names.index("density")


def load_grids(context, ob):
    """{grid name: data type} of what Blender loaded at the current frame; raises when it
    cannot read the file."""
    context.view_layer.update()  # the evaluated copy must see the new path and frame mapping
    ev = ob.evaluated_get(context.evaluated_depsgraph_get()).data
    ok, frame_file, error = compat.grids_load(ev)
    if not ok:
        raise RuntimeError("Blender could not read %s: %s" % (frame_file, error))
    return {g.name: g.data_type for g in ev.grids}


def ensure_material(ob, grids, render=None):
    """A Principled Volume driven by the grids and the recipe's look; rebuilt only when the
    grids or the look changed, so a user's edits to the material survive re-bakes of the same
    recipe."""
    look = look_values(render, grids)
    key = ",".join(sorted(grids)) + ";" + ",".join("%s=%s" % kv for kv in sorted(look.items()))
    mat = ob.data.materials[0] if ob.data.materials else None
    if mat is not None and mat.get("vdbake_grids") == key:
        return mat
    if mat is None:
        mat = bpy.data.materials.new("vdbake_" + ob.get("vdbake_recipe", ob.name))
        ob.data.materials.append(mat)
    mat["vdbake_grids"] = key
    mat["vdbake_look"] = look["look"]
    build_material(mat, grids, look)
    return mat


def build_material(mat, grids, look):
    compat.set_use_nodes(mat)
    nt = mat.node_tree
    nt.nodes.clear()
    out = nt.nodes.new("ShaderNodeOutputMaterial")
    out.location = (300, 0)
    pv = nt.nodes.new("ShaderNodeVolumePrincipled")
    nt.links.new(pv.outputs["Volume"], out.inputs["Volume"])
    pv.name = "vdbake_volume"  # the panel's Look sub-panel edits this node
    compat.socket(pv, "Density Attribute").default_value = "density"
    compat.socket(pv, "Density").default_value = look["density"]
    compat.socket(pv, "Anisotropy").default_value = look["anisotropy"]
    # Colour through an Attribute node: the Color Attribute socket would multiply the grid by
    # the Color input (0.5 gray) and halve it.
    compat.socket(pv, "Color Attribute").default_value = ""
    if "color" in grids:
        attr = nt.nodes.new("ShaderNodeAttribute")
        attr.name = attr.label = "color"
        attr.location = (-400, 0)
        attr.attribute_type = "GEOMETRY"
        attr.attribute_name = "color"
        nt.links.new(attr.outputs["Color"], compat.socket(pv, "Color"))
    else:
        gray = look["albedo"]
        compat.socket(pv, "Color").default_value = (gray, gray, gray, 1.0)
    # Fire: blackbody emission, intensity from flame (or temperature) x emission, colour
    # temperature from temperature (or flame) x kelvin. docs/blender.md explains the numbers.
    emit_by = "flame" if "flame" in grids else "temperature" if "temperature" in grids else None
    if look["emission"] <= 0:
        emit_by = None
    if emit_by:
        temp_by = "temperature" if "temperature" in grids else emit_by
        attr = nt.nodes.new("ShaderNodeAttribute")
        attr.name = attr.label = emit_by
        attr.location = (-400, -300)
        attr.attribute_type = "GEOMETRY"
        attr.attribute_name = emit_by
        mul = nt.nodes.new("ShaderNodeMath")
        mul.name = "flame_strength"
        mul.location = (-200, -300)
        mul.operation = "MULTIPLY"
        mul.inputs[1].default_value = look["emission"]
        nt.links.new(attr.outputs["Fac"], mul.inputs[0])
        nt.links.new(mul.outputs["Value"], compat.socket(pv, "Blackbody Intensity"))
        compat.socket(pv, "Temperature Attribute").default_value = temp_by
        compat.socket(pv, "Temperature").default_value = look["kelvin"]
    else:
        compat.socket(pv, "Blackbody Intensity").default_value = 0.0

