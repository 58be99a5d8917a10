// Upper bound on a bake's memory, computed before anything is allocated.
#pragma once

#include <cstdint>
#include <string>

#include "bake/culling.h"
#include "recipe/recipe.h"

namespace vdbake {

/// Bytes the bake needs if every voxel of the domain ends up active (the worst case): leaf
/// buffers and masks of every grid plus the per-leaf slots of the assembly.
uint64_t estimateBakeBytes(const Recipe& recipe);
/// The same for the voxels of `range` only (a --region bake, a farm part).
uint64_t estimateBakeBytes(const Recipe& recipe, const VoxelRange& range);

/// Bytes of one leaf of every grid of `recipe` in the bake: values, masks, bookkeeping, slots.
double bakeBytesPerLeaf(const Recipe& recipe);

/// Leaves meeting `range` (leaves are aligned to the domain's origin; 0 when the range is
/// empty). A double: a domain may hold up to 2^81 leaves.
double rangeLeaves(const VoxelRange& range);

/// What the bounds alone say a range costs (--dry-run): given what countLeaves left of it.
struct BoundsEstimate {
  double activeVoxels = 0;  ///< per grid, at most (kept leaves whole, plus tiles; within the range)
  double memoryBytes = 0;   ///< the kept leaves of every grid
  double fileBytes = 0;     ///< the active voxels of every grid, before compression (`half`: 2 bytes a float)
};
BoundsEstimate estimateFromBounds(const Recipe& recipe, const VoxelRange& range, const LeafCount& count, bool half);

/// Default limit: 80% of physical memory.
uint64_t defaultMemoryLimit();

/// Parses "512M", "20G", "1.5T", "1000000" (bytes); false when malformed.
bool parseByteSize(const std::string& text, uint64_t* bytes);
std::string formatBytes(double bytes);

}  // namespace vdbake
