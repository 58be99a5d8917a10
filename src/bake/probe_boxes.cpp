#include "bake/probe_boxes.h"

#include <algorithm>
#include <set>

namespace vdbake {
namespace {

/// Interleaves the low 21 bits of x, y, z (Morton order): blocks taken at even strides along it
/// spread over the whole non-empty region in 3D, not along one axis.
uint64_t morton(uint64_t x, uint64_t y, uint64_t z) {
  uint64_t code = 0;
  for (int bit = 0; bit < 21; ++bit)
    code |= ((x >> bit) & 1) << (3 * bit) | ((y >> bit) & 1) << (3 * bit + 1) | ((z >> bit) & 1) << (3 * bit + 2);
  return code;
}

struct Block {
  uint64_t order = 0;
  int64_t b[3] = {};
  bool operator<(const Block& o) const { return order < o.order; }
};

/// Blocks of `edge` voxels holding a leaf that any of the plans keeps, in Morton order.
std::vector<Block> nonEmptyBlocks(const Recipe& recipe, int64_t frame, const std::vector<Quality>& plannedWith, int edge) {
  int64_t leaves[3];
  leafDims(recipe.domain, leaves);
  const int64_t perBlock = edge / kCullNodeVoxels[kCullLevels - 1];
  std::set<uint64_t> seen;
  std::vector<Block> out;
  for (const Quality& q : plannedWith) {
    const LeafPlan plan = planLeaves(recipe, bakeTimeOf(recipe, frame, q), true, VoxelRange::whole(recipe.domain));
    for (uint64_t leaf : plan.leaves) {
      const int64_t l[3] = {static_cast<int64_t>(leaf % static_cast<uint64_t>(leaves[0])),
                            static_cast<int64_t>(leaf / static_cast<uint64_t>(leaves[0]) % static_cast<uint64_t>(leaves[1])),
                            static_cast<int64_t>(leaf / static_cast<uint64_t>(leaves[0] * leaves[1]))};
      Block blk;
      for (int a = 0; a < 3; ++a) blk.b[a] = l[a] / perBlock;
      blk.order = morton(static_cast<uint64_t>(blk.b[0]), static_cast<uint64_t>(blk.b[1]), static_cast<uint64_t>(blk.b[2]));
      if (seen.insert(blk.order).second) out.push_back(blk);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// Whether block `blk` (edge^3 voxels) of `frame` meets a box of `avoid` at that frame.
bool meets(const Block& blk, int edge, int64_t frame, const ProbePlan* avoid) {
  if (!avoid) return false;
  for (const ProbeBox& b : avoid->boxes) {
    if (b.frame != frame) continue;
    bool overlap = true;
    for (int a = 0; a < 3; ++a)
      overlap = overlap && blk.b[a] * edge <= b.range.hi[a] && b.range.lo[a] <= blk.b[a] * edge + edge - 1;
    if (overlap) return true;
  }
  return false;
}

}  // namespace

std::vector<int64_t> probeFrames(const std::vector<int64_t>& frames) {
  if (frames.size() <= 3) return frames;
  return {frames.front(), frames[frames.size() / 2], frames.back()};
}

ProbePlan planProbes(const Recipe& recipe, const std::vector<int64_t>& frames, const std::vector<Quality>& plannedWith,
                     uint64_t maxVoxels, const ProbePlan* avoid) {
  ProbePlan plan;
  plan.frames = probeFrames(frames);
  const uint64_t nFrames = std::max<uint64_t>(1, plan.frames.size());
  int perFrame = kProbeBoxes;
  if (nFrames * kProbeBoxes * 16 * 16 * 16 > maxVoxels) {
    plan.edge = 8;
    plan.shrunk = true;
    perFrame = static_cast<int>(std::clamp<uint64_t>(maxVoxels / (nFrames * 8 * 8 * 8), kMinProbeBoxes, kMaxSmallBoxes));
  }
  for (int64_t frame : plan.frames) {
    std::vector<Block> blocks = nonEmptyBlocks(recipe, frame, plannedWith, plan.edge);
    plan.nonEmptyBlocks.push_back(blocks.size());
    // Boxes stand for every non-empty block, those `avoid` holds too.
    const double standFor = static_cast<double>(blocks.size());
    blocks.erase(std::remove_if(blocks.begin(), blocks.end(),
                                [&](const Block& blk) { return meets(blk, plan.edge, frame, avoid); }),
                 blocks.end());
    const size_t n = std::min(blocks.size(), static_cast<size_t>(perFrame));
    for (size_t i = 0; i < n; ++i) {
      // The centre of the i-th of n equal stretches of the Morton order.
      const Block& blk = blocks[(2 * i + 1) * blocks.size() / (2 * n)];
      ProbeBox box;
      box.frame = frame;
      box.weight = standFor / static_cast<double>(n);
      uint64_t voxels = 1;
      for (int a = 0; a < 3; ++a) {
        box.range.lo[a] = blk.b[a] * plan.edge;
        box.range.hi[a] = std::min(box.range.lo[a] + plan.edge - 1, recipe.domain.dims[a] - 1);
        voxels *= static_cast<uint64_t>(box.range.extent(a));
      }
      plan.voxels += voxels;
      plan.boxes.push_back(box);
    }
  }
  return plan;
}

}  // namespace vdbake
