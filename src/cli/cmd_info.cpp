// vdbake info: what a .vdb holds, and the recipe it was baked from.

#include <cstdio>
#include <memory>
#include <string>

#include "bake/memory_estimate.h"
#include "cli/commands.h"
#include "cli/vdb_input.h"

namespace vdbake::cli {
namespace {

int runInfo(const std::string& path, bool showRecipe) {
  const VdbContents c = openVdbArgument(path);
  std::printf("%s\n", path.c_str());
  for (const auto& g : c.grids) {
    const openvdb::CoordBBox box = g->evalActiveVoxelBoundingBox();
    std::printf("grid %s: %s, class %s, %llu active voxels, %s in memory, voxel size %g%s\n",
                g->getName().c_str(), g->valueType().c_str(),
                openvdb::GridBase::gridClassToString(g->getGridClass()).c_str(),
                static_cast<unsigned long long>(g->activeVoxelCount()),
                formatBytes(static_cast<double>(g->memUsage())).c_str(), g->voxelSize()[0],
                g->saveFloatAsHalf() ? ", saved as half" : "");
    if (!box.empty()) {
      const openvdb::Vec3d lo = g->indexToWorld(box.min().asVec3d() - openvdb::Vec3d(0.5));
      const openvdb::Vec3d hi = g->indexToWorld(box.max().asVec3d() + openvdb::Vec3d(0.5));
      std::printf("  active index box [%d %d %d] .. [%d %d %d], world [%g %g %g] .. [%g %g %g]\n",
                  box.min().x(), box.min().y(), box.min().z(), box.max().x(), box.max().y(), box.max().z(),
                  lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z());
    }
  }
  std::string recipe;
  std::printf("metadata:\n");
  for (auto it = c.meta->beginMeta(); it != c.meta->endMeta(); ++it) {
    if (it->first == meta::kRecipe) {
      recipe = it->second->str();
      continue;
    }
    std::string value = it->second->str();
    if (!value.empty() && value.back() == '\n') value.pop_back();
    std::printf("  %s = %s\n", it->first.c_str(), value.c_str());
  }
  if (!recipe.empty()) {
    if (showRecipe) std::printf("recipe:\n%s%s", recipe.c_str(), recipe.back() == '\n' ? "" : "\n");
    else std::printf("recipe: %zu bytes stored (--recipe prints it)\n", recipe.size());
  }
  return kExitOk;
}

}  // namespace

Command addInfoCommand(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  auto showRecipe = std::make_shared<bool>(true);
  auto* cmd = app.add_subcommand("info", "Show the grids, metadata and recipe of a .vdb");
  cmd->add_option("file", *path, "A .vdb file")->required();
  cmd->add_flag("--recipe,!--no-recipe", *showRecipe, "Print the stored recipe (default on)");
  return {cmd, [path, showRecipe]() { return runInfo(*path, *showRecipe); }};
}

}  // namespace vdbake::cli
