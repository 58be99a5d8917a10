// The one voxel-centre rule: voxel i of a grid that starts at `min` with voxels of `size` has its
// centre at min + (i + 1/2) size. The bake's sample positions, the bounds pass, the file's
// transform and a mesh's resampling all call this, so they agree to the last bit.
#pragma once

#include <cstdint>

namespace vdbake::field {

inline double voxelCentre(double min, int64_t i, double size) {
  return min + (static_cast<double>(i) + 0.5) * size;
}

}  // namespace vdbake::field
