// File metadata of farm parts and of files merged from them (beside io/vdb_file.h's keys).
#pragma once

namespace vdbake::meta {

constexpr const char* kPartCount = "vdbake:part_count";   ///< int: N of the partition (parts and merged files)
constexpr const char* kPartIndex = "vdbake:part_index";   ///< int: I, 1-based (parts only)
constexpr const char* kPartBoxMin = "vdbake:part_box_min";  ///< vec3i: the part's first voxel (index space)
constexpr const char* kPartBoxMax = "vdbake:part_box_max";  ///< vec3i: its last voxel, inclusive
/// The bake key of the single bake the parts make up: a merged file carries it as its own
/// vdbake:bake_key, so `bake` finds the merged frame up to date.
constexpr const char* kWholeBakeKey = "vdbake:whole_bake_key";
/// Merged files: "N parts of A voxels aligned, X x Y x Z" (how the domain was split).
constexpr const char* kPartition = "vdbake:partition";

}  // namespace vdbake::meta
