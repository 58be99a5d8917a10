#include "recipe/recipe_json.h"

#include <algorithm>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "field/param_json.h"
#include "field/registry.h"
#include "util/json.h"

namespace vdbake {
namespace {

std::string locationOf(const toml::node& node) {
  return std::to_string(node.source().begin.line) + ":" + std::to_string(node.source().begin.column);
}

/// A validated TOML value as JSON (numbers, bools, strings; arrays of them).
void writeToml(json::Writer& w, const toml::node& node) {
  if (const auto* i = node.as_integer()) w.value(static_cast<int64_t>(i->get()));
  else if (const auto* f = node.as_floating_point()) w.value(f->get());
  else if (const auto* b = node.as_boolean()) w.value(b->get());
  else if (const auto* s = node.as_string()) w.value(s->get());
  else if (const auto* a = node.as_array()) {
    w.beginArray();
    for (const auto& item : *a) writeToml(w, item);
    w.end();
  } else {
    w.null();
  }
}

/// Opens an editable value's object: its key, value (from the text when written there) and
/// location; the caller adds the type (and a parameter's declaration) and closes it. `written`
/// is the node in the text or null; `fallback` writes the value in effect otherwise.
template <class Fallback>
void writeEditable(json::Writer& w, const std::string& key, bool vec3, const toml::node* written,
                   Fallback fallback) {
  w.beginObject().key("key").value(key).key("value");
  if (written && vec3 && !written->is_array()) {
    // One number meaning [a, a, a], as the recipe reads it.
    w.beginArray();
    for (int i = 0; i < 3; ++i) writeToml(w, *written);
    w.end();
  } else if (written) {
    writeToml(w, *written);
  } else {
    fallback();
  }
  w.key("location");
  if (written) w.value(locationOf(*written));
  else w.null();
}

const toml::table* tableAt(const toml::table& root, const char* key) {
  const auto* n = root.get(key);
  return n ? n->as_table() : nullptr;
}

void writeDomain(json::Writer& w, const Recipe& recipe, const toml::table& root) {
  const Domain& d = recipe.domain;
  const toml::table* t = tableAt(root, "domain");
  w.key("domain").beginObject();
  w.key("min").beginArray().value(d.min[0]).value(d.min[1]).value(d.min[2]).end();
  w.key("max").beginArray().value(d.max[0]).value(d.max[1]).value(d.max[2]).end();
  w.key("dims").beginArray().value(d.dims[0]).value(d.dims[1]).value(d.dims[2]).end();
  w.key("voxel_size");
  writeEditable(w, "domain.voxel_size", false, t ? t->get("voxel_size") : nullptr, [&] { w.value(d.voxelSize); });
  w.key("type").value("float").end();
  if (t && t->get("resolution")) {
    w.key("resolution");
    writeEditable(w, "domain.resolution", false, t->get("resolution"), [&w] { w.null(); });
    w.key("type").value("int").end();
  }
  w.end();
}

void writeFields(json::Writer& w, const toml::table& root) {
  // In the order the recipe writes them (toml++ keeps a table's keys sorted by name).
  std::vector<std::pair<std::string, const toml::node*>> ordered;
  for (const auto& [key, value] : *tableAt(root, "fields")) ordered.emplace_back(std::string(key.str()), &value);
  std::stable_sort(ordered.begin(), ordered.end(), [](const auto& a, const auto& b) {
    const auto& pa = a.second->source().begin;
    const auto& pb = b.second->source().begin;
    return pa.line != pb.line ? pa.line < pb.line : pa.column < pb.column;
  });
  w.key("fields").beginArray();
  for (const auto& [name, node] : ordered) {
    const toml::node& value = *node;
    const auto& t = *value.as_table();
    const std::string type = t.get("type")->as_string()->get();
    const field::NodeKind* kind = field::findKind(type);  // validated: exists
    w.beginObject().key("name").value(name).key("type").value(type).key("location").value(locationOf(value));
    w.key("params").beginArray();
    for (const auto& spec : kind->params) {
      const toml::node* written = t.get(spec.name);
      if (!written && spec.optional) continue;  // absent means unset; nothing to show
      writeEditable(w, "fields." + name + "." + spec.name, spec.type == field::ParamType::kVec3, written,
                    [&] { field::writeParamValue(w, spec.defaultValue); });
      w.key("name").value(spec.name);
      field::writeParamSpecKeys(w, spec);
      w.end();
    }
    w.end().end();
  }
  w.end();
}

void writeGrids(json::Writer& w, const Recipe& recipe, const toml::table& root) {
  const toml::table& grids = *tableAt(root, "grids");
  w.key("grids").beginArray();
  for (const auto& g : recipe.grids) {
    const auto& t = *grids.get(g.name)->as_table();
    w.beginObject().key("name").value(g.name);
    w.key("kind").value(gridKindName(g.kind));
    w.key("field").value(recipe.program->name(g.field));
    if (g.kind != GridKind::kVector) {
      w.key("threshold");
      if (g.hasThreshold) {
        writeEditable(w, "grids." + g.name + ".threshold", false, t.get("threshold"), [&] { w.value(g.threshold); });
        w.key("type").value("float").end();
      } else {
        w.null();
      }
    }
    w.key("mask");
    if (g.mask >= 0) w.value(recipe.grids[static_cast<size_t>(g.mask)].name);
    else w.null();
    if (g.kind == GridKind::kColor) {
      const toml::node* ramp = t.get("ramp");
      w.key("ramp");
      writeEditable(w, "grids." + g.name + ".ramp", false, ramp, [&w] { w.null(); });
      w.key("type").value(ramp->is_string() ? "string" : "ramp").end();
    }
    w.end();
  }
  w.end();
}

/// [render] as editable values: the resolved value (defaults by look filled in), where the
/// recipe writes it (null: the default), range and a one-line doc for the add-on's panel.
void writeRender(json::Writer& w, const Recipe& recipe, const toml::table& root) {
  const toml::table* t = tableAt(root, "render");
  const RenderLook& r = recipe.render;
  // The resolved values, not the text's: an override (--set render.density=...) shows too.
  auto open = [&](const std::string& name) {
    w.key(name).beginObject().key("key").value("render." + name).key("value");
  };
  auto location = [&](const std::string& name) {
    const toml::node* written = t ? t->get(name) : nullptr;
    w.key("location");
    if (written) w.value(locationOf(*written));
    else w.null();
  };
  w.key("render").beginObject();
  open("look");
  w.value(r.look);
  location("look");
  w.key("type").value("choice").key("choices").beginArray();
  for (const auto& n : renderLookNames()) w.value(n);
  w.end().key("doc").value("solid (carved stone, wood), gas (clouds, smoke) or fire").end();
  struct Number {
    const char* name;
    double value, min, max, softMax;
    const char* doc;
  };
  const Number numbers[] = {
      {"density", r.density, 0, 1e6, 1000, "Density grid x this, per world unit"},
      {"albedo", r.albedo, 0, 1, 1, "Gray scattering colour without a color grid"},
      {"anisotropy", r.anisotropy, -1, 1, 1, "Forward (> 0) or backward (< 0) scattering"},
      {"emission", r.emission, 0, 1e6, 100, "Blackbody Intensity = flame (or temperature) x this"},
      {"kelvin", r.kelvin, 0, 1e5, 6000, "Colour temperature of a temperature value of 1"},
  };
  for (const auto& n : numbers) {
    open(n.name);
    w.value(n.value);
    location(n.name);
    w.key("type").value("float").key("min").value(n.min).key("max").value(n.max);
    w.key("soft_min").value(n.min).key("soft_max").value(n.softMax).key("doc").value(n.doc).end();
  }
  w.end();
}

}  // namespace

void writeAnimationJson(json::Writer& w, const Recipe& recipe) {
  w.key("animation");
  if (!recipe.animation.enabled) {
    w.null();
    return;
  }
  const Animation& a = recipe.animation;
  w.beginObject().key("first").value(a.first).key("last").value(a.last).key("fps").value(a.fps);
  w.key("loop").value(a.loop).end();
}

std::string recipeJson(const Recipe& recipe) {
  const toml::table root = toml::parse(recipe.text, recipe.path);  // validated already: parses
  json::Writer w;
  w.beginObject();
  w.key("name").value(recipe.name).key("path").value(recipe.path).key("hash").value(recipe.hash);
  w.key("seed");
  writeEditable(w, "seed", false, root.get("seed"), [&] { w.value(static_cast<int64_t>(recipe.seed)); });
  w.key("type").value("int").key("min").value(int64_t{0}).key("max").value(int64_t{4294967295}).end();
  writeDomain(w, recipe, root);
  writeFields(w, root);
  writeGrids(w, recipe, root);
  writeAnimationJson(w, recipe);
  writeRender(w, recipe, root);
  w.key("previews").beginArray();
  for (const auto& p : recipe.previews)
    w.beginObject().key("axis").value(std::string(1, "xyz"[p.axis])).key("at").value(p.at).end();
  w.end();
  w.key("quality").value(recipe.quality.preset);
  // The recipe's [quality] target_error (null without): a client passing --quality (the add-on's
  // live preview) must not, since the two conflict.
  w.key("target_error");
  if (recipe.targetError > 0) w.value(recipe.targetError);
  else w.null();
  w.key("half").value(recipe.half);
  w.key("meters_per_unit").value(recipe.metersPerUnit).key("up_axis").value(recipe.upAxis);
  w.end();
  return w.str();
}

}  // namespace vdbake
