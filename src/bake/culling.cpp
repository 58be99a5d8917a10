#include "bake/culling.h"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>

namespace vdbake {
namespace {

/// Float kernels may exceed their double-derived bounds by rounding; a box is culled only when
/// its bound stays this far below the threshold.
double cullMargin(double threshold) { return 1e-5 * std::max(1.0, std::fabs(threshold)); }

class Planner {
 public:
  Planner(const Recipe& recipe, const BakeTime& when, bool cull, const VoxelRange& range)
      : mRecipe(recipe), mWhen(when), mCull(cull), mRange(range) {
    leafDims(recipe.domain, mLeafDims);
    // Grids that others mask by come first (as in the baker), so a mask's verdict is known.
    for (int pass = 0; pass < 2; ++pass)
      for (size_t g = 0; g < recipe.grids.size(); ++g)
        if ((recipe.grids[g].mask < 0) == (pass == 0)) mOrder.push_back(static_cast<int>(g));
    // A box is culled only when every grid is empty there, and a grid with neither a threshold
    // nor a thresholded mask is never empty: then no bound can cull anything, so none is computed
    // (for an all-active fBm the bounds pass was 4% of the bake).
    std::vector<bool> cullable(recipe.grids.size(), false);
    for (int g : mOrder) {
      const GridSpec& spec = recipe.grids[g];
      cullable[g] = spec.hasThreshold || (spec.mask >= 0 && cullable[spec.mask]);
      if (!cullable[g]) mCull = false;
    }
  }

  LeafPlan run() {
    // The leaves meeting the range; the walk starts at top-level nodes aligned to the domain.
    const int64_t leaf = kCullNodeVoxels[kCullLevels - 1];
    for (int a = 0; a < 3; ++a) {
      mFirstLeaf[a] = mRange.lo[a] / leaf;
      mEndLeaf[a] = mRange.hi[a] < mRange.lo[a] ? mFirstLeaf[a] : mRange.hi[a] / leaf + 1;
    }
    mPlan.stats.leavesTotal = static_cast<uint64_t>((mEndLeaf[0] - mFirstLeaf[0]) * (mEndLeaf[1] - mFirstLeaf[1]) *
                                                    (mEndLeaf[2] - mFirstLeaf[2]));
    const int64_t top = kCullNodeVoxels[0] / leaf;
    for (int64_t z = mFirstLeaf[2] / top * top; z < mEndLeaf[2]; z += top)
      for (int64_t y = mFirstLeaf[1] / top * top; y < mEndLeaf[1]; y += top)
        for (int64_t x = mFirstLeaf[0] / top * top; x < mEndLeaf[0]; x += top) visit(0, {x, y, z}, mPlan);
    // The many leaf-level boxes are bounded in parallel, each internal node's into its own plan;
    // the final sort makes the result independent of the thread count.
    std::vector<LeafPlan> parts(mDeferred.size());
    tbb::parallel_for(size_t(0), mDeferred.size(), [&](size_t i) { visit(kCullLevels - 2, mDeferred[i], parts[i]); });
    for (const LeafPlan& part : parts) {
      mPlan.leaves.insert(mPlan.leaves.end(), part.leaves.begin(), part.leaves.end());
      for (int l = 0; l < kCullLevels; ++l) {
        mPlan.stats.tested[l] += part.stats.tested[l];
        mPlan.stats.culled[l] += part.stats.culled[l];
      }
    }
    std::sort(mPlan.leaves.begin(), mPlan.leaves.end());
    mPlan.stats.leavesKept = mPlan.leaves.size();
    return std::move(mPlan);
  }

 private:
  /// Node at `level` whose first leaf is `leaf` (leaf coordinates), into `plan`. Surviving
  /// nodes just above the leaves are deferred when `plan` is the main one (see run()).
  void visit(int level, const std::array<int64_t, 3>& leaf, LeafPlan& plan) const {
    const int64_t span = kCullNodeVoxels[level] / kCullNodeVoxels[kCullLevels - 1];  // leaves per axis
    std::array<int64_t, 3> first, end;
    for (int a = 0; a < 3; ++a) {
      first[a] = std::max(leaf[a], mFirstLeaf[a]);
      end[a] = std::min(leaf[a] + span, mEndLeaf[a]);
      if (first[a] >= end[a]) return;  // outside the range
    }
    if (level == kCullLevels - 2 && &plan == &mPlan) {
      mDeferred.push_back(leaf);
      return;
    }
    if (mCull) {
      ++plan.stats.tested[level];
      if (provenEmpty(first, end)) {
        ++plan.stats.culled[level];
        return;
      }
    }
    if (level == kCullLevels - 1) {
      plan.leaves.push_back(static_cast<uint64_t>((leaf[2] * mLeafDims[1] + leaf[1]) * mLeafDims[0] + leaf[0]));
      return;
    }
    // Children are aligned to the parent's grid; visit() clips them to the range.
    const int64_t child = kCullNodeVoxels[level + 1] / kCullNodeVoxels[kCullLevels - 1];
    for (int64_t z = leaf[2]; z < end[2]; z += child)
      for (int64_t y = leaf[1]; y < end[1]; y += child)
        for (int64_t x = leaf[0]; x < end[0]; x += child) visit(level + 1, {x, y, z}, plan);
  }

  /// True when no grid can have an active voxel in leaves [first, end): every grid either has a
  /// threshold its field's upper bound stays below, or is masked by such a grid.
  bool provenEmpty(const std::array<int64_t, 3>& first, const std::array<int64_t, 3>& end) const {
    const Domain& d = mRecipe.domain;
    field::BoundsContext box;
    for (int a = 0; a < 3; ++a) {
      // The voxel centres inside the node and the domain: the only points ever sampled.
      const int64_t i0 = std::max(first[a] * kCullNodeVoxels[kCullLevels - 1], mRange.lo[a]);
      const int64_t i1 = std::min(end[a] * kCullNodeVoxels[kCullLevels - 1] - 1, mRange.hi[a]);
      box.lo[a] = d.min[a] + (static_cast<double>(i0) + 0.5) * d.voxelSize - mWhen.reach;
      box.hi[a] = d.min[a] + (static_cast<double>(i1) + 0.5) * d.voxelSize + mWhen.reach;
    }
    box.time = mWhen.time;
    std::vector<field::Interval> bounds = mRecipe.program->bounds(box);
    if (mWhen.loopPeriod > 0) {  // a loop blends two moments: either one's values may show
      box.time = mWhen.time - mWhen.loopPeriod;
      const std::vector<field::Interval> earlier = mRecipe.program->bounds(box);
      for (size_t i = 0; i < bounds.size(); ++i) bounds[i] = field::hull(bounds[i], earlier[i]);
    }
    std::vector<bool> empty(mRecipe.grids.size(), false);
    for (int g : mOrder) {
      const GridSpec& spec = mRecipe.grids[g];
      const field::Interval& v = bounds[spec.field];
      empty[g] = (spec.mask >= 0 && empty[spec.mask]) ||
                 (spec.hasThreshold && v.hi < spec.threshold - cullMargin(spec.threshold));
      if (!empty[g]) return false;
    }
    return true;
  }

  const Recipe& mRecipe;
  BakeTime mWhen;
  bool mCull;
  VoxelRange mRange;
  int64_t mLeafDims[3];
  int64_t mFirstLeaf[3], mEndLeaf[3];
  mutable std::vector<std::array<int64_t, 3>> mDeferred;  ///< level-1 nodes left for the parallel pass
  std::vector<int> mOrder;
  LeafPlan mPlan;
};

}  // namespace

void leafDims(const Domain& domain, int64_t out[3]) {
  for (int a = 0; a < 3; ++a) out[a] = (domain.dims[a] + kCullNodeVoxels[kCullLevels - 1] - 1) / kCullNodeVoxels[kCullLevels - 1];
}

LeafPlan planLeaves(const Recipe& recipe, const BakeTime& when, bool cull, const VoxelRange& range) {
  return Planner(recipe, when, cull, range).run();
}

VoxelRange voxelsInBox(const Domain& d, const double lo[3], const double hi[3]) {
  VoxelRange r;
  for (int a = 0; a < 3; ++a) {
    // Voxel i's centre is min + (i + 0.5) voxelSize.
    const double first = std::ceil((lo[a] - d.min[a]) / d.voxelSize - 0.5);
    const double last = std::floor((hi[a] - d.min[a]) / d.voxelSize - 0.5);
    r.lo[a] = static_cast<int64_t>(std::clamp(first, 0.0, static_cast<double>(d.dims[a])));
    r.hi[a] = static_cast<int64_t>(std::clamp(last, -1.0, static_cast<double>(d.dims[a] - 1)));
  }
  return r;
}

}  // namespace vdbake
