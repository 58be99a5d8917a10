#include "job/convert_job.h"

#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bake/memory_estimate.h"
#include "io/nanovdb_budget.h"
#include "io/nanovdb_writer.h"
#include "io/output_set.h"
#include "io/usd_volume.h"
#include "io/vdb_file.h"
#include "io/vdb_sequence.h"
#include "job/nanovdb_request.h"
#include "job/request_error.h"
#include "util/vdb_check.h"

namespace vdbake::job {
namespace {

std::string withExtension(const std::string& path, const char* ext) {
  return std::filesystem::path(path).replace_extension(ext).string();
}

/// Every grid type and fpN's budgets are checked on every file's metadata before anything is
/// converted: bad input anywhere writes nothing.
void checkNanoInputs(const VdbSequence& seq, NanoCodec codec) {
  for (const auto& f : seq.files) {
    checkVdbFile(f.path);
    openvdb::io::File file(f.path);
    file.open(/*delayLoad=*/true);
    const openvdb::GridPtrVecPtr grids = file.readAllGridMetadata();
    const openvdb::MetaMap::Ptr meta = file.getMetadata();
    file.close();
    try {
      checkNanoVdbGrids(*grids, f.path);
    } catch (const NanoVdbInputError& e) {
      throw RequestError(e.what());
    }
    if (codec == NanoCodec::kFpN && nanoBudgetsOf(*meta).grids.empty())
      throw RequestError(
          f.path +
          ": --nanovdb-codec fpN takes its tolerance from the bake's --target-error, and this file "
          "records none (vdbake:target_error, vdbake:expected_error); bake with --target-error E, or use "
          "fp16, fp8 or fp4");
  }
}

void printNanoReport(std::FILE* out, const std::string& path, NanoCodec codec, const NanoWriteReport& r,
                     const NanoBudgets& budgets) {
  std::fprintf(out, "wrote %s (%s): %s, %.3f s\n", path.c_str(), nanoCodecName(codec),
               formatBytes(static_cast<double>(r.bytes)).c_str(), r.seconds);
  for (const auto& g : r.grids) {
    std::fprintf(out, "  %s %s: %s, max error %.3g, RMSE %.3g", g.grid.c_str(), g.stored.c_str(),
                 formatBytes(static_cast<double>(g.bytes)).c_str(), g.maxError, g.rmse);
    if (g.stored == "fpN") std::fprintf(out, " (tolerance %.3g)", g.tolerance);
    for (const auto& b : budgets.grids)
      if (codec == NanoCodec::kFpN && b.grid == g.grid)
        std::fprintf(out, "; budget sqrt(%.3g^2 - %.3g^2) = %.3g (E from vdbake:target_error, s from %s)", b.target,
                     b.sampling, b.added, b.samplingKey.c_str());
    std::fprintf(out, "\n");
  }
}

}  // namespace

void runConvert(const ConvertRequest& args, std::FILE* out) {
  if (!args.nanovdb && !args.usd) throw RequestError("convert needs --nanovdb or --usd (or both)");
  if (!args.codec.empty() && !args.nanovdb) throw RequestError("--nanovdb-codec needs --nanovdb");
  if (!args.usdPath.empty() && !args.usd) throw RequestError("--usd-out needs --usd");
  const NanoCodec codec = namedNanoCodec(args.codec);
  VdbSequence seq;
  try {
    seq = findVdbSequence(args.inputs);
  } catch (const SequenceError& e) {
    throw RequestError(e.what());
  }
  if (seq.dir.empty()) seq.dir = ".";
  if (args.nanovdb) checkNanoInputs(seq, codec);
  // The layer is built (every file's grids compared) before anything is written, too.
  std::optional<UsdVolumeLayer> layer;
  std::string layerPath;
  if (args.usd) {
    std::vector<UsdVolumeFrame> frames;
    for (const auto& f : seq.files) frames.push_back({f.frame, f.path});
    UsdLayerSettings settings = usdSettingsOfVdb(seq.files.front().path, seq.stem);
    settings.animated = seq.numbered && (settings.animated || seq.files.size() > 1);
    try {
      layer = usdLayerFromFiles(settings, frames);
      layerPath =
          args.usdPath.empty() ? (std::filesystem::path(seq.dir) / (settings.name + ".usda")).string() : args.usdPath;
      usdaText(*layer, layerPath);  // a path USD cannot carry fails here, before any write
    } catch (const UsdInputError& e) {
      throw RequestError(e.what());
    } catch (const UsdPathError& e) {
      throw RequestError(e.what());
    }
  }
  OutputSet set;
  std::vector<std::pair<std::string, NanoWriteReport>> reports;
  std::vector<NanoBudgets> budgets;
  if (args.nanovdb) {
    for (const auto& f : seq.files) {
      const VdbContents in = readVdb(f.path);
      const std::string out = withExtension(f.path, ".nvdb");
      budgets.push_back(nanoBudgetsOf(*in.meta));
      reports.emplace_back(out, writeNanoVdb(set.add(out), in.grids, nanoWriteOptions(codec, budgets.back())));
    }
  }
  if (layer) writeUsda(set.add(layerPath), *layer);
  set.commitAll();
  for (size_t i = 0; i < reports.size(); ++i)
    printNanoReport(out, reports[i].first, codec, reports[i].second, budgets[i]);
  if (layer)
    std::fprintf(out, "wrote %s: Volume %s, %zu field%s, %zu frame%s\n", layerPath.c_str(),
                 usdIdentifier(layer->name).c_str(), layer->fields.size(), layer->fields.size() == 1 ? "" : "s",
                 layer->frames.size(), layer->frames.size() == 1 ? "" : "s");
}

}  // namespace vdbake::job
