#include "bake/culling.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/parallel_for.h>

namespace vdbake {
namespace {

/// Float kernels may exceed double-derived bounds by rounding (the fractal bounds carry the
/// kernels' tolerance; this covers the rest): a box is culled only when its bound stays this far
/// below the threshold.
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
    // nor a thresholded mask is never empty. Then only a constant tile can spare a leaf's
    // evaluation, and leaf-sized tiles are not worth bounding every leaf for (for an all-active
    // fBm that was 4% of the bake; prune() still collapses constant leaves afterwards): only the
    // large nodes are bounded.
    std::vector<bool> cullable(recipe.grids.size(), false);
    for (int g : mOrder) {
      const GridSpec& spec = recipe.grids[g];
      cullable[g] = spec.hasThreshold || (spec.mask >= 0 && cullable[spec.mask]);
      if (!cullable[g]) mBoundLeaves = false;
    }
  }

  LeafPlan run() {
    // The leaves meeting the range; the walk starts at top-level nodes aligned to the domain.
    mPlan.stats.leavesTotal = static_cast<uint64_t>(leavesInRange());
    const int64_t top = spanOf(0);
    for (int64_t z = mFirstLeaf[2] / top * top; z < mEndLeaf[2]; z += top)
      for (int64_t y = mFirstLeaf[1] / top * top; y < mEndLeaf[1]; y += top)
        for (int64_t x = mFirstLeaf[0] / top * top; x < mEndLeaf[0]; x += top) visit(top, {x, y, z}, mPlan);
    // The many leaf-level boxes are bounded in parallel, each internal node's into its own plan;
    // the final sort makes the result independent of the thread count.
    std::vector<LeafPlan> parts(mDeferred.size());
    tbb::parallel_for(size_t(0), mDeferred.size(), [&](size_t i) { visit(spanOf(kCullLevels - 2), mDeferred[i], parts[i]); });
    for (const LeafPlan& part : parts) {
      mPlan.leaves.insert(mPlan.leaves.end(), part.leaves.begin(), part.leaves.end());
      mPlan.tiles.insert(mPlan.tiles.end(), part.tiles.begin(), part.tiles.end());
      for (int l = 0; l < kCullLevels; ++l) {
        mPlan.stats.tested[l] += part.stats.tested[l];
        mPlan.stats.culled[l] += part.stats.culled[l];
        mPlan.stats.tiles[l] += part.stats.tiles[l];
      }
      mPlan.stats.boxesTested += part.stats.boxesTested;
      mPlan.stats.boxesCulled += part.stats.boxesCulled;
      mPlan.stats.boxesTiled += part.stats.boxesTiled;
    }
    std::sort(mPlan.leaves.begin(), mPlan.leaves.end());
    mPlan.stats.leavesKept = mPlan.leaves.size();
    return std::move(mPlan);
  }

  /// Breadth-first over an octree of boxes aligned to the domain's origin, so every box of 512,
  /// 16 or 1 leaves is a VDB node as in run(), and a verdict on a larger box holds for each node
  /// inside it (inclusion-monotone bounds): the leaves kept are run()'s whenever the budget
  /// suffices. Without leaf bounds (mBoundLeaves false) the walk stops at 16 leaves, as run()'s.
  LeafCount count() {
    LeafCount c;
    c.leavesTotal = leavesInRange();
    if (c.leavesTotal == 0) return c;
    if (!mCull) {
      c.leavesKept = c.leavesTotal;
      return c;
    }
    int64_t span = spanOf(0);  // at least a top-level node, so the walk meets every node size
    for (int a = 0; a < 3; ++a)
      while (span < mEndLeaf[a]) span *= 2;
    const int64_t minSpan = mBoundLeaves ? 1 : spanOf(kCullLevels - 2);
    std::vector<std::array<int64_t, 3>> boxes = {{0, 0, 0}};
    uint64_t budget = kCountBudget;
    while (!boxes.empty()) {
      if (boxes.size() > budget) {  // undecided: every leaf may be kept
        c.exact = false;
        for (const auto& b : boxes) c.leavesKept += clippedLeaves(span, b);
        break;
      }
      budget -= boxes.size();
      c.boxesBounded += boxes.size();
      std::vector<Verdict> verdicts(boxes.size());
      tbb::parallel_for(size_t(0), boxes.size(), [&](size_t i) {
        std::array<int64_t, 3> first, end;
        clip(span, boxes[i], first, end);
        PlannedTile tile;
        verdicts[i] = classify(span, boxes[i], first, end, tile);
      });
      std::vector<std::array<int64_t, 3>> undecided;
      for (size_t i = 0; i < boxes.size(); ++i) {
        if (verdicts[i] == Verdict::kTile) c.tileVoxels += clippedLeaves(span, boxes[i]) * 512.0;
        else if (verdicts[i] == Verdict::kEvaluate) undecided.push_back(boxes[i]);
      }
      if (span == minSpan) {  // no smaller box is bounded: the undecided leaves are kept
        for (const auto& b : undecided) c.leavesKept += clippedLeaves(span, b);
        break;
      }
      if (undecided.size() * 8 > budget) {  // the children would not fit the budget
        c.exact = false;
        for (const auto& b : undecided) c.leavesKept += clippedLeaves(span, b);
        break;
      }
      boxes.clear();
      const int64_t half = span / 2;
      for (const auto& b : undecided)
        for (int64_t z = 0; z < 2; ++z)
          for (int64_t y = 0; y < 2; ++y)
            for (int64_t x = 0; x < 2; ++x) {
              const std::array<int64_t, 3> child = {b[0] + x * half, b[1] + y * half, b[2] + z * half};
              if (clippedLeaves(half, child) > 0) boxes.push_back(child);
            }
      span = half;
    }
    return c;
  }

 private:
  /// Sets the leaves meeting the range, [mFirstLeaf, mEndLeaf), and returns their number.
  double leavesInRange() {
    const int64_t leaf = kCullNodeVoxels[kCullLevels - 1];
    double n = 1;
    for (int a = 0; a < 3; ++a) {
      mFirstLeaf[a] = mRange.lo[a] / leaf;
      mEndLeaf[a] = mRange.hi[a] < mRange.lo[a] ? mFirstLeaf[a] : mRange.hi[a] / leaf + 1;
      n *= static_cast<double>(mEndLeaf[a] - mFirstLeaf[a]);
    }
    return n;
  }

  /// The leaves [first, end) of the box of span^3 leaves at `leaf` that meet the range.
  void clip(int64_t span, const std::array<int64_t, 3>& leaf, std::array<int64_t, 3>& first,
            std::array<int64_t, 3>& end) const {
    for (int a = 0; a < 3; ++a) {
      first[a] = std::max(leaf[a], mFirstLeaf[a]);
      end[a] = std::max(first[a], std::min(leaf[a] + span, mEndLeaf[a]));
    }
  }
  double clippedLeaves(int64_t span, const std::array<int64_t, 3>& leaf) const {
    std::array<int64_t, 3> first, end;
    clip(span, leaf, first, end);
    return static_cast<double>(end[0] - first[0]) * static_cast<double>(end[1] - first[1]) *
           static_cast<double>(end[2] - first[2]);
  }

  /// Leaves per axis of the VDB node at each level (512, 16, 1).
  static int64_t spanOf(int level) { return kCullNodeVoxels[level] / kCullNodeVoxels[kCullLevels - 1]; }

  /// The box of span^3 leaves whose first leaf is `leaf` (leaf coordinates), into `plan`. Spans
  /// are the VDB node sizes and, inside a 128^3 node, the octree boxes between it and its leaves
  /// (64^3, 32^3, 16^3 voxels): empty space far from a surface is proven empty a few large boxes
  /// at a time instead of leaf by leaf (on the sparse benchmark that bounds ~1/4 of the boxes).
  /// Surviving 128^3 nodes are deferred when `plan` is the main one (see run()).
  void visit(int64_t span, const std::array<int64_t, 3>& leaf, LeafPlan& plan) const {
    std::array<int64_t, 3> first, end;
    for (int a = 0; a < 3; ++a) {
      first[a] = std::max(leaf[a], mFirstLeaf[a]);
      end[a] = std::min(leaf[a] + span, mEndLeaf[a]);
      if (first[a] >= end[a]) return;  // outside the range
    }
    if (span == spanOf(kCullLevels - 2) && &plan == &mPlan) {
      mDeferred.push_back(leaf);
      return;
    }
    int level = -1;  // the VDB level of this box, or -1 for an octree box between levels
    for (int l = 0; l < kCullLevels; ++l)
      if (span == spanOf(l)) level = l;
    if (mCull && (mBoundLeaves || span > 1)) {
      CullStats& c = plan.stats;
      ++(level >= 0 ? c.tested[level] : c.boxesTested);
      PlannedTile tile;
      const Verdict verdict = classify(span, leaf, first, end, tile);
      if (verdict == Verdict::kEmpty) {
        ++(level >= 0 ? c.culled[level] : c.boxesCulled);
        return;
      }
      if (verdict == Verdict::kTile) {
        ++(level >= 0 ? c.tiles[level] : c.boxesTiled);
        addTiles(std::move(tile), span, level, leaf, plan);
        return;
      }
    }
    if (span == 1) {
      plan.leaves.push_back(static_cast<uint64_t>((leaf[2] * mLeafDims[1] + leaf[1]) * mLeafDims[0] + leaf[0]));
      return;
    }
    // Children are aligned to the parent's grid; visit() clips them to the range.
    const int64_t child = span > spanOf(kCullLevels - 2) ? spanOf(kCullLevels - 2) : mBoundLeaves ? span / 2 : 1;
    for (int64_t z = leaf[2]; z < end[2]; z += child)
      for (int64_t y = leaf[1]; y < end[1]; y += child)
        for (int64_t x = leaf[0]; x < end[0]; x += child) visit(child, {x, y, z}, plan);
  }

  /// A constant box as tiles: one VDB tile for a node, leaf-sized tiles for an octree box.
  static void addTiles(PlannedTile tile, int64_t span, int level, const std::array<int64_t, 3>& leaf, LeafPlan& plan) {
    const int64_t leafVoxels = kCullNodeVoxels[kCullLevels - 1];
    tile.level = level >= 0 ? level : kCullLevels - 1;
    const int64_t step = level >= 0 ? span : 1;
    for (int64_t z = 0; z < span; z += step)
      for (int64_t y = 0; y < span; y += step)
        for (int64_t x = 0; x < span; x += step) {
          tile.origin[0] = (leaf[0] + x) * leafVoxels;
          tile.origin[1] = (leaf[1] + y) * leafVoxels;
          tile.origin[2] = (leaf[2] + z) * leafVoxels;
          plan.tiles.push_back(tile);
        }
  }

  enum class Verdict { kEmpty, kTile, kEvaluate };

  /// What the bounds say of the box of span^3 leaves at `leaf` (covering leaves [first, end)
  /// of the range): every grid empty; every grid empty or one exact value (a tile: the values
  /// into `tile`); or some grid must be evaluated.
  Verdict classify(int64_t span, const std::array<int64_t, 3>& leaf, const std::array<int64_t, 3>& first,
                   const std::array<int64_t, 3>& end, PlannedTile& tile) const {
    const Domain& d = mRecipe.domain;
    field::BoundsContext box;
    for (int a = 0; a < 3; ++a) {
      // The voxel centres inside the node and the domain: the only points ever sampled.
      const int64_t i0 = std::max(first[a] * kCullNodeVoxels[kCullLevels - 1], mRange.lo[a]);
      const int64_t i1 = std::min(end[a] * kCullNodeVoxels[kCullLevels - 1] - 1, mRange.hi[a]);
      box.lo[a] = d.voxelCentre(a, i0) - mWhen.reach;
      box.hi[a] = d.voxelCentre(a, i1) + mWhen.reach;
    }
    box.bandLimitSpacing = mWhen.bandLimitSpacing;
    // A tile stands for every voxel of the node, so the node must lie wholly inside the range.
    bool whole = mWhen.tiles;
    const int64_t voxels = span * kCullNodeVoxels[kCullLevels - 1];
    for (int a = 0; a < 3; ++a) {
      const int64_t lo = leaf[a] * kCullNodeVoxels[kCullLevels - 1];
      whole = whole && lo >= mRange.lo[a] && lo + voxels - 1 <= mRange.hi[a];
    }
    // The cheap bounds first: they decide most boxes (all the far-away ones). Only a box they
    // leave to evaluate is bounded again, tightly (BoundsContext::tight), at several times the
    // cost: on recipes/bench/sparse.toml that spares the tight bound for ~45% of the boxes.
    const Verdict cheap = verdictOf(boundsOf(box), whole, tile);
    if (cheap != Verdict::kEvaluate) return cheap;
    box.tight = true;
    return verdictOf(boundsOf(box), whole, tile);
  }

  /// Every field's bounds over `box` at the bake's time (both moments of a loop).
  std::vector<field::Interval> boundsOf(field::BoundsContext box) const {
    box.time = mWhen.time;
    std::vector<field::Interval> bounds = mRecipe.program->bounds(box);
    if (mWhen.loopPeriod > 0) {  // a loop blends two moments: either one's values may show
      box.time = mWhen.time - mWhen.loopPeriod;
      const std::vector<field::Interval> earlier = mRecipe.program->bounds(box);
      for (size_t i = 0; i < bounds.size(); ++i) bounds[i] = field::hull(bounds[i], earlier[i]);
    }
    return bounds;
  }

  /// classify()'s verdict from the fields' bounds; `whole`: the box lies wholly in the range.
  Verdict verdictOf(const std::vector<field::Interval>& bounds, bool whole, PlannedTile& tile) const {
    tile.grids.assign(mRecipe.grids.size(), {});
    std::vector<bool> empty(mRecipe.grids.size(), false);
    bool anyActive = false;
    for (int g : mOrder) {
      const GridSpec& spec = mRecipe.grids[g];
      const field::Interval& v = bounds[spec.field];
      const bool masked = spec.mask >= 0;
      if ((masked && empty[spec.mask]) ||
          (spec.hasThreshold && v.hi < spec.threshold - cullMargin(spec.threshold))) {
        empty[g] = true;
        continue;
      }
      PlannedTile::Grid& t = tile.grids[g];
      if (!whole || (masked && !tile.grids[spec.mask].active) || !exactValues(spec, bounds, mWhen.reach > 0, t.value))
        return Verdict::kEvaluate;
      // Every voxel has exactly this value: the threshold decides for all of them at once,
      // on the float the grid would store (as the leaf loop does).
      if (spec.hasThreshold && !(static_cast<float>(t.value[0]) >= spec.threshold)) {
        empty[g] = true;
        continue;
      }
      t.active = anyActive = true;
    }
    return anyActive ? Verdict::kTile : Verdict::kEmpty;
  }

  /// The single value of each channel of `spec` when its bounds pin every channel to one
  /// finite float-representable value; false otherwise. With supersampling (`averaged`) the
  /// value must be a float itself: then every partial sum of the 2^3 or 4^3 equal weighted
  /// samples (multiples of v / k^3, at most 24 + 6 significant bits) is exact in double and the
  /// average reproduces it bit for bit.
  static bool exactValues(const GridSpec& spec, const std::vector<field::Interval>& bounds, bool averaged,
                          double out[3]) {
    const int channels = spec.kind == GridKind::kVector ? 3 : 1;
    for (int c = 0; c < channels; ++c) {
      const field::Interval& v = bounds[channels == 3 ? spec.vector[c] : spec.field];
      if (!(v.lo == v.hi) || !(std::fabs(v.lo) <= std::numeric_limits<float>::max())) return false;
      if (averaged && static_cast<double>(static_cast<float>(v.lo)) != v.lo) return false;
      out[c] = v.lo;
    }
    return true;
  }

  const Recipe& mRecipe;
  BakeTime mWhen;
  bool mCull;
  bool mBoundLeaves = true;  ///< bound leaf-sized nodes too (false when none could be culled)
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

uint64_t LeafPlan::tileVoxels() const {
  uint64_t voxels = 0;
  for (const PlannedTile& t : tiles) voxels += static_cast<uint64_t>(kCullNodeVoxels[t.level] * kCullNodeVoxels[t.level] * kCullNodeVoxels[t.level]);
  return voxels;
}

BakeTime bakeTimeOf(const Recipe& recipe, int64_t frame, const Quality& quality) {
  BakeTime when;
  const Animation& a = recipe.animation;
  if (a.enabled) {
    when.time = a.timeOf(frame);
    if (a.loop) when.loopPeriod = a.period();
  }
  const int k = quality.supersample;
  when.reach = k > 1 ? 0.5 * recipe.domain.voxelSize : 0.0;
  when.bandLimitSpacing = quality.bandLimit ? recipe.domain.voxelSize * quality.bandScale / k : 0.0;
  when.tiles = when.loopPeriod <= 0 && (k & (k - 1)) == 0;
  return when;
}

LeafPlan planLeaves(const Recipe& recipe, const BakeTime& when, bool cull, const VoxelRange& range) {
  return Planner(recipe, when, cull, range).run();
}

LeafCount countLeaves(const Recipe& recipe, const BakeTime& when, bool cull, const VoxelRange& range) {
  return Planner(recipe, when, cull, range).count();
}

VoxelRange voxelsInBox(const Domain& d, const double lo[3], const double hi[3]) {
  VoxelRange r;
  for (int a = 0; a < 3; ++a) {
    // The inverse of Domain::voxelCentre: voxel i's centre is min + (i + 0.5) voxelSize.
    const double first = std::ceil((lo[a] - d.min[a]) / d.voxelSize - 0.5);
    const double last = std::floor((hi[a] - d.min[a]) / d.voxelSize - 0.5);
    if (std::isnan(first) || std::isnan(last)) return VoxelRange();  // NaN would pass std::clamp
    r.lo[a] = static_cast<int64_t>(std::clamp(first, 0.0, static_cast<double>(d.dims[a])));
    r.hi[a] = static_cast<int64_t>(std::clamp(last, -1.0, static_cast<double>(d.dims[a] - 1)));
  }
  return r;
}

}  // namespace vdbake
