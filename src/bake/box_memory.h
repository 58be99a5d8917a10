// Upper bound on the memory of a bake of a sub-box of the domain (a farm part, a --region).
#pragma once

#include <cstdint>

#include "bake/culling.h"
#include "recipe/recipe.h"

namespace vdbake {

/// The worst case of estimateBakeBytes() for the leaves meeting `range` alone: the whole
/// domain's estimate times the share of its leaves the range touches.
uint64_t estimateBoxBytes(const Recipe& recipe, const VoxelRange& range);

}  // namespace vdbake
