// vdbake bake: recipe -> sparse VDB grids + preview slices.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "bake/baker.h"
#include "bake/bake_settings.h"
#include "bake/memory_estimate.h"
#include "bake/progress.h"
#include "bake/region.h"
#include "cli/bake_accuracy.h"
#include "cli/bake_events.h"
#include "cli/json_bake_events.h"
#include "cli/bake_parts.h"
#include "cli/commands.h"
#include "cli/compression_option.h"
#include "cli/frames.h"
#include "cli/memory_limit.h"
#include "cli/nanovdb_option.h"
#include "cli/recipe_input.h"
#include "cli/text_bake_events.h"
#include "io/atomic_file.h"
#include "io/bake_output.h"
#include "io/frame_sequence_writer.h"
#include "io/temp_name.h"
#include "io/usd_volume.h"

namespace vdbake::cli {
namespace {

struct BakeArgs {
  RecipeInput input;
  std::string progress = "text";  ///< text | json | none
  bool noPreviews = false;
  std::string outDir = "out";
  int threads = 0;
  std::vector<std::string> sets;
  bool half = false;
  std::string compression;  ///< --compression (cli/compression_option.h); empty: auto
  bool force = false;
  std::string maxMemory;
  std::string frames;
  bool stats = false;
  bool dryRun = false;
  bool noCull = false;
  bool noFsync = false;
  std::string region;
  std::string quality;
  std::string precision;  ///< "float" | "double", overriding the preset's
  std::string targetError;  ///< --target-error: E or grid=E,... (bake/target_error.h)
  std::string sampling;     ///< --sampling: a target's resolved choice (ss1 ... ss4-band), from `farm`
  int parts = 0;          ///< farm: the domain split into this many parts (0: whole)
  int part = 0;           ///< farm: the part to bake, 1-based
  bool nanovdb = false;   ///< --nanovdb: NAME.nvdb beside each .vdb (never a farm part's)
  std::string nanoCodec;  ///< --nanovdb-codec (cli/nanovdb_option.h); empty: float
  bool usd = false;       ///< --usd: NAME.usda over the frames, once they are written
};

/// Refuses a bake whose one-frame estimate exceeds the memory limit; returns true when two
/// frames fit too (then a frame's write may overlap the next frame's bake).
bool refuseIfTooLarge(const Recipe& recipe, const VoxelRange& range, const BakeArgs& args) {
  const uint64_t need = estimateBakeBytes(recipe, range);
  const uint64_t limit = memoryLimitOption(args.maxMemory);
  if (need <= limit) return need <= limit / 2;
  std::string dims;
  for (int a = 0; a < 3; ++a) dims += (a ? " x " : "") + std::to_string(range.hi[a] - range.lo[a] + 1);
  throw RecipeError(recipe.domainLocation + ": this bake may need up to " + formatBytes(static_cast<double>(need)) +
                    " (" + dims + " voxels, " + std::to_string(recipe.grids.size()) +
                    " grids) but the memory limit is " + formatBytes(static_cast<double>(limit)) +
                    "; use a larger voxel_size, --region, or --max-memory SIZE (e.g. --max-memory " +
                    std::to_string(need / (uint64_t{1} << 30) + 1) + "G) to try anyway; --dry-run counts without baking");
}

/// --dry-run: what the bounds alone say, counted without listing leaves (any domain size).
void printDryRun(std::FILE* out, const Recipe& recipe, const VoxelRange& range, const LeafCount& count, bool half) {
  const BoundsEstimate e = estimateFromBounds(recipe, range, count, half);
  double rangeVoxels = 1;
  for (int a = 0; a < 3; ++a) rangeVoxels *= static_cast<double>(range.hi[a] - range.lo[a] + 1);
  std::fprintf(out, "dry run of %s: %lld x %lld x %lld voxels (%.4g); the bounds leave %s %.17g of %.17g leaves\n",
              recipe.name.c_str(), static_cast<long long>(range.hi[0] - range.lo[0] + 1),
              static_cast<long long>(range.hi[1] - range.lo[1] + 1), static_cast<long long>(range.hi[2] - range.lo[2] + 1),
              rangeVoxels, count.exact ? "exactly" : "at most", count.leavesKept, count.leavesTotal);
  std::fprintf(out, "  active voxels <= %.17g per grid, memory <= %s, file <= %s before compression\n", e.activeVoxels,
              formatBytes(e.memoryBytes).c_str(), formatBytes(e.fileBytes).c_str());
  std::fprintf(out, "  %llu boxes bounded%s\n", static_cast<unsigned long long>(count.boxesBounded),
              count.exact ? "" : " (the budget ran out: undecided boxes count whole, an upper bound)");
}

/// --region x0,y0,z0,x1,y1,z1 as the voxels whose centres it holds; the whole domain without it.
VoxelRange regionOf(const Recipe& recipe, const BakeArgs& args) {
  if (args.region.empty()) return VoxelRange::whole(recipe.domain);
  VoxelRange r;
  std::string why;
  if (!parseRegion(recipe.domain, args.region, &r, &why)) throw UsageError("--region " + args.region + ": " + why);
  return r;
}

/// Bakes, telling `events` what happens; `out` takes the dry run's text.
int runBake(const BakeArgs& args, BakeEventList& events, std::FILE* out) {
  const auto started = std::chrono::steady_clock::now();
  Recipe recipe = loadRecipe(args.input, args.sets);
  if (args.noPreviews) recipe.previews.clear();
  const std::vector<int64_t> frames = framesToBake(recipe, args.frames);
  BakeSettings settings =
      requestedSettings(recipe, args.half || recipe.half, {args.quality, args.precision, args.sampling, args.targetError});
  const BakeAccuracy accuracy = resolveBakeAccuracy(recipe, frames, {args.outDir, args.threads, args.dryRun, out}, &settings);
  const bool half = settings.half;
  const Quality& quality = settings.quality;
  // Farm parts: a box of the domain, its own file and memory estimate, no previews (the merge
  // makes them), metadata naming the single bake it belongs to.
  const std::optional<Partition> partition = partitionFor(recipe, args.parts, !args.region.empty());
  if (args.part && !partition) throw UsageError("--part needs --parts N");
  if (partition && !args.part && !args.dryRun) throw UsageError("--parts needs --part I (1 to N), or --dry-run");
  const std::optional<PartChoice> part =
      args.part ? std::optional<PartChoice>(choosePart(*partition, args.part)) : std::nullopt;
  if (!args.nanoCodec.empty() && !args.nanovdb) throw UsageError("--nanovdb-codec needs --nanovdb");
  const NanoCodec nanoCodec = nanoCodecOption(args.nanoCodec);
  // A part is a piece of a frame: its merge writes the .nvdb, the farm the .usda.
  if (part && args.nanovdb) throw UsageError("--nanovdb with --part: a farm part never writes .nvdb; merge --nanovdb does");
  if (part && args.usd) throw UsageError("--usd with --part: a farm writes the .usda with its job set");
  const VoxelRange range = part ? part->range : regionOf(recipe, args);
  if (args.dryRun) {
    for (int64_t frame : frames) {
      if (partition && !part) {
        printPartsDryRun(recipe, *partition, bakeTimeOf(recipe, frame, quality), !args.noCull);
        continue;
      }
      printDryRun(out, recipe, range, countLeaves(recipe, bakeTimeOf(recipe, frame, quality), !args.noCull, range), half);
    }
    return kExitOk;
  }
  const bool twoFramesFit = refuseIfTooLarge(recipe, range, args);
  makeDirectories(args.outDir);
  setDurableWrites(!args.noFsync);
  if (const int swept = sweepStaleTemporaries(args.outDir))
    std::fprintf(stderr, "note: removed %d stale temporary file%s from %s (left by a killed bake)\n", swept,
                 swept == 1 ? "" : "s", args.outDir.c_str());
  // A region bake is a piece of the domain: its own files (NAME.region.vdb), never the full
  // bake's, and its key names the voxels it covers. A farm part keys itself and records the
  // single bake's key, which its merge then carries.
  const std::string stemSuffix = part ? part->suffix : args.region.empty() ? "" : ".region";
  const std::string wholeKey = args.region.empty() ? settings.wholeKey(recipe) : settings.regionKey(recipe, range);
  const std::string key = part ? settings.partKey(recipe, part->suffix) : wholeKey;
  openvdb::MetaMap extraMeta = part ? partMetadata(*part, wholeKey) : openvdb::MetaMap();
  for (const auto& [name, value] : accuracy.metadata()) extraMeta.insertMeta(name, openvdb::StringMetadata(value));
  const auto leaves = static_cast<uint64_t>(rangeLeaves(range));  // the progress total: a bake's range fits memory
  events.start({recipe, frames, quality, args.outDir, accuracy.expectedError()});
  uint64_t baked = 0, upToDate = 0;
  const VdbCompression compression = compressionOf(args.compression);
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
    OutputPaths paths = outputPaths(recipe, args.outDir, frame, stemSuffix);
    if (part) paths.previews.clear();
    if (args.nanovdb) paths.nvdb = nanoVdbPathOf(paths.vdb);
    if (!args.force && outputsUpToDate(paths, key)) {
      events.upToDate(frame, paths);
      ++upToDate;
      continue;
    }
    writer.beforeBake();
    BakeOptions options;
    options.threads = args.threads;
    options.half = half;
    options.frame = frame;
    options.cull = !args.noCull;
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
  if (args.usd) {
    const std::string layerPath = usdLayerPath(recipe, args.outDir, stemSuffix);
    const UsdVolumeLayer layer = usdLayerOfBake(recipe, args.outDir, frames, stemSuffix);
    writeUsdLayer(layerPath, layer);
    events.usdLayer(layerPath, layer);
  }
  events.summary(baked, upToDate, std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  return kExitOk;
}

/// The text printer, and in JSON mode the JSON printer after it (human text then goes to stderr,
/// and progress to JSON only). Every failure is an error event too (main still prints it).
int runBakeReporting(const BakeArgs& args) {
  const bool json = args.progress == "json";
  std::FILE* text = json ? stderr : stdout;
  TextBakeEvents textEvents(text, args.progress == "text", args.stats);
  JsonBakeEvents jsonEvents;
  BakeEventList events(json ? std::vector<BakeEvents*>{&textEvents, &jsonEvents} : std::vector<BakeEvents*>{&textEvents});
  try {
    return runBake(args, events, text);
  } catch (const std::exception& e) {
    events.error(e.what());
    throw;
  }
}

}  // namespace

Command addBakeCommand(CLI::App& app) {
  auto args = std::make_shared<BakeArgs>();
  auto* cmd = app.add_subcommand("bake", "Bake a recipe into a .vdb and preview slices");
  addRecipeInputOptions(cmd, args->input);
  cmd->add_option("-o,--out", args->outDir, "Output directory")->capture_default_str();
  cmd->add_option("--threads", args->threads, "Worker threads (0: all cores)")->check(CLI::Range(0, 4096));
  cmd->add_option("--set", args->sets, "Override a recipe value: --set fields.turb.octaves=4 (repeatable)");
  cmd->add_flag("--half", args->half, "Store float grids as half floats (half the file; Cycles renders half anyway)");
  addCompressionOption(*cmd, args->compression);
  cmd->add_flag("--force", args->force, "Bake even when the outputs are up to date");
  cmd->add_flag("--stats", args->stats, "Report how much the bounds pass culled at each level");
  cmd->add_flag("--dry-run", args->dryRun, "Count active voxels, memory and file size from the bounds alone (any domain size, no per-leaf memory); bake nothing");
  cmd->add_flag("--no-fsync", args->noFsync,
                "Skip fsync before each rename, for preview bakes (a crash may lose the newest files); the "
                "write checks are never skipped, so a full disk still fails the bake");
  cmd->add_flag("--no-cull", args->noCull, "Evaluate every leaf of the domain (the dense bake; same voxels, slower)");
  cmd->add_option("--quality", args->quality, "Preset: draft, preview (default), final, reference")
      ->check(CLI::IsMember({"draft", "preview", "final", "reference"}));
  cmd->add_option("--precision", args->precision,
                  "Noise kernels: float (SIMD, default) or double (the reference kernels; the reference preset)")
      ->check(CLI::IsMember({"float", "double"}));
  cmd->add_option("--target-error", args->targetError,
                  "Cheapest sampling whose density RMSE is <= E (probed first): E, or grid=E,... for other grids");
  cmd->add_option("--sampling", args->sampling,
                  "A --target-error choice given explicitly (ss1, ss1-band, ss2, ss2-band, ss4, ss4-band); farm tasks get it");
  cmd->add_option("--region", args->region, "Bake only the world box x0,y0,z0,x1,y1,z1 (same voxels as the full bake there) into NAME.region.vdb");
  cmd->add_option("--parts", args->parts, "Farm: split the domain into N leaf-aligned parts (with --part, or --dry-run)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--part", args->part, "Farm: bake part I (1 to N) of --parts N, as NAME.partIIofNN[_FFFF].vdb");
  cmd->add_option("--frames", args->frames, "Bake these frames of an animated recipe: 12 or 10-20");
  cmd->add_option("--max-memory", args->maxMemory, "Memory the bake may use (default 80% of RAM), e.g. 16G");
  cmd->add_option("--progress", args->progress,
                  "text (a line on stderr), json (one JSON event a line on stdout; text then on stderr) or none")
      ->check(CLI::IsMember({"text", "json", "none"}))
      ->capture_default_str();
  cmd->add_flag("--no-previews", args->noPreviews, "Skip the EXR/PNG preview slices (live previews)");
  cmd->add_flag("--nanovdb", args->nanovdb, "Also write NAME[_FFFF].nvdb (NanoVDB) beside each .vdb: every grid, the same values and active voxels");
  addNanoCodecOption(*cmd, args->nanoCodec);
  cmd->add_flag("--usd", args->usd, "Also write NAME.usda: a USD Volume with one OpenVDBAsset per grid, time-sampled per frame");
  return {cmd, [cmd, args]() {
    checkRecipeInput(cmd, args->input);
    return runBakeReporting(*args);
  }};
}

}  // namespace vdbake::cli
