#include "io/bake_output.h"

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "io/image_writers.h"
#include "io/nanovdb_budget.h"
#include "io/output_set.h"
#include "io/slice.h"
#include "io/vdb_file.h"
#include "util/number_text.h"

namespace vdbake {

OutputPaths outputPaths(const Recipe& recipe, const std::string& outDir, int64_t frame,
                        const std::string& stemSuffix) {
  const std::filesystem::path dir(outDir);
  std::string base = recipe.name + stemSuffix;
  if (recipe.animation.enabled) {
    char number[32];
    std::snprintf(number, sizeof number, "_%04lld", static_cast<long long>(frame));
    base += number;
  }
  OutputPaths p;
  p.vdb = (dir / (base + ".vdb")).string();
  for (size_t i = 0; i < recipe.previews.size(); ++i) {
    const std::string stem = base + "_slice" + std::to_string(i) + "_" + "xyz"[recipe.previews[i].axis];
    p.previews.push_back((dir / (stem + ".exr")).string());
    p.previews.push_back((dir / (stem + ".png")).string());
  }
  return p;
}

std::string nanoVdbPathOf(const std::string& vdbPath) {
  return std::filesystem::path(vdbPath).replace_extension(".nvdb").string();
}

bool outputsUpToDate(const OutputPaths& paths, const std::string& key) {
  for (const auto& p : paths.previews)
    if (!std::filesystem::exists(p)) return false;
  if (!paths.nvdb.empty() && !std::filesystem::exists(paths.nvdb)) return false;
  const auto meta = readVdbMetadata(paths.vdb);
  return meta && (*meta)[meta::kBakeKey] && meta->metaValue<std::string>(meta::kBakeKey) == key;
}

openvdb::CoordBBox domainIndexBox(const Domain& d) {
  return openvdb::CoordBBox(openvdb::Coord(0, 0, 0),
                            openvdb::Coord(static_cast<int>(d.dims[0] - 1), static_cast<int>(d.dims[1] - 1),
                                           static_cast<int>(d.dims[2] - 1)));
}

openvdb::MetaMap bakeFileMetadata(const Recipe& recipe, const std::string& key, bool half, int64_t frame,
                              const Quality& q) {
  openvdb::MetaMap m;
  std::string overrides;
  for (const auto& o : recipe.overrides) overrides += o + "\n";
  m.insertMeta(meta::kVersion, openvdb::StringMetadata(VDBAKE_VERSION_STRING));
  m.insertMeta(meta::kRecipe, openvdb::StringMetadata(recipe.text));
  m.insertMeta(meta::kRecipePath, openvdb::StringMetadata(recipe.path));
  m.insertMeta(meta::kRecipeHash, openvdb::StringMetadata(recipe.hash));
  m.insertMeta(meta::kOverrides, openvdb::StringMetadata(overrides));
  m.insertMeta(meta::kSeed, openvdb::Int64Metadata(recipe.seed));
  m.insertMeta(meta::kBakeKey, openvdb::StringMetadata(key));
  const Domain& d = recipe.domain;
  m.insertMeta(meta::kDomainMin, openvdb::Vec3DMetadata(openvdb::Vec3d(d.min[0], d.min[1], d.min[2])));
  m.insertMeta(meta::kDomainMax, openvdb::Vec3DMetadata(openvdb::Vec3d(d.max[0], d.max[1], d.max[2])));
  m.insertMeta(meta::kVoxelSize, openvdb::DoubleMetadata(d.voxelSize));
  m.insertMeta(meta::kQuality,
               openvdb::StringMetadata("preset " + q.preset + ", " +
                                       (q.adaptiveTolerance > 0 ? "adaptive 1, 2 or 4 samples per axis by leaf at tolerance " +
                                                                      formatNumber(q.adaptiveTolerance) + ", "
                                                                : std::to_string(q.supersample) + "^3 samples per voxel, ") +
                                       (q.bandLimit ? "band limited at " + formatNumber(q.bandScale) + " sample spacing"
                                                    : std::string("every octave")) +
                                       ", " + std::string(noise::precisionName(q.precision)) + " kernels"));
  m.insertMeta(meta::kHalf, openvdb::BoolMetadata(half));
  m.insertMeta(meta::kMetersPerUnit, openvdb::DoubleMetadata(recipe.metersPerUnit));
  m.insertMeta(meta::kUpAxis, openvdb::StringMetadata(recipe.upAxis));
  if (recipe.animation.enabled) {
    m.insertMeta(meta::kFrame, openvdb::Int64Metadata(frame));
    m.insertMeta(meta::kTime, openvdb::DoubleMetadata(recipe.animation.timeOf(frame)));
    m.insertMeta(meta::kFps, openvdb::DoubleMetadata(recipe.animation.fps));
    m.insertMeta(meta::kLoop, openvdb::BoolMetadata(recipe.animation.loop));
  }
  return m;
}

WriteStats writeBakeOutputs(const Recipe& recipe, const BakeResult& result, const OutputPaths& paths,
                            const std::string& key, bool half, int64_t frame, const Quality& quality,
                            const openvdb::MetaMap& extraMeta, VdbCompression compression, NanoCodec nanoCodec) {
  const auto start = std::chrono::steady_clock::now();
  // A directory where a file should go would only fail at the final rename; refuse before
  // anything is written.
  std::vector<std::string> targets = paths.previews;
  targets.push_back(paths.vdb);
  if (!paths.nvdb.empty()) targets.push_back(paths.nvdb);
  for (const auto& t : targets)
    if (std::filesystem::is_directory(t)) throw std::runtime_error("cannot write " + t + ": it is a directory");
  // Staged as one set: every file is written and synced before any is renamed, so a failure
  // anywhere (a full disk during the .vdb) leaves the earlier .vdb and previews all as they were.
  // The renames go previews first (then the .nvdb), the .vdb last: the .vdb's bake key is what
  // marks the outputs as current.
  OutputSet set;
  const openvdb::CoordBBox box = domainIndexBox(recipe.domain);
  // Paths without previews (a farm part: the merge makes them) write none.
  for (size_t i = 0; i < recipe.previews.size() && 2 * i + 1 < paths.previews.size(); ++i) {
    const SliceImage img = sliceGrids(result.grids, box, recipe.previews[i].axis, recipe.previews[i].at);
    writeExr(set.add(paths.previews[2 * i]), img);
    writePng(set.add(paths.previews[2 * i + 1]), img.width, img.height, tonemap(img));
  }
  openvdb::MetaMap meta = bakeFileMetadata(recipe, key, half, frame, quality);
  for (auto it = extraMeta.beginMeta(); it != extraMeta.endMeta(); ++it) meta.insertMeta(it->first, *it->second);
  WriteStats s;
  if (!paths.nvdb.empty())
    s.nanovdb = writeNanoVdb(set.add(paths.nvdb), result.grids, nanoWriteOptions(nanoCodec, nanoBudgetsOf(meta)));
  AtomicFile& vdb = set.add(paths.vdb);
  VdbWriteOptions options;
  options.compression = compression;
  writeVdb(vdb, result.grids, meta, options);
  const uint64_t vdbBytes = vdb.writer()->size();
  set.commitAll();
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  s.vdbBytes = vdbBytes;
  return s;
}

}  // namespace vdbake
