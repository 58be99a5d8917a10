// What a .vdb holds, as `vdbake info` prints it: each grid (type, class, active voxels, memory,
// voxel size, active box in index and world space), the file metadata and the recipe it was
// baked from; as text or as one JSON object.
#pragma once

#include <cstdio>
#include <string>

#include "io/vdb_file.h"

namespace vdbake {

/// The text report of `c` (read from `path`); the stored recipe in full with `showRecipe`, else its size.
void printVdbInfo(std::FILE* out, const std::string& path, const VdbContents& c, bool showRecipe);
/// One JSON object on one line: file, recipe name, bake key, quality, grids, metadata, recipe (null without `showRecipe`).
void printVdbInfoJson(std::FILE* out, const std::string& path, const VdbContents& c, bool showRecipe);

}  // namespace vdbake
