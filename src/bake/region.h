// --region: a world box named on the command line (bake, tradeoff), as the voxels it covers.
// One parser for every command, so they accept and refuse the same text.
#pragma once

#include <string>

#include "bake/culling.h"
#include "recipe/recipe.h"

namespace vdbake {

/// Parses "x0,y0,z0,x1,y1,z1" (world units: six finite numbers, spaces allowed around them)
/// into the voxels of `domain` whose centres lie in that box. Returns false with `*error` set
/// (a phrase to follow "--region TEXT: ") when the text is not six numbers, a number is NaN,
/// infinite or beyond double range, a minimum exceeds its maximum, or the box holds no voxel
/// centre of the domain.
bool parseRegion(const Domain& domain, const std::string& text, VoxelRange* out, std::string* error);

/// "x0-x1,y0-y1,z0-z1" in voxel indices: the range in bake keys and messages.
std::string describeRange(const VoxelRange& range);

}  // namespace vdbake
