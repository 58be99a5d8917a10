#include "cli/text_bake_events.h"

#include "bake/cull_report.h"
#include "bake/memory_estimate.h"
#include "noise/noise.h"

namespace vdbake::cli {

void TextBakeEvents::start(const BakeStart& start) {
  mRecipe = &start.recipe;
  mExpectedError = start.expectedError;
  mLine = std::make_unique<TextProgressSink>("baking " + start.recipe.name);
}

void TextBakeEvents::frame(int64_t, const OutputPaths& paths, const BakeResult& result, const WriteStats& written) {
  const Recipe& recipe = *mRecipe;
  const BakeStats& s = result.stats;
  std::fprintf(mOut, "baked %s: %lld x %lld x %lld voxels (voxel size %g) in %.3f s, %.1f Mvox/s\n",
              recipe.name.c_str(), static_cast<long long>(recipe.domain.dims[0]),
              static_cast<long long>(recipe.domain.dims[1]), static_cast<long long>(recipe.domain.dims[2]),
              recipe.domain.voxelSize, s.seconds,
              s.seconds > 0 ? static_cast<double>(s.domainVoxels) / s.seconds * 1e-6 : 0.0);
  std::fprintf(mOut, "  time: %.3f s bounding, %.3f s evaluating leaves, %.3f s assembling trees (SIMD %s)\n",
              s.planSeconds, s.evaluateSeconds, s.assembleSeconds, noise::activeTarget());
  if (mStats) std::fputs(describeCullStats(s.cull).c_str(), mOut);
  for (const auto& g : result.grids)
    std::fprintf(mOut, "  grid %-12s %-6s %12llu active voxels  %10s in memory\n", g->getName().c_str(),
                g->valueType().c_str(), static_cast<unsigned long long>(g->activeVoxelCount()),
                formatBytes(static_cast<double>(g->memUsage())).c_str());
  std::fprintf(mOut, "  wrote %s (%s) and %zu previews in %.3f s\n", paths.vdb.c_str(),
              formatBytes(static_cast<double>(written.vdbBytes)).c_str(), paths.previews.size() / 2,
              written.seconds);
  if (written.nanovdb) {
    std::fprintf(mOut, "  wrote %s (%s) in %.3f s\n", paths.nvdb.c_str(),
                 formatBytes(static_cast<double>(written.nanovdb->bytes)).c_str(), written.nanovdb->seconds);
    for (const auto& g : written.nanovdb->grids) {
      std::fprintf(mOut, "    %-12s %-6s max error %.3g, RMSE %.3g", g.grid.c_str(), g.stored.c_str(), g.maxError, g.rmse);
      if (g.stored == "fpN") std::fprintf(mOut, " (tolerance %.3g)", g.tolerance);
      std::fprintf(mOut, "\n");
    }
  }
  std::fprintf(mOut, "  expected error: %s\n", mExpectedError.c_str());
  if (s.nonFinite)
    std::fprintf(stderr, "warning: %llu field values were NaN or infinite and were set to 0\n",
                 static_cast<unsigned long long>(s.nonFinite));
}

void TextBakeEvents::usdLayer(const std::string& path, const UsdVolumeLayer& layer) {
  std::fprintf(mOut, "wrote %s: USD Volume %s, %zu field%s, %zu frame%s\n", path.c_str(), usdIdentifier(layer.name).c_str(),
               layer.fields.size(), layer.fields.size() == 1 ? "" : "s", layer.frames.size(), layer.frames.size() == 1 ? "" : "s");
}

void TextBakeEvents::upToDate(int64_t, const OutputPaths& paths) {
  std::fprintf(mOut, "%s is up to date (same recipe, settings and version); --force bakes it again\n", paths.vdb.c_str());
}

}  // namespace vdbake::cli
