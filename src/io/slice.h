// Axis-aligned slices of grids as float images (EXR channels) and a tonemapped 8-bit look.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <openvdb/openvdb.h>

namespace vdbake {

struct SliceImage {
  int width = 0;
  int height = 0;
  std::vector<std::string> channels;      ///< EXR channel names: "Y" density, "R" "G" "B" color
  std::vector<std::vector<float>> data;  ///< per channel, row-major, top row first
};

/// Samples `grids` on the voxel plane nearest to world coordinate `at` along `axis` (0, 1, 2),
/// over the index box [lo, hi] (inclusive). Image right = the next axis after `axis` in x, y, z
/// order except that z, when in the plane, always points up. Each grid becomes its type's preview
/// channels (recipe/grid_types.h: density "Y", color "R" "G" "B", flame "flame", ...). Without
/// a "Y", the first other float channel (flame, temperature) is also written as "Y", so viewers
/// that show only Y or RGB (Blender's Image Editor) show it.
SliceImage sliceGrids(const openvdb::GridPtrVec& grids, const openvdb::CoordBBox& box, int axis, double at);

/// 8-bit sRGB look at a slice: R G B where present, else a grid whose type's look is fire
/// (flame) through a fire palette, else Y (density) normalised by its maximum.
std::vector<uint8_t> tonemap(const SliceImage& image);

}  // namespace vdbake
