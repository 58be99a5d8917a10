#include "io/vdb_info.h"

#include <sstream>
#include <string>
#include <vector>

#include "bake/memory_estimate.h"
#include "recipe/recipe.h"
#include "util/json.h"

namespace vdbake {
namespace {

/// A grid's active voxels as an index box and the world box their voxels cover (empty: none).
struct ActiveBox {
  openvdb::CoordBBox index;
  openvdb::Vec3d worldLo, worldHi;
};

ActiveBox activeBoxOf(const openvdb::GridBase& g) {
  ActiveBox b{g.evalActiveVoxelBoundingBox(), {}, {}};
  if (!b.index.empty()) {
    b.worldLo = g.indexToWorld(b.index.min().asVec3d() - openvdb::Vec3d(0.5));
    b.worldHi = g.indexToWorld(b.index.max().asVec3d() + openvdb::Vec3d(0.5));
  }
  return b;
}

std::string className(const openvdb::GridBase& g) {
  return openvdb::GridBase::gridClassToString(g.getGridClass());
}

/// A metadata value as printed: its text, without the newline ending a multi-line string.
std::string metaText(const openvdb::Metadata& m) {
  std::string value = m.str();
  if (!value.empty() && value.back() == '\n') value.pop_back();
  return value;
}

std::string storedRecipe(const openvdb::MetaMap& meta) {
  const auto m = meta[meta::kRecipe];
  return m ? m->str() : std::string();
}

template <typename V>
void vec3(json::Writer& w, const V& v) {
  w.beginArray().value(v[0]).value(v[1]).value(v[2]).end();
}

/// A metadata value as JSON of its type: numbers, booleans, [x, y, z], else its text.
void metaJson(json::Writer& w, const openvdb::Metadata& m) {
  if (const auto* s = dynamic_cast<const openvdb::StringMetadata*>(&m)) w.value(s->value());
  else if (const auto* i = dynamic_cast<const openvdb::Int64Metadata*>(&m)) w.value(static_cast<int64_t>(i->value()));
  else if (const auto* i32 = dynamic_cast<const openvdb::Int32Metadata*>(&m)) w.value(static_cast<int64_t>(i32->value()));
  else if (const auto* d = dynamic_cast<const openvdb::DoubleMetadata*>(&m)) w.value(d->value());
  else if (const auto* f = dynamic_cast<const openvdb::FloatMetadata*>(&m)) w.value(static_cast<double>(f->value()));
  else if (const auto* b = dynamic_cast<const openvdb::BoolMetadata*>(&m)) w.value(b->value());
  else if (const auto* v = dynamic_cast<const openvdb::Vec3DMetadata*>(&m)) vec3(w, v->value());
  else if (const auto* vs = dynamic_cast<const openvdb::Vec3SMetadata*>(&m)) vec3(w, openvdb::Vec3d(vs->value()));
  else if (const auto* vi = dynamic_cast<const openvdb::Vec3IMetadata*>(&m)) vec3(w, vi->value());
  else w.value(metaText(m));
}

/// A string metadata value, or null when the file has none (not baked by vdbake).
void stringMetaOrNull(json::Writer& w, const openvdb::MetaMap& meta, const char* name) {
  const auto m = meta[name];
  if (m) w.value(metaText(*m));
  else w.null();
}

/// The stored --set arguments, one a line, as parseRecipe takes them.
std::vector<std::string> storedOverrides(const openvdb::MetaMap& meta) {
  std::vector<std::string> out;
  const auto m = meta[meta::kOverrides];
  if (!m) return out;
  std::istringstream lines(m->str());
  for (std::string line; std::getline(lines, line);)
    if (!line.empty()) out.push_back(line);
  return out;
}

}  // namespace

void printVdbInfo(std::FILE* out, const std::string& path, const VdbContents& c, bool showRecipe) {
  std::fprintf(out, "%s\n", path.c_str());
  for (const auto& g : c.grids) {
    std::fprintf(out, "grid %s: %s, class %s, %llu active voxels, %s in memory, voxel size %g%s\n",
                 g->getName().c_str(), g->valueType().c_str(), className(*g).c_str(),
                 static_cast<unsigned long long>(g->activeVoxelCount()),
                 formatBytes(static_cast<double>(g->memUsage())).c_str(), g->voxelSize()[0],
                 g->saveFloatAsHalf() ? ", saved as half" : "");
    const ActiveBox b = activeBoxOf(*g);
    if (!b.index.empty())
      std::fprintf(out, "  active index box [%d %d %d] .. [%d %d %d], world [%g %g %g] .. [%g %g %g]\n",
                   b.index.min().x(), b.index.min().y(), b.index.min().z(), b.index.max().x(), b.index.max().y(),
                   b.index.max().z(), b.worldLo.x(), b.worldLo.y(), b.worldLo.z(), b.worldHi.x(), b.worldHi.y(),
                   b.worldHi.z());
  }
  std::fprintf(out, "metadata:\n");
  for (auto it = c.meta->beginMeta(); it != c.meta->endMeta(); ++it)
    if (it->first != meta::kRecipe) std::fprintf(out, "  %s = %s\n", it->first.c_str(), metaText(*it->second).c_str());
  const std::string recipe = storedRecipe(*c.meta);
  if (!recipe.empty()) {
    if (showRecipe) std::fprintf(out, "recipe:\n%s%s", recipe.c_str(), recipe.back() == '\n' ? "" : "\n");
    else std::fprintf(out, "recipe: %zu bytes stored (--recipe prints it)\n", recipe.size());
  }
}

void printVdbInfoJson(std::FILE* out, const std::string& path, const VdbContents& c, bool showRecipe) {
  const openvdb::MetaMap& meta = *c.meta;
  const std::string recipe = storedRecipe(meta);
  json::Writer w;
  w.beginObject().key("file").value(path);
  w.key("recipe_name");
  if (meta[meta::kRecipe]) {
    const auto recipePath = meta[meta::kRecipePath];
    w.value(recipeNameOf(recipe, recipePath ? recipePath->str() : std::string(), storedOverrides(meta)));
  } else {
    w.null();
  }
  w.key("bake_key");
  stringMetaOrNull(w, meta, meta::kBakeKey);
  w.key("quality");
  stringMetaOrNull(w, meta, meta::kQuality);
  w.key("grids").beginArray();
  for (const auto& g : c.grids) {
    w.beginObject().key("name").value(g->getName()).key("type").value(g->valueType());
    w.key("class").value(className(*g)).key("voxel_size");
    vec3(w, g->voxelSize());
    w.key("active_voxels").value(static_cast<uint64_t>(g->activeVoxelCount()));
    w.key("memory_bytes").value(static_cast<uint64_t>(g->memUsage())).key("half").value(g->saveFloatAsHalf());
    const ActiveBox b = activeBoxOf(*g);
    w.key("bbox");
    if (b.index.empty()) {
      w.null();
    } else {
      w.beginObject().key("index_min");
      vec3(w, b.index.min());
      w.key("index_max");
      vec3(w, b.index.max());
      w.key("world_min");
      vec3(w, b.worldLo);
      w.key("world_max");
      vec3(w, b.worldHi);
      w.end();
    }
    w.end();
  }
  w.end();
  w.key("metadata").beginObject();
  for (auto it = meta.beginMeta(); it != meta.endMeta(); ++it) {
    if (it->first == meta::kRecipe) continue;
    w.key(it->first);
    metaJson(w, *it->second);
  }
  w.end();
  w.key("recipe");
  if (showRecipe && !recipe.empty()) w.value(recipe);
  else w.null();
  w.end();
  std::fprintf(out, "%s\n", w.str().c_str());
}

}  // namespace vdbake
