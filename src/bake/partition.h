// Farm parts: a fixed partition of a recipe's domain into N boxes aligned to VDB nodes, so no
// leaf straddles two parts and each part bakes the same voxels as the single bake there.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bake/culling.h"
#include "recipe/recipe.h"

namespace vdbake {

struct Partition {
  int count = 0;            ///< N
  int64_t alignment = 0;    ///< voxels: every inner boundary is a multiple of it (8, 16, ... 4096)
  int splits[3] = {1, 1, 1};  ///< parts along x, y, z (their product is N)
  std::vector<VoxelRange> parts;  ///< part I (1-based) is parts[I - 1]; x varies fastest
  /// Voxels of the largest part (the one whose memory bounds every task's).
  uint64_t largestVoxels() const;
};

/// The partition of `domain` into `count` boxes: a pure function of the domain and the count.
/// The coarsest alignment (4096, 128, 64, 32, 16 or 8 voxels) whose most even split keeps the
/// largest part within 1.25x of an equal share is taken; leaves (8) otherwise. Null, with the
/// reason in `why`, when the domain has fewer leaves along its axes than `count` needs.
std::optional<Partition> partitionDomain(const Domain& domain, int count, std::string* why);

/// The file-name piece of part `index` of `count`: ".part03of04" (two digits, more past 99).
std::string partSuffix(int index, int count);

/// Voxels of a range (0 when empty).
uint64_t rangeVoxels(const VoxelRange& range);

}  // namespace vdbake
