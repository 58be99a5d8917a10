// Exact comparison of baked grids: the merge's promise (tile for tile equal to the single bake)
// and a part's (voxel for voxel equal to the single bake inside its box), checked by tests and
// by `vdbake compare`.
#pragma once

#include <string>

#include <openvdb/openvdb.h>

namespace vdbake {

/// "" when `a` and `b` hold the same grids in the same order with equal names, types, classes,
/// transforms, half flags, backgrounds and trees: the same node counts per level, the same
/// leaves (masks and all 512 values, inactive ones too) and the same tiles (level, origin,
/// value, state). Otherwise the first difference found, in words.
std::string compareGridSets(const openvdb::GridPtrVec& a, const openvdb::GridPtrVec& b);

/// "" when every grid of `part` has, voxel for voxel, the active mask and active values of the
/// grid of the same name in `whole` inside `box` (index space), and nothing outside it.
std::string compareInBox(const openvdb::GridPtrVec& part, const openvdb::GridPtrVec& whole,
                         const openvdb::CoordBBox& box);

}  // namespace vdbake
