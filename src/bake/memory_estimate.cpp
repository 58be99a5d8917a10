#include "bake/memory_estimate.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "field/block.h"

namespace vdbake {

double bakeBytesPerLeaf(const Recipe& recipe) {
  double perLeaf = 0;
  for (const auto& g : recipe.grids) {
    const double valueBytes = static_cast<double>(gridValueBytes(g.kind));
    // Values, the value mask, origin and buffer bookkeeping, and the assembly slot pointer.
    perLeaf += static_cast<double>(field::kBlockSize) * valueBytes + 64.0 + 32.0 + 16.0;
  }
  return perLeaf;
}

uint64_t estimateBakeBytes(const Recipe& recipe) { return estimateBakeBytes(recipe, VoxelRange::whole(recipe.domain)); }

double rangeLeaves(const VoxelRange& range) {
  double leaves = 1;
  for (int a = 0; a < 3; ++a)
    leaves *= range.hi[a] < range.lo[a] ? 0.0 : static_cast<double>(range.hi[a] / field::kBlockDim - range.lo[a] / field::kBlockDim + 1);
  return leaves;
}

uint64_t estimateBakeBytes(const Recipe& recipe, const VoxelRange& range) {
  const double bytes = rangeLeaves(range) * bakeBytesPerLeaf(recipe);
  return bytes >= 1.8e19 ? UINT64_MAX : static_cast<uint64_t>(bytes);
}

BoundsEstimate estimateFromBounds(const Recipe& recipe, const VoxelRange& range, const LeafCount& count, bool half) {
  BoundsEstimate e;
  double voxels = 1;  // a double: dry runs take domains whose voxels overflow 64 bits
  for (int a = 0; a < 3; ++a) voxels *= static_cast<double>(range.extent(a));
  e.activeVoxels = std::min(count.leavesKept * static_cast<double>(field::kBlockSize) + count.tileVoxels, voxels);
  for (const auto& g : recipe.grids)
    e.fileBytes += e.activeVoxels * static_cast<double>(gridValueBytes(g.kind)) * (half ? 0.5 : 1.0);
  e.memoryBytes = count.leavesKept * bakeBytesPerLeaf(recipe);
  return e;
}

uint64_t defaultMemoryLimit() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long pageSize = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || pageSize <= 0) return uint64_t{8} << 30;
  return static_cast<uint64_t>(static_cast<double>(pages) * static_cast<double>(pageSize) * 0.8);
}

bool parseByteSize(const std::string& text, uint64_t* bytes) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || !(v >= 0) || !std::isfinite(v)) return false;
  double scale = 1;
  const std::string unit(end);
  if (unit == "" || unit == "B") scale = 1;
  else if (unit == "K" || unit == "KB") scale = 1024.0;
  else if (unit == "M" || unit == "MB") scale = 1024.0 * 1024.0;
  else if (unit == "G" || unit == "GB") scale = 1024.0 * 1024.0 * 1024.0;
  else if (unit == "T" || unit == "TB") scale = 1024.0 * 1024.0 * 1024.0 * 1024.0;
  else return false;
  const double b = v * scale;
  if (b >= 1.8e19) return false;
  *bytes = static_cast<uint64_t>(b);
  return true;
}

std::string formatBytes(double bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (bytes >= 1024.0 && u < 6) {
    bytes /= 1024.0;
    ++u;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.1f %s", bytes, units[u]);
  return buf;
}

}  // namespace vdbake
