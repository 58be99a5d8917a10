// Recipe schema and validation. Every check names file:line:col of the offending value.

#include "recipe/recipe.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <iostream>
#include <iterator>
#include <optional>

#include "field/blackbody.h"
#include "field/param_builders.h"
#include "field/registry.h"
#include "recipe/hash.h"
#include "recipe/overrides.h"
#include "recipe/string_location.h"
#include "recipe/toml_util.h"
#include "util/input_file.h"
#include "util/limits.h"
#include "util/number_text.h"
#include "util/suggest.h"

namespace vdbake {
namespace {

using field::ParamSpec;
using field::ParamType;

/// Largest voxel count along one axis: VDB coordinates are int32, and leaves need headroom.
constexpr int64_t kMaxDim = int64_t{1} << 30;

/// Names the expr language reserves; fields may not take them.
const std::vector<std::string> kReservedNames = {"x", "y", "z", "r", "t", "p", "pi", "tau", "e"};

bool isIdentifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

bool isFileStem(const std::string& s) {
  return !s.empty() && s[0] != '.' && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

/// "recipes/a.toml" -> "recipes"; "a.toml" -> "" (the working directory).
std::string directoryOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash == 0 ? 1 : slash);
}

std::string stemOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t dot = base.rfind('.');
  return dot == std::string::npos || dot == 0 ? base : base.substr(0, dot);
}

/// file:line:col of byte `offset` inside the string value `node`.
std::string locateInString(const std::string& text, const SourceMap& sources, const toml::node& node,
                           size_t offset) {
  const TextPosition p = locateInTomlString(text, node.source().begin.line, node.source().begin.column, offset);
  if (p.line == 0 || sources.isOverride(node)) return sources.where(node);
  return sources.path() + ":" + std::to_string(p.line) + ":" + std::to_string(p.column);
}

class RecipeBuilder {
 public:
  RecipeBuilder(Recipe& recipe, const TomlReader& reader, std::string baseDir)
      : mRecipe(recipe), mRead(reader), mBaseDir(std::move(baseDir)) {}

  void build(const toml::table& root) {
    mRead.checkKeys(root, {"name", "seed", "domain", "fields", "grids", "preview", "output", "animation", "quality",
                     "render"},
                    "the recipe");
    mRecipe.name = stemOf(mRecipe.path);
    if (const auto* n = root.get("name")) {
      mRecipe.name = mRead.string(*n, "name");
      if (!isFileStem(mRecipe.name))
        mRead.fail(*n, "name must be usable as a file name (letters, digits, _ - .)");
      if (mRecipe.name.size() > limits::kMaxNameLength)
        mRead.fail(*n, "name is " + std::to_string(mRecipe.name.size()) + " characters long; at most " +
                           std::to_string(limits::kMaxNameLength) + " leave room for the output files' suffixes");
    } else if (mRecipe.name.size() > limits::kMaxNameLength) {
      throw RecipeError(mRead.sources().path() + ":1:1: the recipe's file name gives the outputs a stem of " +
                        std::to_string(mRecipe.name.size()) + " characters; at most " +
                        std::to_string(limits::kMaxNameLength) + " fit: set a shorter name = \"...\"");
    }
    if (const auto* s = root.get("seed"))
      mRecipe.seed = static_cast<uint32_t>(mRead.integer(*s, "seed", 0, 4294967295));
    readDomain(root);
    if (const auto* o = root.get("output")) {
      const auto& t = mRead.table(*o, "output");
      mRead.checkKeys(t, {"half", "meters_per_unit", "up_axis"}, "[output]");
      if (const auto* h = t.get("half")) mRecipe.half = mRead.boolean(*h, "output.half");
      if (const auto* m = t.get("meters_per_unit")) {
        mRecipe.metersPerUnit = mRead.number(*m, "output.meters_per_unit", 0, 1e12);
        if (mRecipe.metersPerUnit <= 0) mRead.fail(*m, "output.meters_per_unit must be positive");
      }
      if (const auto* u = t.get("up_axis")) mRecipe.upAxis = mRead.choice(*u, "output.up_axis", {"Y", "Z"});
    }
    if (const auto* a = root.get("animation")) readAnimation(*a);
    if (const auto* q = root.get("quality")) readQuality(*q);
    const toml::table* fields = requireTable(root, "fields");
    const toml::table* grids = requireTable(root, "grids");
    if (fields->size() > limits::kMaxFields) {
      auto extra = fields->begin();
      std::advance(extra, static_cast<std::ptrdiff_t>(limits::kMaxFields));
      mRead.fail(extra->first, "the recipe has " + std::to_string(fields->size()) + " fields; at most " +
                                   std::to_string(limits::kMaxFields) + " are allowed");
    }
    std::vector<std::string> names;
    for (const auto& [k, v] : *fields) names.emplace_back(k.str());
    for (const auto& [k, v] : *fields) checkFieldName(k);
    readGrids(*grids, names);
    readRender(root.get("render"));
    buildFieldProgram(*fields, names);
    if (const auto* p = root.get("preview")) readPreviews(*p);
  }

 private:
  const toml::table* requireTable(const toml::table& root, const std::string& key) {
    const auto* n = root.get(key);
    if (!n) throw RecipeError(mRead.sources().path() + ":1:1: the recipe needs a [" + key + "] table");
    const auto& t = mRead.table(*n, key);
    if (t.empty()) mRead.fail(*n, "[" + key + "] is empty");
    return &t;
  }

  void readDomain(const toml::table& root) {
    const auto* n = root.get("domain");
    if (!n) throw RecipeError(mRead.sources().path() + ":1:1: the recipe needs a [domain] table");
    const auto& t = mRead.table(*n, "domain");
    mRecipe.domainLocation = mRead.sources().where(*n);
    mRead.checkKeys(t, {"min", "max", "voxel_size", "resolution"}, "[domain]");
    const auto* minNode = t.get("min");
    const auto* maxNode = t.get("max");
    if (!minNode || !maxNode) mRead.fail(*n, "[domain] needs min = [x, y, z] and max = [x, y, z]");
    Domain& d = mRecipe.domain;
    const auto lo = mRead.vec3(*minNode, "domain.min", -1e15, 1e15, false);
    const auto hi = mRead.vec3(*maxNode, "domain.max", -1e15, 1e15, false);
    for (int a = 0; a < 3; ++a) {
      if (!(hi[a] > lo[a]))
        mRead.fail(*maxNode, std::string("domain.max must exceed domain.min on every axis (") +
                                 "xyz"[a] + ": " + formatNumber(lo[a]) + " .. " + formatNumber(hi[a]) + ")");
      d.min[a] = lo[a];
    }
    const auto* vs = t.get("voxel_size");
    const auto* res = t.get("resolution");
    // `--set domain.resolution=N` on a recipe written with voxel_size (or the other way round)
    // means the override's sampling, not a contradiction.
    if (vs && res && mRead.sources().isOverride(*res) != mRead.sources().isOverride(*vs)) {
      if (mRead.sources().isOverride(*res)) vs = nullptr;
      else res = nullptr;
    }
    if ((vs != nullptr) == (res != nullptr))
      mRead.fail(*n, "[domain] needs exactly one of voxel_size (world units) or resolution (voxels along the longest side)");
    const double longest = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
    if (vs) {
      d.voxelSize = mRead.number(*vs, "domain.voxel_size", 0, 1e15);
      if (!(d.voxelSize > 0)) mRead.fail(*vs, "domain.voxel_size must be positive");
    } else {
      d.voxelSize = longest / static_cast<double>(mRead.integer(*res, "domain.resolution", 1, kMaxDim));
    }
    const toml::node& sizeNode = vs ? *vs : *res;
    for (int a = 0; a < 3; ++a) {
      const double cells = (hi[a] - lo[a]) / d.voxelSize;
      // Within a millionth of a whole number counts as whole (0.3 / 0.1 is 2.9999999999999996).
      const double whole = std::ceil(cells - 1e-6);
      if (!(whole <= static_cast<double>(kMaxDim)))
        mRead.fail(sizeNode, std::string("the domain is ") + formatNumber(cells) + " voxels along " + "xyz"[a] +
                                 "; at most " + std::to_string(kMaxDim) + " fit a VDB index");
      d.dims[a] = std::max<int64_t>(1, static_cast<int64_t>(whole));
      d.max[a] = d.min[a] + static_cast<double>(d.dims[a]) * d.voxelSize;
    }
    if (d.voxelSize < limits::kMinVoxelSize)
      mRead.fail(sizeNode, "the voxel size is " + formatNumber(d.voxelSize) + "; OpenVDB transforms need at least " +
                               formatNumber(limits::kMinVoxelSize) + " (a voxel volume of 3e-15): bake in larger units " +
                               "(e.g. millimetres) and scale the volume where it is used");
  }

  void readQuality(const toml::node& node) {
    const auto& t = mRead.table(node, "quality");
    mRead.checkKeys(t, {"preset", "supersample", "band_limit", "precision", "target_error"}, "[quality]");
    Quality& q = mRecipe.quality;
    for (const char* key : {"preset", "supersample", "band_limit", "precision"})
      if (const auto* n = t.get(key); n && mRecipe.samplingLocation.empty())
        mRecipe.samplingLocation = mRead.sources().where(*n) + ": [quality] " + key;
    if (const auto* e = t.get("target_error")) {
      mRecipe.targetError = mRead.number(*e, "quality.target_error", 1e-12, 1e6);
      mRecipe.targetErrorLocation = mRead.sources().where(*e);
      if (!mRecipe.samplingLocation.empty())
        mRead.fail(*e, "target_error chooses the sampling itself; remove the sampling keys of [quality] (" +
                           mRecipe.samplingLocation + ") or target_error");
    }
    if (const auto* p = t.get("preset")) qualityPreset(mRead.choice(*p, "quality.preset", qualityPresetNames()), &q);
    if (const auto* k = t.get("supersample")) {
      q.supersample = static_cast<int>(mRead.integer(*k, "quality.supersample", 1, 8));
      q.preset = "custom";
    }
    if (const auto* b = t.get("band_limit")) {
      q.bandLimit = mRead.boolean(*b, "quality.band_limit");
      q.preset = "custom";
    }
    if (const auto* p = t.get("precision")) setQualityPrecision(mRead.choice(*p, "quality.precision", {"float", "double"}), &q);
  }

  /// [render] after [grids]: the look's default depends on what the recipe bakes.
  void readRender(const toml::node* node) {
    bool anyMask = false;
    for (const auto* m : mMaskNodes) anyMask = anyMask || m != nullptr;
    const toml::table* t = node ? &mRead.table(*node, "render") : nullptr;
    if (t) mRead.checkKeys(*t, {"look", "density", "albedo", "anisotropy", "emission", "kelvin"}, "[render]");
    const toml::node* look = t ? t->get("look") : nullptr;
    RenderLook& r = mRecipe.render;
    r = renderLookDefaults(look ? mRead.choice(*look, "render.look", renderLookNames())
                                : defaultLookName(mRecipe.grids, anyMask));
    if (!t) return;
    if (const auto* n = t->get("density")) r.density = mRead.number(*n, "render.density", 0, 1e6);
    if (const auto* n = t->get("albedo")) r.albedo = mRead.number(*n, "render.albedo", 0, 1);
    if (const auto* n = t->get("anisotropy")) r.anisotropy = mRead.number(*n, "render.anisotropy", -1, 1);
    if (const auto* n = t->get("emission")) r.emission = mRead.number(*n, "render.emission", 0, 1e6);
    if (const auto* n = t->get("kelvin")) r.kelvin = mRead.number(*n, "render.kelvin", 0, 1e5);
  }

  void readAnimation(const toml::node& node) {
    const auto& t = mRead.table(node, "animation");
    mRead.checkKeys(t, {"frames", "fps", "loop"}, "[animation]");
    Animation& a = mRecipe.animation;
    a.enabled = true;
    const auto* frames = t.get("frames");
    if (!frames) mRead.fail(node, "[animation] needs frames = [first, last]");
    const auto* arr = frames->as_array();
    if (!arr || arr->size() != 2) mRead.fail(*frames, "animation.frames must be [first, last]");
    a.first = mRead.integer(*arr->get(0), "animation.frames[0]", 0, 9999999);
    a.last = mRead.integer(*arr->get(1), "animation.frames[1]", 0, 9999999);
    if (a.last < a.first) mRead.fail(*arr->get(1), "animation.frames: the last frame comes before the first");
    if (const auto* f = t.get("fps")) {
      a.fps = mRead.number(*f, "animation.fps", 0, 1e6);
      if (!(a.fps > 0)) mRead.fail(*f, "animation.fps must be positive");
    }
    if (const auto* l = t.get("loop")) a.loop = mRead.boolean(*l, "animation.loop");
  }

  void checkFieldName(const toml::key& k) {
    const std::string name(k.str());
    if (!isIdentifier(name))
      mRead.fail(k, "field name `" + name + "` must be an identifier (letters, digits, _) to be usable in expr");
    if (std::find(kReservedNames.begin(), kReservedNames.end(), name) != kReservedNames.end())
      mRead.fail(k, "field name `" + name + "` is reserved by expr (x y z r t p pi tau e)");
  }

  int resolveField(const toml::node& node, const std::vector<std::string>& names, const std::string& what) {
    const std::string f = mRead.string(node, what);
    const auto it = std::find(names.begin(), names.end(), f);
    if (it == names.end()) mRead.fail(node, what + " refers to no field `" + abbreviate(f) + "`" + didYouMean(f, names));
    return static_cast<int>(it - names.begin());
  }

  void readGrids(const toml::table& grids, const std::vector<std::string>& names) {
    for (const auto& [key, value] : grids) {
      const std::string name(key.str());
      const GridType* type = findGridType(name);
      if (!type) mRead.fail(key, "unknown grid `" + name + "`; grids are " + gridNameList() + didYouMean(name, gridNames()));
      const auto& t = mRead.table(value, "grids." + name);
      GridSpec g;
      g.name = name;
      g.kind = type->kind;
      const std::string ctx = "[grids." + name + "]";
      mRead.checkKeys(t, type->keys, ctx);
      if (g.kind == GridKind::kVector) {
        const auto* f = t.get("fields");
        const auto* arr = f ? f->as_array() : nullptr;
        if (!arr || arr->size() != 3)
          mRead.fail(f ? *f : value, ctx + " needs fields = [\"<x field>\", \"<y field>\", \"<z field>\"]");
        for (int a = 0; a < 3; ++a)
          g.vector[a] = resolveField(*arr->get(static_cast<size_t>(a)), names, "grids." + name + ".fields[" + std::to_string(a) + "]");
        g.field = g.vector[0];
      } else {
        const auto* f = t.get("field");
        if (!f) mRead.fail(value, ctx + " needs field = \"<name of a field>\"");
        g.field = resolveField(*f, names, "grids." + name + ".field");
      }
      if (const auto* th = t.get("threshold")) {
        g.hasThreshold = true;
        g.threshold = mRead.number(*th, "grids." + name + ".threshold", -1e30, 1e30);
      }
      if (g.kind == GridKind::kColor) g.ramp = readRamp(t, value, name);
      mRecipe.grids.push_back(std::move(g));
      mMaskNodes.push_back(t.get("mask"));
    }
    resolveMasks();
  }

  /// A grid's `mask` names a scalar grid whose active voxels it shares. Without one, a grid
  /// without a threshold follows its type's default mask (density) when the recipe has it.
  void resolveMasks() {
    auto indexOf = [&](const std::string& n) {
      for (size_t i = 0; i < mRecipe.grids.size(); ++i)
        if (mRecipe.grids[i].name == n) return static_cast<int>(i);
      return -1;
    };
    for (size_t i = 0; i < mRecipe.grids.size(); ++i) {
      GridSpec& g = mRecipe.grids[i];
      if (const toml::node* m = mMaskNodes[i]) {
        const std::string target = mRead.string(*m, "grids." + g.name + ".mask");
        const int j = indexOf(target);
        if (j < 0 || mRecipe.grids[j].kind != GridKind::kScalar || j == static_cast<int>(i))
          mRead.fail(*m, "grids." + g.name + ".mask must name another scalar grid of this recipe");
        if (mMaskNodes[j]) mRead.fail(*m, "grids." + target + " has a mask itself; masks do not chain");
        g.mask = j;
      } else if (const std::string& follows = findGridType(g.name)->defaultMask; !follows.empty() && !g.hasThreshold) {
        const int j = indexOf(follows);
        if (j >= 0 && !mMaskNodes[j]) g.mask = j;
      }
    }
  }

  field::ColorRamp readRamp(const toml::table& t, const toml::node& gridNode, const std::string& grid) {
    const auto* r = t.get("ramp");
    if (!r) mRead.fail(gridNode, "[grids." + grid + "] needs ramp = [[position, \"#rrggbb\"], ...] or ramp = \"blackbody\"");
    if (r->is_string()) {
      mRead.choice(*r, "ramp", {"blackbody"});
      if (t.get("interpolation")) mRead.fail(*t.get("interpolation"), "the blackbody ramp has no interpolation to choose");
      return field::blackbodyRamp();
    }
    const auto* arr = r->as_array();
    if (!arr || arr->empty()) mRead.fail(*r, "ramp must be a non-empty array of [position, color] pairs");
    std::vector<field::RampStop> stops;
    for (const auto& stopNode : *arr) {
      const auto* stop = stopNode.as_array();
      if (!stop || stop->size() != 2)
        mRead.fail(stopNode, "each ramp stop is [position, color], e.g. [0.5, \"#8a7a66\"]");
      field::RampStop s;
      s.position = mRead.number(*stop->get(0), "ramp position", -1e30, 1e30);
      if (!stops.empty() && s.position < stops.back().position)
        mRead.fail(*stop->get(0), "ramp positions must be in increasing order");
      const toml::node& c = *stop->get(1);
      if (c.is_string()) {
        if (!field::parseHexColor(c.as_string()->get(), &s.color))
          mRead.fail(c, "ramp color must be \"#rrggbb\" (sRGB) or [r, g, b] (linear)");
      } else {
        const auto v = mRead.vec3(c, "ramp color", 0, 1e6, false);
        s.color = {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
      }
      stops.push_back(s);
    }
    field::RampInterpolation interp = field::RampInterpolation::kLinear;
    if (const auto* i = t.get("interpolation")) {
      const std::string s = mRead.choice(*i, "interpolation", {"constant", "linear", "smooth"});
      interp = s == "constant" ? field::RampInterpolation::kConstant
               : s == "smooth" ? field::RampInterpolation::kSmooth
                               : field::RampInterpolation::kLinear;
    }
    return field::ColorRamp(std::move(stops), interp);
  }

  field::ParamValue readParam(const ParamSpec& spec, const toml::node& node, const std::string& what) {
    switch (spec.type) {
      case ParamType::kFloat: return mRead.number(node, what, spec.min, spec.max);
      case ParamType::kInt:
        return static_cast<double>(mRead.integer(node, what, static_cast<int64_t>(spec.min),
                                                 static_cast<int64_t>(spec.max)));
      case ParamType::kBool: return mRead.boolean(node, what);
      case ParamType::kChoice: return mRead.choice(node, what, spec.choices);
      case ParamType::kString: return mRead.string(node, what);
      case ParamType::kVec3: return mRead.vec3(node, what, spec.min, spec.max, true);
    }
    return 0.0;
  }

  void buildFieldProgram(const toml::table& fields, const std::vector<std::string>& names) {
    field::BuildContext ctx;
    ctx.recipeSeed = mRecipe.seed;
    ctx.baseDir = mBaseDir;
    ctx.voxelSize = mRecipe.domain.voxelSize;
    for (int a = 0; a < 3; ++a) ctx.domainMin[a] = mRecipe.domain.min[a];
    ctx.readsFile = [this](const std::string& file) { mInputFiles.push_back(file); };
    ctx.lookup.names = names;
    ctx.lookup.find = [&names](std::string_view n) -> std::optional<int> {
      const auto it = std::find(names.begin(), names.end(), n);
      if (it == names.end()) return std::nullopt;
      return static_cast<int>(it - names.begin());
    };
    std::vector<field::FieldNodePtr> nodes;
    std::vector<const toml::node*> fieldNodes;
    for (const auto& [key, value] : fields) {
      const std::string name(key.str());
      const auto& t = mRead.table(value, "fields." + name);
      fieldNodes.push_back(&value);
      nodes.push_back(buildNode(name, t, value, ctx));
    }
    std::vector<int> outputs;
    for (const auto& g : mRecipe.grids) {
      outputs.push_back(g.field);
      if (g.kind == GridKind::kVector) outputs.insert(outputs.end(), g.vector + 1, g.vector + 3);
    }
    try {
      mRecipe.program = std::make_shared<field::Program>(names, std::move(nodes), outputs);
    } catch (const field::CycleError& e) {
      std::string path;
      for (int i : e.cycle) path += (path.empty() ? "" : " -> ") + names[i];
      mRead.fail(*fieldNodes[e.cycle.front()], "fields depend on each other in a cycle: " + path);
    }
    const field::Program& program = *mRecipe.program;
    if (program.remoteNesting() > limits::kMaxWarpNesting) {
      const int deepest = program.deepestRemoteField();
      mRead.fail(*fieldNodes[deepest], "fields." + names[deepest] + " samples fields elsewhere (warps of warps) " +
                                           std::to_string(program.remoteNesting()) + " levels deep; at most " +
                                           std::to_string(limits::kMaxWarpNesting) + " are allowed");
    }
  }

  field::FieldNodePtr buildNode(const std::string& name, const toml::table& t, const toml::node& node,
                                const field::BuildContext& ctx) {
    const std::string ctxName = "[fields." + name + "]";
    const auto* typeNode = t.get("type");
    if (!typeNode) mRead.fail(node, ctxName + " needs type = \"<kind>\"; `vdbake list` shows the kinds");
    const std::string type = mRead.string(*typeNode, "type");
    const field::NodeKind* kind = field::findKind(type);
    if (!kind)
      mRead.fail(*typeNode, "unknown field type `" + abbreviate(type) + "`" + didYouMean(type, field::kindNames()));
    std::vector<std::string> allowed = {"type"};
    for (const auto& p : kind->params) allowed.push_back(p.name);
    mRead.checkKeys(t, allowed, ctxName + " (type " + type + ")");
    field::ParamValues values;
    for (const auto& spec : kind->params) {
      const auto* v = t.get(spec.name);
      if (!v && spec.required) mRead.fail(node, ctxName + " needs `" + spec.name + "` (" + spec.doc + ")");
      if (v) values.set(spec.name, readParam(spec, *v, "fields." + name + "." + spec.name));
      else if (!spec.optional) values.set(spec.name, spec.defaultValue);
    }
    try {
      return kind->factory(values, ctx);
    } catch (const field::ParamError& e) {
      const toml::node* at = t.get(e.param);
      mRead.fail(at ? *at : node, "fields." + name + "." + e.param + ": " + e.what());
    } catch (const field::ExprError& e) {
      const toml::node& exprNode = *t.get("expr");
      throw RecipeError(locateInString(mRecipe.text, mRead.sources(), exprNode, e.offset) + ": " + e.what());
    }
  }

  void readPreviews(const toml::node& node) {
    const auto* arr = node.as_array();
    if (!arr) mRead.fail(node, "preview must be an array of tables: [[preview]] axis = \"z\" at = 0.0");
    for (const auto& item : *arr) {
      const auto& t = mRead.table(item, "preview");
      mRead.checkKeys(t, {"axis", "at"}, "[[preview]]");
      PreviewSpec p;
      if (const auto* a = t.get("axis")) p.axis = field::axisIndex(mRead.choice(*a, "preview.axis", {"x", "y", "z"}));
      const Domain& d = mRecipe.domain;
      p.at = 0.5 * (d.min[p.axis] + d.max[p.axis]);
      if (const auto* at = t.get("at")) p.at = mRead.number(*at, "preview.at", d.min[p.axis], d.max[p.axis]);
      mRecipe.previews.push_back(p);
    }
  }

  Recipe& mRecipe;
  const TomlReader& mRead;
  std::string mBaseDir;
  std::vector<const toml::node*> mMaskNodes;
  std::vector<std::string> mInputFiles;  ///< files the fields read (meshes, level sets), in order

 public:
  const std::vector<std::string>& inputFiles() const { return mInputFiles; }
};

}  // namespace

bool qualityPreset(const std::string& name, Quality* q) {
  Quality p;
  p.preset = name;
  if (name == "draft") {
    p.bandLimit = true;
    p.bandScale = 2.0;
  } else if (name == "preview") {
  } else if (name == "final") {
    p.bandLimit = true;
    p.supersample = 2;
  } else if (name == "reference") {
    p.supersample = 4;
    p.precision = noise::Precision::kDouble;
  } else {
    return false;
  }
  *q = p;
  return true;
}

bool setQualityPrecision(const std::string& name, Quality* q) {
  if (!noise::parsePrecision(name, &q->precision)) return false;
  q->preset = "custom";
  return true;
}

bool overrideQuality(const std::string& preset, const std::string& precision, Quality* q) {
  Quality out = *q;
  if (!preset.empty() && !qualityPreset(preset, &out)) return false;
  if (!precision.empty() && !setQualityPrecision(precision, &out)) return false;
  *q = out;
  return true;
}

const std::vector<std::string>& qualityPresetNames() {
  static const std::vector<std::string> names = {"draft", "preview", "final", "reference"};
  return names;
}

Recipe parseRecipe(const std::string& text, const std::string& path,
                   const std::vector<std::string>& overrides) {
  return parseRecipe(text, path, overrides, directoryOf(path));
}

std::string recipeNameOf(const std::string& text, const std::string& path, const std::vector<std::string>& overrides) {
  try {
    toml::table root = parseRecipeToml(text, path);
    SourceMap sources(path);
    applyOverrides(root, overrides, sources);
    if (const auto name = root["name"].value<std::string>()) return *name;
  } catch (const RecipeError&) {
  }
  return stemOf(path);
}

Recipe parseRecipe(const std::string& text, const std::string& path, const std::vector<std::string>& overrides,
                   const std::string& baseDir) {
  Recipe recipe;
  recipe.path = path;
  recipe.text = text;
  recipe.overrides = overrides;
  uint64_t h = fnv1a64(text);
  for (const auto& o : overrides) h = fnv1a64(o, fnv1a64(std::string_view("\0", 1), h));
  recipe.hash = toHex(h);

  toml::table root = parseRecipeToml(text, path);
  SourceMap sources(path);
  applyOverrides(root, overrides, sources);
  const TomlReader reader(sources);
  RecipeBuilder builder(recipe, reader, baseDir);
  builder.build(root);
  // A bake depends on the files its fields read as much as on its text: their contents join
  // the hash (so `scripts/run` rebakes when a mesh changes, and not when only its mtime does).
  for (const auto& file : builder.inputFiles()) {
    // Not the resolved path: it depends on the working directory, the bake does not.
    h = fnv1a64(std::string_view("\0file\0", 6), h);
    if (!fnv1a64File(file, &h)) throw RecipeError(path + ": cannot read " + file + " (" + std::strerror(errno) + ")");
  }
  recipe.hash = toHex(h);
  return recipe;
}

namespace {

/// The recipe file's text: special files refused before they are opened, the size bounded.
std::string readRecipeFile(const std::string& path) {
  const std::string kind = nonRegularFileKind(path);
  if (!kind.empty()) throw RecipeError(path + ": the recipe is " + kind + ", not a file");
  try {
    return readRegularFile(path, limits::kMaxRecipeBytes);
  } catch (const InputFileError& e) {
    throw RecipeError(path + ": cannot read the recipe file (" + e.what() + ")");
  }
}

}  // namespace

Recipe loadRecipe(const std::string& path, const std::vector<std::string>& overrides) {
  return parseRecipe(readRecipeFile(path), path, overrides);
}

std::string readRecipeText(const RecipeInput& input) {
  if (!input.isStdin()) return readRecipeFile(input.path);
  // Stdin may be endless (`bake - < /dev/zero`): read one byte past the limit at most.
  std::string text;
  char buffer[1 << 16];
  while (std::cin.read(buffer, sizeof buffer) || std::cin.gcount() > 0) {
    text.append(buffer, static_cast<size_t>(std::cin.gcount()));
    if (text.size() > limits::kMaxRecipeBytes)
      throw RecipeError(input.stdinName + ": the recipe on stdin is larger than " +
                        std::to_string(limits::kMaxRecipeBytes) + " bytes, the most that is read");
  }
  if (std::cin.bad()) throw RecipeError(input.stdinName + ": cannot read the recipe from stdin");
  return text;
}

Recipe loadRecipe(const RecipeInput& input, const std::vector<std::string>& overrides) {
  if (!input.isStdin()) return loadRecipe(input.path, overrides);
  return parseRecipe(readRecipeText(input), input.stdinName, overrides, input.stdinBaseDir);
}

}  // namespace vdbake
