#include "job/bake_job.h"

#include <chrono>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bake/baker.h"
#include "bake/bake_settings.h"
#include "bake/memory_estimate.h"
#include "bake/progress.h"
#include "bake/region.h"
#include "io/atomic_file.h"
#include "io/bake_output.h"
#include "io/compression_kind.h"
#include "io/frame_sequence_writer.h"
#include "io/temp_name.h"
#include "io/usd_volume.h"
#include "io/usda_writer.h"
#include "job/bake_accuracy.h"
#include "job/bake_key.h"
#include "job/bake_parts.h"
#include "job/frames.h"
#include "job/memory_limit.h"
#include "job/nanovdb_request.h"
#include "job/request_error.h"

namespace vdbake::job {
namespace {

/// --dry-run: what the bounds alone say, counted without listing leaves (any domain size).
void printDryRun(std::FILE* out, const Recipe& recipe, const VoxelRange& range, const LeafCount& count, bool half) {
  const BoundsEstimate e = estimateFromBounds(recipe, range, count, half);
  double rangeVoxels = 1;
  for (int a = 0; a < 3; ++a) rangeVoxels *= static_cast<double>(range.extent(a));
  std::fprintf(out, "dry run of %s: %lld x %lld x %lld voxels (%.4g); the bounds leave %s %.17g of %.17g leaves\n",
              recipe.name.c_str(), static_cast<long long>(range.extent(0)),
              static_cast<long long>(range.extent(1)), static_cast<long long>(range.extent(2)),
              rangeVoxels, count.exact ? "exactly" : "at most", count.leavesKept, count.leavesTotal);
  std::fprintf(out, "  active voxels <= %.17g per grid, memory <= %s, file <= %s before compression\n", e.activeVoxels,
              formatBytes(e.memoryBytes).c_str(), formatBytes(e.fileBytes).c_str());
  std::fprintf(out, "  %llu boxes bounded%s\n", static_cast<unsigned long long>(count.boxesBounded),
              count.exact ? "" : " (the budget ran out: undecided boxes count whole, an upper bound)");
}

/// --region x0,y0,z0,x1,y1,z1 as the voxels whose centres it holds; the whole domain without it.
VoxelRange regionOf(const Recipe& recipe, const BakeRequest& request) {
  const std::string& region = request.text("region");
  if (region.empty()) return VoxelRange::whole(recipe.domain);
  VoxelRange r;
  std::string why;
  if (!parseRegion(recipe.domain, region, &r, &why)) throw RequestError("--region " + region + ": " + why);
  return r;
}

}  // namespace

void runBake(const RecipeInput& input, const BakeRequest& r, BakeEventList& events, std::FILE* out) {
  const auto started = std::chrono::steady_clock::now();
  const std::string& outDir = r.text("out");
  const bool dryRun = r.flag("dry_run"), cull = !r.flag("no_cull"), hasRegion = !r.text("region").empty();
  Recipe recipe = loadRecipe(input, r.list("set"));
  if (r.flag("no_previews")) recipe.previews.clear();
  const std::vector<int64_t> frames = framesToBake(recipe, r.text("frames"));
  BakeSettings settings =
      requestedSettings(recipe, r.flag("half") || recipe.half,
                        {r.text("quality"), r.text("precision"), r.text("sampling"), r.text("target_error")});
  const BakeAccuracy accuracy = resolveBakeAccuracy(recipe, frames, {outDir, r.integer("threads"), dryRun, r.flag("verify"), out}, &settings);
  const bool half = settings.half;
  const Quality& quality = settings.quality;
  // Farm parts: a box of the domain, its own file and memory estimate, no previews (the merge
  // makes them), metadata naming the single bake it belongs to.
  const std::optional<Partition> partition = partitionFor(recipe, r.integer("parts"), hasRegion);
  if (r.integer("part") && !partition) throw RequestError("--part needs --parts N");
  if (partition && !r.integer("part") && !dryRun) throw RequestError("--parts needs --part I (1 to N), or --dry-run");
  const std::optional<PartChoice> part =
      r.integer("part") ? std::optional<PartChoice>(choosePart(*partition, r.integer("part"))) : std::nullopt;
  const NanoCodec nanoCodec = requestedNanoCodec(r);
  // A part is a piece of a frame: its merge writes the .nvdb, the farm the .usda.
  if (part && r.flag("nanovdb")) throw RequestError("--nanovdb with --part: a farm part never writes .nvdb; merge --nanovdb does");
  if (part && r.flag("usd")) throw RequestError("--usd with --part: a farm writes the .usda with its job set");
  const VoxelRange range = part ? part->range : regionOf(recipe, r);
  const uint64_t memoryLimit = memoryLimitOption(r.text("max_memory"));
  if (dryRun) {
    for (int64_t frame : frames) {
      if (partition && !part) {
        printPartsDryRun(recipe, *partition, bakeTimeOf(recipe, frame, quality), cull);
        continue;
      }
      printDryRun(out, recipe, range, countLeaves(recipe, bakeTimeOf(recipe, frame, quality), cull, range), half);
    }
    // The truth about the bake: refused like it (the last line, exit 2) when it would not fit;
    // with --parts, when its largest part would not.
    std::fflush(out);
    refuseIfTooLarge(recipe, partition && !part ? largestPart(recipe, *partition) : range, memoryLimit, true);
    return;
  }
  const bool twoFramesFit = refuseIfTooLarge(recipe, range, memoryLimit, false);
  makeDirectories(outDir);
  setDurableWrites(!r.flag("no_fsync"));
  if (const int swept = sweepStaleTemporaries(outDir))
    std::fprintf(stderr, "note: removed %d stale temporary file%s from %s (left by a killed bake)\n", swept,
                 swept == 1 ? "" : "s", outDir.c_str());
  // A region bake is a piece of the domain: its own files (NAME.region.vdb), never the full
  // bake's, and its key names the voxels it covers. A farm part keys itself and records the
  // single bake's key, which its merge then carries.
  const std::string stemSuffix = part ? part->suffix : hasRegion ? ".region" : "";
  const std::string wholeKey = !hasRegion ? wholeBakeKey(recipe, settings) : regionBakeKey(recipe, settings, range);
  const std::string key = part ? partBakeKey(recipe, settings, part->suffix) : wholeKey;
  openvdb::MetaMap extraMeta = part ? partMetadata(*part, wholeKey) : openvdb::MetaMap();
  for (const auto& [name, value] : accuracy.metadata()) extraMeta.insertMeta(name, openvdb::StringMetadata(value));
  const auto leaves = static_cast<uint64_t>(rangeLeaves(range));  // the progress total: a bake's range fits memory
  events.start({recipe, frames, quality, outDir, accuracy.expectedError()});
  uint64_t baked = 0, upToDate = 0;
  const VdbCompression compression = compressionOf(r.text("compression"));
  // A sequence writes each frame while the next one bakes, when two frames fit (io/frame_sequence_writer.h).
  FrameSequenceWriter writer(
      twoFramesFit,
      [&recipe, &key, half, &quality, &extraMeta, compression, nanoCodec](const BakeResult& result, const OutputPaths& paths,
                                                                          int64_t frame) {
        return writeBakeOutputs(recipe, result, paths, key, half, frame, quality, extraMeta, compression, nanoCodec);
      },
      [&](const BakeResult& result, const OutputPaths& paths, int64_t frame, const WriteStats& written) {
        events.frame(frame, paths, result, written);
        ++baked;
      });
  for (int64_t frame : frames) {
    OutputPaths paths = outputPaths(recipe, outDir, frame, stemSuffix);
    if (part) paths.previews.clear();
    if (r.flag("nanovdb")) paths.nvdb = nanoVdbPathOf(paths.vdb);
    if (!r.flag("force") && outputsUpToDate(paths, key)) {
      events.upToDate(frame, paths);
      ++upToDate;
      continue;
    }
    writer.beforeBake();
    BakeOptions options;
    options.threads = r.integer("threads");
    options.half = half;
    options.frame = frame;
    options.cull = cull;
    options.region = range;
    options.quality = quality;
    events.beginFrame(frame);
    Progress progress(events.progressSink(), leaves);
    options.progress = &progress;
    BakeResult result;
    try {
      result = bake(recipe, options);
    } catch (...) {
      // The frame still being written finishes first: its summary, or its own error, is reported
      // before this bake's error.
      try {
        writer.finish();
      } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
      }
      throw;
    }
    progress.finish();
    writer.write(std::move(result), std::move(paths), frame);
  }
  writer.finish();
  // The layer names every frame of this bake, written or up to date: from their files.
  if (r.flag("usd")) {
    const std::string layerPath = usdLayerPath(recipe, outDir, stemSuffix);
    const UsdVolumeLayer layer = usdLayerOfBake(recipe, outDir, frames, stemSuffix);
    writeUsdLayer(layerPath, layer);
    events.usdLayer(layerPath, layer);
  }
  events.summary(baked, upToDate, std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  // --verify above the target: a runtime failure (exit 1); the files stay, their metadata saying so.
  if (accuracy.verification && !accuracy.verification->passed) throw std::runtime_error(accuracy.verification->failure);
}

}  // namespace vdbake::job
