// .vdb files: checked atomic writes with the active mask and, where it pays, Blosc; reads for info/slice.
#pragma once

#include <string>

#include <openvdb/openvdb.h>

#include "io/vdb_compression.h"

namespace vdbake {

class AtomicFile;

/// File metadata keys vdbake writes (all strings unless noted).
namespace meta {
constexpr const char* kVersion = "vdbake:version";
constexpr const char* kRecipe = "vdbake:recipe";  ///< full recipe text
constexpr const char* kRecipePath = "vdbake:recipe_path";
constexpr const char* kRecipeHash = "vdbake:recipe_hash";
constexpr const char* kOverrides = "vdbake:overrides";  ///< --set arguments, one per line
constexpr const char* kSeed = "vdbake:seed";            ///< int
constexpr const char* kBakeKey = "vdbake:bake_key";     ///< identifies recipe + options + version
constexpr const char* kDomainMin = "vdbake:domain_min";  ///< vec3d, world
constexpr const char* kDomainMax = "vdbake:domain_max";  ///< vec3d, world
constexpr const char* kVoxelSize = "vdbake:voxel_size";  ///< double
constexpr const char* kQuality = "vdbake:quality";
constexpr const char* kHalf = "vdbake:half";  ///< bool
constexpr const char* kFrame = "vdbake:frame";  ///< int, animated recipes
constexpr const char* kTime = "vdbake:time";    ///< double seconds, animated recipes
constexpr const char* kFps = "vdbake:fps";      ///< double, animated recipes
constexpr const char* kLoop = "vdbake:loop";    ///< bool, animated recipes: a seamless loop
constexpr const char* kMetersPerUnit = "vdbake:meters_per_unit";  ///< double, [output]
constexpr const char* kUpAxis = "vdbake:up_axis";                 ///< "Y" | "Z", [output]
}  // namespace meta

/// How the leaves' buffers are compressed: on every thread (io/parallel_leaf_writer.h, what
/// vdbake writes with) or one after another as OpenVDB's own writer does (the benchmark's
/// baseline). The bytes are the same.
enum class LeafWrites { kParallel, kSerial };

struct VdbWriteOptions {
  VdbCompression compression = VdbCompression::kAuto;  ///< io/vdb_compression.h
  LeafWrites leafWrites = LeafWrites::kParallel;
};

/// Writes `grids` with file metadata atomically (temporary file, then rename). The active mask
/// compresses, and Blosc as `options` choose; float grids marked saveFloatAsHalf are stored as
/// half. Throws std::runtime_error naming the path on failure.
void writeVdb(const std::string& path, const openvdb::GridPtrVec& grids, const openvdb::MetaMap& fileMeta,
              const VdbWriteOptions& options = {});
/// The same into a staged file (part of an OutputSet); the caller commits.
void writeVdb(AtomicFile& out, const openvdb::GridPtrVec& grids, const openvdb::MetaMap& fileMeta,
              const VdbWriteOptions& options = {});

struct VdbContents {
  openvdb::GridPtrVec grids;
  openvdb::MetaMap::Ptr meta;
};

/// Reads all grids and the file metadata, after checkVdbFile. Throws VdbFileError (a
/// std::runtime_error) on a damaged or unreadable file.
VdbContents readVdb(const std::string& path);

/// Reads only the file metadata (fast: no grid data). Returns null when unreadable.
openvdb::MetaMap::Ptr readVdbMetadata(const std::string& path);

}  // namespace vdbake
