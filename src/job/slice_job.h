// `vdbake slice`: an EXR (and optionally a PNG) slice through a grid of a .vdb already read,
// over the baked domain when the file records it, else the grid's active voxels.
#pragma once

#include <cmath>
#include <string>

#include "io/vdb_file.h"

namespace vdbake::job {

struct SliceRequest {
  std::string file;       ///< the .vdb's path, for messages
  std::string grid;       ///< the grid to slice
  std::string axis = "z";  ///< x, y or z: normal to the slice
  double at = std::nan("");  ///< world coordinate along the axis; NaN: the middle
  std::string out;        ///< the .exr
  std::string png;        ///< also a tonemapped PNG here ("": none)
};

/// Writes the slice (EXR and PNG together) and prints what it wrote on stdout, or on stderr when
/// an image goes to stdout itself. RequestError for a grid the file lacks, an empty grid or
/// --at outside it.
void writeSlice(const SliceRequest& request, const VdbContents& contents);

}  // namespace vdbake::job
