// Where the accuracy probe looks: a few small boxes spread over the part of the domain the bounds
// pass (planLeaves) finds non-empty, at a few frames, each weighted by the share of that part it
// stands for, so the probe's squared errors scale to an estimate for the whole domain. A pure
// function of the recipe, the frames and the voxel budget: no timing, no randomness.
#pragma once

#include <cstdint>
#include <vector>

#include "bake/culling.h"
#include "recipe/recipe.h"

namespace vdbake {

struct ProbeBox {
  int64_t frame = 0;
  VoxelRange range;   ///< voxels of one block (edge^3, clipped to the domain)
  double weight = 1;  ///< non-empty blocks of its frame this box stands for (its SSE is scaled by it)
};

struct ProbePlan {
  int edge = 16;                         ///< box edge in voxels (16, or 8 when the budget binds)
  std::vector<int64_t> frames;           ///< the frames probed (at most 3: first, middle, last)
  std::vector<uint64_t> nonEmptyBlocks;  ///< per probed frame: blocks of edge^3 some plan keeps
  std::vector<ProbeBox> boxes;           ///< grouped by frame, in frames order
  uint64_t voxels = 0;                   ///< voxels of all boxes
  bool shrunk = false;                   ///< the budget made the boxes smaller or fewer than the ideal
};

/// The ideal probe: kProbeBoxes boxes of 16^3 per frame; under the budget, boxes of 8^3, between
/// kMinProbeBoxes and kMaxSmallBoxes per frame.
constexpr int kProbeBoxes = 8;
constexpr int kMinProbeBoxes = 4;
constexpr int kMaxSmallBoxes = 16;

/// The frames of `frames` a sequence is probed at: all when three or fewer, else first, middle, last.
std::vector<int64_t> probeFrames(const std::vector<int64_t>& frames);

/// Plans the probe of `recipe` at `frames` (probeFrames picks from them). A block counts as
/// non-empty when the culled plan of any quality in `plannedWith` keeps a leaf in it (outside,
/// every one of those bakes is empty: no error there). At most `maxVoxels` voxels in all, unless
/// even kMinProbeBoxes boxes of 8^3 per frame exceed it (then those, `shrunk` set). With `avoid`
/// (verification: bake/verify_error.h), no box meets one of its boxes; the boxes still stand for
/// every non-empty block (fewer boxes when fewer blocks are left).
ProbePlan planProbes(const Recipe& recipe, const std::vector<int64_t>& frames, const std::vector<Quality>& plannedWith,
                     uint64_t maxVoxels, const ProbePlan* avoid = nullptr);

}  // namespace vdbake
