// vdbake merge: a frame's farm parts -> the file the single bake writes.

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "bake/memory_estimate.h"
#include "cli/commands.h"
#include "cli/compression_option.h"
#include "cli/nanovdb_option.h"
#include "io/merge_parts.h"
#include "job/nanovdb_request.h"

namespace vdbake::cli {
namespace {

struct MergeArgs {
  std::vector<std::string> parts;
  std::string output;
  std::string dir;
  std::vector<int64_t> frame;  ///< at most one: --frame F
  bool noPreviews = false;
  bool removeParts = false;
  std::string compression;
  bool nanovdb = false;
  std::string nanoCodec;
};

int runMerge(const MergeArgs& args) {
  if (args.parts.empty() == args.dir.empty())
    throw UsageError(args.dir.empty() ? "merge needs the part files, or --dir DIR [--frame F]"
                                      : "merge takes the part files or --dir, not both");
  if (!args.frame.empty() && args.dir.empty()) throw UsageError("--frame needs --dir (it picks the frame's parts there)");
  MergeOptions options;
  options.output = args.output;
  options.previews = !args.noPreviews;
  options.removeParts = args.removeParts;
  options.compression = compressionOf(args.compression);
  if (!args.nanoCodec.empty() && !args.nanovdb) throw UsageError("--nanovdb-codec needs --nanovdb");
  if (args.nanovdb) options.nanovdb = job::namedNanoCodec(args.nanoCodec);
  MergeReport r;
  try {
    const std::vector<std::string> parts =
        args.dir.empty() ? args.parts
                         : findFrameParts(args.dir, args.frame.empty() ? std::nullopt : std::optional<int64_t>(args.frame[0]));
    r = mergeParts(parts, options);
  } catch (const MergeInputError& e) {
    throw UsageError(e.what());
  }
  std::printf("merged %d parts into %s: %llu active voxels, %s in memory (largest part %s), %.3f s merging, %.3f s writing\n",
              r.parts, r.output.c_str(), static_cast<unsigned long long>(r.activeVoxels),
              formatBytes(static_cast<double>(r.outputBytes)).c_str(), formatBytes(static_cast<double>(r.largestPartBytes)).c_str(),
              r.seconds, r.writeSeconds);
  if (!r.previews.empty()) std::printf("  wrote %zu previews\n", r.previews.size() / 2);
  if (!r.nanovdb.empty()) std::printf("  wrote %s\n", r.nanovdb.c_str());
  if (args.removeParts) std::printf("  removed the %d parts\n", r.parts);
  return kExitOk;
}

}  // namespace

Command addMergeCommand(CLI::App& app) {
  auto args = std::make_shared<MergeArgs>();
  auto* cmd = app.add_subcommand("merge", "Merge a frame's farm parts into the single bake's .vdb (identical voxels and tiles)");
  cmd->add_option("parts", args->parts, "Part files NAME.partIIofNN[_FFFF].vdb, every part of one frame");
  cmd->add_option("-o,--out", args->output, "Merged file (default: NAME[_FFFF].vdb beside the parts)");
  cmd->add_option("--dir", args->dir, "Find the frame's parts in this directory");
  cmd->add_option("--frame", args->frame, "With --dir: the frame to merge (animated recipes)")->expected(1);
  cmd->add_flag("--no-previews", args->noPreviews, "Skip the EXR/PNG slices of the merged grids");
  cmd->add_flag("--remove-parts", args->removeParts, "Delete the parts once the merged file is written");
  addCompressionOption(*cmd, args->compression);
  cmd->add_flag("--nanovdb", args->nanovdb, "Also write the merged frame as NAME[_FFFF].nvdb (NanoVDB) beside it");
  addNanoCodecOption(*cmd, args->nanoCodec);
  return {cmd, [args]() { return runMerge(*args); }};
}

}  // namespace vdbake::cli
