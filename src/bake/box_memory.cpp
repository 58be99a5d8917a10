#include "bake/box_memory.h"

#include <algorithm>

#include "bake/memory_estimate.h"

namespace vdbake {

uint64_t estimateBoxBytes(const Recipe& recipe, const VoxelRange& range) {
  // Per-leaf cost is the whole-domain rule's, so both estimates move together.
  const int64_t leaf = kCullNodeVoxels[kCullLevels - 1];
  long double domainLeaves = 1, boxLeaves = 1;
  for (int a = 0; a < 3; ++a) {
    domainLeaves *= static_cast<long double>((recipe.domain.dims[a] + leaf - 1) / leaf);
    const int64_t first = range.lo[a] / leaf;
    const int64_t end = range.hi[a] < range.lo[a] ? first : range.hi[a] / leaf + 1;
    boxLeaves *= static_cast<long double>(std::max<int64_t>(0, end - first));
  }
  const uint64_t whole = estimateBakeBytes(recipe);
  if (domainLeaves <= 0 || whole == UINT64_MAX) return whole;
  return static_cast<uint64_t>(static_cast<long double>(whole) * (boxLeaves / domainLeaves));
}

}  // namespace vdbake
