#include "scene/scene_kinds.h"

#include <filesystem>
#include <stdexcept>

#include "scene/sdf_mask_params.h"
#include "util/limits.h"

namespace vdbake::scene {
namespace {

SceneFactoriesSource gFactories = nullptr;

field::NodeKind levelSetKind() {
  field::NodeKind k;
  k.name = "level_set";
  k.doc = "A mask from a signed distance grid (negative inside) in a .vdb file: 1 inside, fading to 0 over `falloff` outside; "
          "sampled trilinearly.";
  k.range = "[0, 1]";
  k.params = {field::requiredStringParam("file", "the .vdb file, relative to the recipe's directory"),
              field::optionalParam(field::stringParam("grid", "the grid's name (default: the file's first float level set)"))};
  for (auto& p : sdfMaskParamSpecs()) k.params.push_back(p);
  k.factory = [](const field::ParamValues& v, const field::BuildContext& ctx) { return gFactories().levelSet(v, ctx); };
  return k;
}

field::NodeKind meshKind() {
  field::NodeKind k;
  k.name = "mesh";
  k.doc = "A mask from a closed triangle/quad mesh (OBJ or PLY, ASCII or binary little-endian): its signed distance "
          "field (OpenVDB mesh-to-volume), 1 inside, fading to 0 over `falloff` outside.";
  k.range = "[0, 1]";
  k.params = {field::requiredStringParam("file", "the .obj or .ply file, relative to the recipe's directory"),
              field::optionalParam(field::floatParam("voxel_size", 0.0, limits::kMinVoxelSize, 1e15,
                                                     "voxel size (world) of the distance field (default: the domain's)")),
              field::floatParam("scale", 1.0, 1e-12, 1e15, "mesh units to world: scaled by this, then translated"),
              field::vec3Param("translate", {0, 0, 0}, -1e15, 1e15, "added to every (scaled) mesh position")};
  for (auto& p : sdfMaskParamSpecs()) k.params.push_back(p);
  k.factory = [](const field::ParamValues& v, const field::BuildContext& ctx) { return gFactories().mesh(v, ctx); };
  return k;
}

void registerSceneFamily(std::vector<field::NodeKind>& kinds) {
  kinds.push_back(levelSetKind());
  kinds.push_back(meshKind());
}

}  // namespace

void registerSceneKinds(SceneFactoriesSource source) {
  if (gFactories && gFactories != source) throw std::logic_error("registerSceneKinds: a second source of factories");
  gFactories = source;
  field::addKindFamily(&registerSceneFamily);
}

std::string resolveInput(const field::BuildContext& ctx, const std::string& file) {
  const std::filesystem::path p(file);
  if (p.is_absolute() || ctx.baseDir.empty()) return p.lexically_normal().string();
  return (std::filesystem::path(ctx.baseDir) / p).lexically_normal().string();
}

}  // namespace vdbake::scene
