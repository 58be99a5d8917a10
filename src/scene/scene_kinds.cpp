#include "scene/scene_kinds.h"

#include <filesystem>

namespace vdbake::scene {
namespace {

void registerSceneFamily(std::vector<field::NodeKind>& kinds) {
  registerLevelSetKind(kinds);
  registerMeshKind(kinds);
}

}  // namespace

void registerSceneKinds() { field::addKindFamily(&registerSceneFamily); }

std::string resolveInput(const field::BuildContext& ctx, const std::string& file) {
  const std::filesystem::path p(file);
  if (p.is_absolute() || ctx.baseDir.empty()) return p.lexically_normal().string();
  return (std::filesystem::path(ctx.baseDir) / p).lexically_normal().string();
}

}  // namespace vdbake::scene
