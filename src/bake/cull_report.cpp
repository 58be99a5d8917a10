#include "bake/cull_report.h"

#include <cstdio>

namespace vdbake {
namespace {

std::string levelLine(const std::string& what, uint64_t tested, uint64_t culled, uint64_t tiles) {
  char line[256];
  std::snprintf(line, sizeof line, "    %s: %llu bounded, %llu proven empty, %llu constant (tiles)\n", what.c_str(),
                static_cast<unsigned long long>(tested), static_cast<unsigned long long>(culled),
                static_cast<unsigned long long>(tiles));
  return line;
}

}  // namespace

std::string describeCullStats(const CullStats& c) {
  char head[256];
  std::snprintf(head, sizeof head, "  culling: %llu of %llu leaves evaluated (%.1f%% of the domain's voxels skipped)\n",
                static_cast<unsigned long long>(c.leavesKept), static_cast<unsigned long long>(c.leavesTotal),
                c.leavesTotal ? 100.0 * (1.0 - static_cast<double>(c.leavesKept) / static_cast<double>(c.leavesTotal)) : 0.0);
  std::string out = head;
  if (c.leavesActive > 0) {
    std::snprintf(head, sizeof head, "    %llu leaves hold an active voxel: %.2fx as many evaluated\n",
                  static_cast<unsigned long long>(c.leavesActive),
                  static_cast<double>(c.leavesKept) / static_cast<double>(c.leavesActive));
    out += head;
  }
  for (int l = 0; l < kCullLevels; ++l) {
    if (l == kCullLevels - 1) out += levelLine("boxes of 64^3 to 16^3 voxels", c.boxesTested, c.boxesCulled, c.boxesTiled);
    out += levelLine("level " + std::to_string(l) + " (" + std::to_string(kCullNodeVoxels[l]) + "^3 voxel nodes)", c.tested[l],
                     c.culled[l], c.tiles[l]);
  }
  return out;
}

}  // namespace vdbake
