// The bake: evaluates a recipe's program on every leaf of its domain in parallel and assembles
// sparse OpenVDB grids from the leaf buffers.
#pragma once

#include <array>
#include <cstdint>
#include <utility>
#include <vector>
#include <optional>
#include <openvdb/openvdb.h>

#include "bake/culling.h"
#include "recipe/recipe.h"

namespace vdbake {

class Progress;

struct BakeOptions {
  int threads = 0;       ///< 0: all cores
  bool half = false;     ///< mark float grids to be saved as half
  int64_t frame = 0;     ///< frame of an animated recipe (its time is frame / fps)
  bool cull = true;      ///< skip leaves the bounds prove empty (false: evaluate every leaf)
  /// Bake only the voxels of this range (the same voxels as the full bake there); default: all.
  std::optional<VoxelRange> region;
  /// Speed/accuracy levers; default: the recipe's [quality].
  std::optional<Quality> quality;
  Progress* progress = nullptr;
  /// Record every evaluated leaf's pilot roughness (bake/adaptive.h) in BakeResult::leafRoughness:
  /// the accuracy probe scores adaptive settings from it. Costs the halo's block, and a one-sample pass when k > 1.
  bool recordRoughness = false;
  /// > 0, with an adaptive quality: the pilot census. Only every pilotCensusStride-th leaf the
  /// adaptive plan keeps (plan order) is evaluated, and only its pilot and halo: their roughness
  /// lands in BakeResult::leafRoughness, the plan's leaf count in BakeResult::censusPopulation, and
  /// no grid holds a voxel. What the accuracy probe learns the domain's mix of levels from.
  uint64_t pilotCensusStride = 0;
};

struct BakeStats {
  double seconds = 0;            ///< bounds, evaluation and assembly, no file output
  double planSeconds = 0;        ///< the bounds pass: which leaves to evaluate, which nodes are tiles
  double evaluateSeconds = 0;    ///< the parallel leaf loop: fields, thresholds, leaf buffers
  double assembleSeconds = 0;    ///< attaching leaves to trees and pruning
  uint64_t domainVoxels = 0;     ///< voxels of the domain (or of the region)
  uint64_t voxelsEvaluated = 0;  ///< voxels the program ran on (whole leaves)
  uint64_t leavesEvaluated = 0;
  CullStats cull;                ///< what the bounds pass skipped
  uint64_t nonFinite = 0;        ///< NaN/Inf field values (or beyond float) replaced by 0 (policy: never in a grid)
  uint64_t samplesEvaluated = 0; ///< program samples in all (k^3 per voxel; adaptive: per leaf, pilot included)
  /// Adaptive sampling: evaluated leaves by samples per axis (index 1, 2, 4).
  std::array<uint64_t, 5> leavesAtLevel{};
};

struct BakeResult {
  openvdb::GridPtrVec grids;  ///< in recipe order, named, classed and transformed
  BakeStats stats;
  /// With BakeOptions::recordRoughness: (domain leaf index, pilot roughness) of every evaluated leaf.
  std::vector<std::pair<uint64_t, double>> leafRoughness;
  uint64_t censusPopulation = 0;  ///< with BakeOptions::pilotCensusStride: the leaves the plan keeps
};

/// Bakes every grid of `recipe`. Deterministic: the voxels do not depend on the thread count.
BakeResult bake(const Recipe& recipe, const BakeOptions& options);

/// The world transform of a recipe's grids: voxel size, index (0,0,0) at the centre of the
/// domain's first voxel.
openvdb::math::Transform::Ptr domainTransform(const Domain& domain);

}  // namespace vdbake
