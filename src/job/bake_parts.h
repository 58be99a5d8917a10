// `bake --parts N --part I`: which box of the domain a farm task bakes, its file name and the
// metadata that ties it to the single bake it is a part of.
#pragma once

#include <optional>
#include <string>

#include <openvdb/openvdb.h>

#include "bake/partition.h"
#include "recipe/recipe.h"

namespace vdbake::job {

struct PartChoice {
  Partition partition;
  int index = 0;       ///< 1-based
  VoxelRange range;    ///< the part's voxels
  std::string suffix;  ///< ".part03of04"
};

/// The partition for `--parts count` (null when count is 0). Throws RequestError for a count the
/// domain cannot take, or with --region.
std::optional<Partition> partitionFor(const Recipe& recipe, int count, bool hasRegion);

/// Part `index` of `partition` (RequestError unless 1 <= index <= N).
PartChoice choosePart(const Partition& partition, int index);

/// The metadata a part's file carries beside the bake's own: N, I, its box, the single bake's key.
openvdb::MetaMap partMetadata(const PartChoice& part, const std::string& wholeKey);

/// `--dry-run --parts N`: each part's box, voxels, worst-case memory and what the bounds pass
/// leaves of it, then the largest part.
void printPartsDryRun(const Recipe& recipe, const Partition& partition, const BakeTime& when, bool cull);

/// The part of `partition` with the largest worst-case memory estimate (the first of equals).
VoxelRange largestPart(const Recipe& recipe, const Partition& partition);

/// The partition in words, as merged files record it.
std::string describePartition(const Partition& partition);

}  // namespace vdbake::job
