#include "bake/culling.h"

#include <algorithm>
#include <cmath>

namespace vdbake {
namespace {

/// Float kernels may exceed their double-derived bounds by rounding; a box is culled only when
/// its bound stays this far below the threshold.
double cullMargin(double threshold) { return 1e-5 * std::max(1.0, std::fabs(threshold)); }

class Planner {
 public:
  Planner(const Recipe& recipe, const BakeTime& when) : mRecipe(recipe), mWhen(when) {
    leafDims(recipe.domain, mLeafDims);
    // Grids that others mask by come first (as in the baker), so a mask's verdict is known.
    for (int pass = 0; pass < 2; ++pass)
      for (size_t g = 0; g < recipe.grids.size(); ++g)
        if ((recipe.grids[g].mask < 0) == (pass == 0)) mOrder.push_back(static_cast<int>(g));
  }

  LeafPlan run() {
    mPlan.stats.leavesTotal = static_cast<uint64_t>(mLeafDims[0] * mLeafDims[1] * mLeafDims[2]);
    const int64_t top = kCullNodeVoxels[0] / kCullNodeVoxels[kCullLevels - 1];
    for (int64_t z = 0; z < mLeafDims[2]; z += top)
      for (int64_t y = 0; y < mLeafDims[1]; y += top)
        for (int64_t x = 0; x < mLeafDims[0]; x += top) visit(0, {x, y, z});
    std::sort(mPlan.leaves.begin(), mPlan.leaves.end());
    mPlan.stats.leavesKept = mPlan.leaves.size();
    return std::move(mPlan);
  }

 private:
  /// Node at `level` whose first leaf is `leaf` (leaf coordinates).
  void visit(int level, const std::array<int64_t, 3>& leaf) {
    const int64_t span = kCullNodeVoxels[level] / kCullNodeVoxels[kCullLevels - 1];  // leaves per axis
    std::array<int64_t, 3> end;
    for (int a = 0; a < 3; ++a) end[a] = std::min(leaf[a] + span, mLeafDims[a]);
    ++mPlan.stats.tested[level];
    if (provenEmpty(leaf, end)) {
      ++mPlan.stats.culled[level];
      return;
    }
    if (level == kCullLevels - 1) {
      mPlan.leaves.push_back(static_cast<uint64_t>((leaf[2] * mLeafDims[1] + leaf[1]) * mLeafDims[0] + leaf[0]));
      return;
    }
    const int64_t child = kCullNodeVoxels[level + 1] / kCullNodeVoxels[kCullLevels - 1];
    for (int64_t z = leaf[2]; z < end[2]; z += child)
      for (int64_t y = leaf[1]; y < end[1]; y += child)
        for (int64_t x = leaf[0]; x < end[0]; x += child) visit(level + 1, {x, y, z});
  }

  /// True when no grid can have an active voxel in leaves [first, end): every grid either has a
  /// threshold its field's upper bound stays below, or is masked by such a grid.
  bool provenEmpty(const std::array<int64_t, 3>& first, const std::array<int64_t, 3>& end) const {
    const Domain& d = mRecipe.domain;
    field::BoundsContext box;
    for (int a = 0; a < 3; ++a) {
      // The voxel centres inside the node and the domain: the only points ever sampled.
      const int64_t i0 = first[a] * kCullNodeVoxels[kCullLevels - 1];
      const int64_t i1 = std::min(end[a] * kCullNodeVoxels[kCullLevels - 1], d.dims[a]) - 1;
      box.lo[a] = d.min[a] + (static_cast<double>(i0) + 0.5) * d.voxelSize;
      box.hi[a] = d.min[a] + (static_cast<double>(i1) + 0.5) * d.voxelSize;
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
  int64_t mLeafDims[3];
  std::vector<int> mOrder;
  LeafPlan mPlan;
};

}  // namespace

void leafDims(const Domain& domain, int64_t out[3]) {
  for (int a = 0; a < 3; ++a) out[a] = (domain.dims[a] + kCullNodeVoxels[kCullLevels - 1] - 1) / kCullNodeVoxels[kCullLevels - 1];
}

LeafPlan planLeaves(const Recipe& recipe, const BakeTime& when, bool cull) {
  if (cull) return Planner(recipe, when).run();
  LeafPlan plan;
  int64_t dims[3];
  leafDims(recipe.domain, dims);
  plan.stats.leavesTotal = static_cast<uint64_t>(dims[0] * dims[1] * dims[2]);
  plan.stats.leavesKept = plan.stats.leavesTotal;
  plan.leaves.resize(plan.stats.leavesTotal);
  for (uint64_t i = 0; i < plan.leaves.size(); ++i) plan.leaves[i] = i;
  return plan;
}

}  // namespace vdbake
