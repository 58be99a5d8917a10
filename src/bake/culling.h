// Topology before evaluation: walks the VDB hierarchy top-down over the domain and keeps only
// the leaves whose bounds say some grid can have an active voxel there. A culled bake equals
// the dense bake voxel for voxel (tests check it on every bundled recipe).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "recipe/recipe.h"

namespace vdbake {

/// Node sizes of the walk, in voxels: OpenVDB's default tree (5, 4, 3) has internal nodes of
/// 4096 and 128 voxels and leaves of 8.
constexpr int kCullLevels = 3;
constexpr int64_t kCullNodeVoxels[kCullLevels] = {4096, 128, 8};

struct CullStats {
  uint64_t tested[kCullLevels] = {};  ///< boxes whose bounds were evaluated, per level
  uint64_t culled[kCullLevels] = {};  ///< of those, proven empty for every grid
  uint64_t leavesTotal = 0;           ///< leaves covering the domain
  uint64_t leavesKept = 0;            ///< leaves left to evaluate
};

struct LeafPlan {
  std::vector<uint64_t> leaves;  ///< indices (x fastest) of the leaves to evaluate, ascending
  CullStats stats;
};

/// The time a frame's fields see and, for seamless loops, the loop period (0: none).
struct BakeTime {
  double time = 0;
  double loopPeriod = 0;
};

/// Leaves of the domain to evaluate. With `cull` false, all of them (the dense bake).
LeafPlan planLeaves(const Recipe& recipe, const BakeTime& when, bool cull);

/// Leaves per axis covering the domain.
void leafDims(const Domain& domain, int64_t out[3]);

}  // namespace vdbake
