#include "io/usd_volume.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <openvdb/openvdb.h>

#include "io/atomic_file.h"
#include "io/bake_output.h"
#include "io/vdb_file.h"
#include "util/vdb_check.h"

namespace vdbake {
namespace {

/// fieldDataType of an OpenVDB value type (UsdVol's tokens; the OpenVDB name where it has none).
std::string usdDataType(const std::string& valueType) {
  if (valueType == "vec3s") return "float3";
  if (valueType == "vec3d") return "double3";
  if (valueType == "int32") return "int";
  return valueType;  // float, double, int64, bool, mask
}

/// vectorDataRoleHint: colors as Color, other vectors (velocity, gradient) as Vector.
std::string usdRoleHint(const std::string& gridName, const std::string& valueType) {
  if (valueType.rfind("vec3", 0) != 0) return "";
  const GridType* t = findGridType(gridName);
  return t && t->kind == GridKind::kColor ? "Color" : "Vector";
}

void include(UsdVolumeLayer& layer, const openvdb::BBoxd& box) {
  for (int a = 0; a < 3; ++a) {
    layer.extentMin[a] = layer.hasExtent ? std::min(layer.extentMin[a], box.min()[a]) : box.min()[a];
    layer.extentMax[a] = layer.hasExtent ? std::max(layer.extentMax[a], box.max()[a]) : box.max()[a];
  }
  layer.hasExtent = true;
}

UsdVolumeLayer emptyLayer(const UsdLayerSettings& s, const std::vector<UsdVolumeFrame>& frames) {
  UsdVolumeLayer layer;
  layer.name = s.name;
  layer.animated = s.animated;
  layer.fps = s.fps;
  layer.loop = s.loop;
  layer.metersPerUnit = s.metersPerUnit;
  layer.upAxis = s.upAxis;
  layer.recipePath = s.recipePath;
  layer.frames = frames;
  return layer;
}

}  // namespace

UsdLayerSettings usdSettingsOf(const Recipe& recipe) {
  UsdLayerSettings s;
  s.name = recipe.name;
  s.animated = recipe.animation.enabled;
  s.fps = recipe.animation.fps;
  s.loop = recipe.animation.loop;
  s.metersPerUnit = recipe.metersPerUnit;
  s.upAxis = recipe.upAxis;
  s.recipePath = recipe.path;
  return s;
}

UsdLayerSettings usdSettingsOfVdb(const std::string& vdbPath, const std::string& fallbackName) {
  UsdLayerSettings s;
  s.name = fallbackName;
  const openvdb::MetaMap::Ptr m = readVdbMetadata(vdbPath);
  if (!m) return s;
  auto text = [&](const char* key) { return (*m)[key] ? m->metaValue<std::string>(key) : std::string(); };
  if ((*m)[meta::kRecipe]) {
    std::vector<std::string> overrides;
    const std::string all = text(meta::kOverrides);
    for (size_t at = 0, nl; at < all.size(); at = nl + 1) {
      nl = all.find('\n', at);
      if (nl == std::string::npos) nl = all.size();
      if (nl > at) overrides.push_back(all.substr(at, nl - at));
    }
    s.name = recipeNameOf(text(meta::kRecipe), text(meta::kRecipePath), overrides);
    s.recipePath = text(meta::kRecipePath);
  }
  if ((*m)[meta::kFrame]) s.animated = true;
  if ((*m)[meta::kFps]) s.fps = m->metaValue<double>(meta::kFps);
  if ((*m)[meta::kLoop]) s.loop = m->metaValue<bool>(meta::kLoop);
  if ((*m)[meta::kMetersPerUnit]) s.metersPerUnit = m->metaValue<double>(meta::kMetersPerUnit);
  if ((*m)[meta::kUpAxis]) s.upAxis = text(meta::kUpAxis);
  return s;
}

UsdVolumeLayer usdLayerFromFiles(const UsdLayerSettings& settings, const std::vector<UsdVolumeFrame>& frames) {
  UsdVolumeLayer layer = emptyLayer(settings, frames);
  for (size_t i = 0; i < frames.size(); ++i) {
    const std::string& path = frames[i].vdbPath;
    checkVdbFile(path);
    openvdb::GridPtrVecPtr grids;
    try {
      openvdb::io::File file(path);
      file.open(/*delayLoad=*/true);
      grids = file.readAllGridMetadata();
      file.close();
    } catch (const std::exception& e) {
      throw VdbFileError("cannot read " + path + ": " + e.what());
    }
    std::vector<std::string> names;
    for (const auto& g : *grids) {
      names.push_back(g->getName());
      if (i == 0) layer.fields.push_back({g->getName(), usdDataType(g->valueType()), usdRoleHint(g->getName(), g->valueType())});
      const auto lo = (*g)[openvdb::GridBase::META_FILE_BBOX_MIN];
      const auto hi = (*g)[openvdb::GridBase::META_FILE_BBOX_MAX];
      if (!lo || !hi) continue;
      const openvdb::Vec3i a = g->metaValue<openvdb::Vec3i>(openvdb::GridBase::META_FILE_BBOX_MIN);
      const openvdb::Vec3i b = g->metaValue<openvdb::Vec3i>(openvdb::GridBase::META_FILE_BBOX_MAX);
      if (a.x() > b.x() || a.y() > b.y() || a.z() > b.z()) continue;  // no active voxel
      // A voxel's value sits at its index; its cell reaches half a voxel beyond.
      const openvdb::BBoxd cells(openvdb::Vec3d(a.x(), a.y(), a.z()) - 0.5, openvdb::Vec3d(b.x(), b.y(), b.z()) + 0.5);
      include(layer, g->transform().indexToWorld(cells));
    }
    for (const auto& f : layer.fields)
      if (std::find(names.begin(), names.end(), f.gridName) == names.end())
        throw UsdInputError(path + " has no grid '" + f.gridName + "', which " + frames[0].vdbPath +
                            " has: the frames of one volume need the same grids");
  }
  return layer;
}

UsdVolumeLayer usdLayerFromRecipe(const Recipe& recipe, const std::vector<UsdVolumeFrame>& frames) {
  UsdVolumeLayer layer = emptyLayer(usdSettingsOf(recipe), frames);
  for (const GridSpec& g : recipe.grids) {
    const GridType& t = *findGridType(g.name);
    layer.fields.push_back({g.name, usdDataType(t.valueType), usdRoleHint(g.name, t.valueType)});
  }
  const Domain& d = recipe.domain;
  include(layer, openvdb::BBoxd(openvdb::Vec3d(d.min[0], d.min[1], d.min[2]), openvdb::Vec3d(d.max[0], d.max[1], d.max[2])));
  return layer;
}

std::string usdLayerPath(const Recipe& recipe, const std::string& outDir, const std::string& stemSuffix) {
  return (std::filesystem::path(outDir) / (recipe.name + stemSuffix + ".usda")).string();
}

UsdVolumeLayer usdLayerOfBake(const Recipe& recipe, const std::string& outDir, const std::vector<int64_t>& frames,
                              const std::string& stemSuffix) {
  std::vector<UsdVolumeFrame> files;
  for (int64_t f : frames) files.push_back({f, outputPaths(recipe, outDir, f, stemSuffix).vdb});
  UsdLayerSettings settings = usdSettingsOf(recipe);
  settings.name = recipe.name + stemSuffix;
  return usdLayerFromFiles(settings, files);
}

void writeUsdLayer(const std::string& path, const UsdVolumeLayer& layer) {
  AtomicFile out(path);
  writeUsda(out, layer);
  out.commit();
}

}  // namespace vdbake
