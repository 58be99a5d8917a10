// The bounds pass's figures in words (`bake --stats`): what was culled at each level of the walk.
#pragma once

#include <string>

#include "bake/culling.h"

namespace vdbake {

/// Lines ending in '\n': leaves evaluated of the total, then boxes bounded, proven empty and
/// baked as constant tiles, per level of the walk (the octree boxes between the 128^3 nodes
/// and the leaves before the leaves' level).
std::string describeCullStats(const CullStats& stats);

}  // namespace vdbake
