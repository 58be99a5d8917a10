// Writing a finished bake: the .vdb with its metadata, and the preview slices (EXR + PNG).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bake/baker.h"
#include "io/nanovdb_writer.h"
#include "io/vdb_compression.h"
#include "recipe/recipe.h"

namespace vdbake {

struct OutputPaths {
  std::string vdb;
  std::string nvdb;  ///< NAME.nvdb beside the .vdb with --nanovdb; empty: none
  std::vector<std::string> previews;  ///< EXR and PNG of each preview, in recipe order
};

/// Where a bake of `recipe` into `outDir` writes its files; animated recipes get the frame
/// number, zero-padded to 4 digits (`flame_0001.vdb`), which Blender and Houdini read as a sequence.
/// `stemSuffix` names a piece of the domain between the name and the frame, so the frame number
/// stays last (Blender reads a file name's last number as the frame): `.region` for a --region
/// bake, `.part03of04` for a farm part (`flame.part03of04_0001.vdb`).
OutputPaths outputPaths(const Recipe& recipe, const std::string& outDir, int64_t frame,
                        const std::string& stemSuffix = "");

/// The .nvdb beside a .vdb: the same name, the extension .nvdb.
std::string nanoVdbPathOf(const std::string& vdbPath);

/// True when `paths` already hold a bake with this key (so the bake can be skipped).
bool outputsUpToDate(const OutputPaths& paths, const std::string& key);

struct WriteStats {
  double seconds = 0;
  uint64_t vdbBytes = 0;
  std::optional<NanoWriteReport> nanovdb;  ///< with paths.nvdb
};

/// Writes the .vdb (atomically, with the recipe and settings as file metadata, plus `extraMeta`:
/// a farm part's partition, the accuracy figures; compressed as `compression` chooses), the
/// previews and, when paths.nvdb is set, the .nvdb with `nanoCodec` (fpN: the budget the
/// metadata's target and expected error leave, io/nanovdb_budget.h); all renamed as one set.
WriteStats writeBakeOutputs(const Recipe& recipe, const BakeResult& result, const OutputPaths& paths,
                            const std::string& key, bool half, int64_t frame, const Quality& quality,
                            const openvdb::MetaMap& extraMeta = openvdb::MetaMap(),
                            VdbCompression compression = VdbCompression::kAuto, NanoCodec nanoCodec = NanoCodec::kFloat);

/// The file metadata of a bake (recipe text and hash, overrides, seed, key, domain, quality, ...).
openvdb::MetaMap bakeFileMetadata(const Recipe& recipe, const std::string& key, bool half, int64_t frame,
                                  const Quality& quality);

/// Index box of a recipe's domain: [0, dims - 1].
openvdb::CoordBBox domainIndexBox(const Domain& domain);

}  // namespace vdbake
