// Topology before evaluation: walks the VDB hierarchy top-down over the domain and keeps only
// the leaves whose bounds say some grid can have an active voxel there; nodes where every
// grid's bound is a single exact value become active tiles, never evaluated. A culled bake
// equals the dense bake voxel for voxel (tests check it on every bundled recipe).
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
  uint64_t tiles[kCullLevels] = {};   ///< of those, baked as constant tiles (no voxel evaluated)
  /// The octree boxes between the 128^3 nodes and their leaves (64^3, 32^3, 16^3 voxels).
  uint64_t boxesTested = 0, boxesCulled = 0, boxesTiled = 0;
  uint64_t leavesTotal = 0;           ///< leaves covering the domain
  uint64_t leavesKept = 0;            ///< leaves left to evaluate
  /// Set by the bake once the leaves are evaluated: the leaves (evaluated or in active tiles)
  /// where some grid has an active voxel, the least any culling could keep (0: not known).
  uint64_t leavesActive = 0;
};

/// A node where every grid is either empty or provably one exact value: baked as an active tile
/// of that value in each grid that has one.
struct PlannedTile {
  int level = 0;                ///< index into kCullNodeVoxels
  int64_t origin[3] = {};       ///< first voxel, index space of the domain
  struct Grid {
    bool active = false;        ///< false: the grid is empty here
    double value[3] = {};       ///< the field value of each channel (vector grids: three)
  };
  std::vector<Grid> grids;      ///< per recipe grid
};

struct LeafPlan {
  std::vector<uint64_t> leaves;     ///< indices (x fastest) of the leaves to evaluate, ascending
  std::vector<PlannedTile> tiles;   ///< in walk order (deterministic)
  CullStats stats;
  uint64_t tileVoxels() const;      ///< voxels the tiles cover
};

/// The time a frame's fields see and, for seamless loops, the loop period (0: none).
struct BakeTime {
  double time = 0;
  double loopPeriod = 0;
  double reach = 0;    ///< how far (world) samples lie from voxel centres (supersampling)
  double bandLimitSpacing = 0;  ///< the band limit the fields are sampled with (0: none)
  /// Constant nodes may become tiles: false when a voxel's value blends samples in a way that
  /// need not reproduce a constant exactly (loop cross-fades; k^3 averages unless k is a power
  /// of two, and then only for constants that are floats: see the planner).
  bool tiles = true;
};

/// The BakeTime of `frame` of `recipe` sampled at `quality`.
BakeTime bakeTimeOf(const Recipe& recipe, int64_t frame, const Quality& quality);

/// Voxels [lo, hi] (inclusive, index space of the domain) a bake covers: the whole domain, or
/// the --region sub-box (the same voxels as the full bake there).
struct VoxelRange {
  int64_t lo[3] = {0, 0, 0};
  int64_t hi[3] = {-1, -1, -1};
  static VoxelRange whole(const Domain& d) {
    VoxelRange r;
    for (int a = 0; a < 3; ++a) r.hi[a] = d.dims[a] - 1;
    return r;
  }
  /// Voxels along `axis`: hi - lo + 1, 0 when the range is empty there.
  int64_t extent(int axis) const { return hi[axis] >= lo[axis] ? hi[axis] - lo[axis] + 1 : 0; }
};

/// The voxels whose centres lie in the world box [lo, hi], clamped to the domain; empty
/// (hi < lo on some axis) when they do not meet or a bound is NaN.
VoxelRange voxelsInBox(const Domain& domain, const double lo[3], const double hi[3]);

/// Leaves meeting `range` to evaluate, and constant tiles. With `cull` false, all leaves and no
/// tiles (the dense bake).
LeafPlan planLeaves(const Recipe& recipe, const BakeTime& when, bool cull, const VoxelRange& range);

/// What the bounds say of a range without listing its leaves (--dry-run, farm planning): it
/// refines boxes breadth-first from one box covering the range, stores no leaf list, and stops
/// refining when the next level would bound more than kCountBudget boxes in all; the boxes still
/// undecided then count whole, so the result is an upper bound (exact = false). Counts are
/// doubles: a domain may hold up to 2^81 leaves (integers are exact below 2^53).
struct LeafCount {
  double leavesTotal = 0;  ///< leaves meeting the range
  double leavesKept = 0;   ///< leaves the bounds leave to evaluate (at most this many when !exact)
  double tileVoxels = 0;   ///< voxels of the range in constant boxes (tiles, never evaluated)
  uint64_t boxesBounded = 0;
  bool exact = true;       ///< true: equals planLeaves' count (the bounds are inclusion-monotone)
};

/// Bound evaluations one count may spend (each costs microseconds: about a second in all on
/// the bundled recipes, on two cores).
constexpr uint64_t kCountBudget = uint64_t{1} << 18;

/// Counts what planLeaves(recipe, when, cull, range) would keep, in time and memory bounded by
/// kCountBudget whatever the range's size.
LeafCount countLeaves(const Recipe& recipe, const BakeTime& when, bool cull, const VoxelRange& range);

/// Leaves per axis covering the domain.
void leafDims(const Domain& domain, int64_t out[3]);

}  // namespace vdbake
