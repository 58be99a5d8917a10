// Merging a frame's farm parts into the file the single bake writes: voxel for voxel and tile
// for tile the same grids, the same metadata and bake key (so `bake` finds it up to date).
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/nanovdb_writer.h"
#include "io/vdb_compression.h"

namespace vdbake {

/// Parts that cannot make up one bake: missing, duplicated, from other settings, truncated, or
/// not vdbake parts at all. Bad input (exit 2), never a partial output.
struct MergeInputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct MergeOptions {
  std::string output;     ///< empty: the single bake's name beside the first part (NAME[_FFFF].vdb)
  bool previews = true;   ///< the recipe's EXR/PNG slices of the merged grids
  bool removeParts = false;
  VdbCompression compression = VdbCompression::kAuto;  ///< of the merged file
  /// Also NAME[_FFFF].nvdb beside the merged file, with this codec (a farm's parts never write
  /// one: the merge of each frame does, from the merged grids).
  std::optional<NanoCodec> nanovdb;
};

struct MergeReport {
  std::string output;
  std::vector<std::string> previews;
  std::string nanovdb;        ///< the .nvdb written, if asked
  int parts = 0;
  uint64_t activeVoxels = 0;  ///< all grids
  uint64_t outputBytes = 0;   ///< of the merged grids in memory
  uint64_t largestPartBytes = 0;  ///< in memory, the largest part read
  double seconds = 0;         ///< reading and merging
  double writeSeconds = 0;
};

/// Merges `parts` (any order; every part of one partition of one frame exactly once). Reads one
/// part at a time, so memory is the merged grids plus one part. Throws MergeInputError for bad
/// parts, std::runtime_error when the output cannot be written.
MergeReport mergeParts(const std::vector<std::string>& parts, const MergeOptions& options);

/// The part files of `frame` (none: an unanimated recipe's) in `dir`, by their names
/// (NAME.partIIofNN[_FFFF].vdb), sorted. Throws MergeInputError when there are none, or parts
/// of several recipes or partitions.
std::vector<std::string> findFrameParts(const std::string& dir, std::optional<int64_t> frame);

}  // namespace vdbake
