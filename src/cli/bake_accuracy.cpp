#include "cli/bake_accuracy.h"

#include <cstdio>
#include <stdexcept>

#include "cli/commands.h"
#include "io/probe_cache.h"

namespace vdbake::cli {

std::string BakeAccuracy::keyPart() const {
  return resolution ? " target " + formatTargets(resolution->targets) : std::string();
}

std::string BakeAccuracy::expectedError() const { return expectedErrorText(resolution ? &*resolution : nullptr); }

std::vector<std::pair<std::string, std::string>> BakeAccuracy::metadata() const { return resolutionMetadata(resolution ? &*resolution : nullptr); }

Quality samplingQuality(const Recipe& recipe, const std::string& name) {
  std::string names;
  for (const TargetCandidate& c : targetCandidates(recipe)) {
    if (c.name == name) return c.quality;
    names += (names.empty() ? "" : ", ") + c.name;
  }
  throw UsageError("--sampling " + name + ": expected one of " + names + " (what --target-error chooses from)");
}

BakeAccuracy resolveBakeAccuracy(const Recipe& recipe, const std::vector<int64_t>& frames, const AccuracyRequest& request,
                                 Quality* quality) {
  BakeAccuracy out;
  if (!request.sampling.empty()) {
    const std::string flag = "--sampling " + request.sampling;
    if (!request.targetError.empty())
      throw UsageError(flag + " and --target-error " + request.targetError + " both choose the sampling; use one");
    if (!request.quality.empty()) throw UsageError(flag + " and --quality " + request.quality + " both choose the sampling; use one");
    if (!request.precision.empty())
      throw UsageError(flag + " and --precision " + request.precision + " both choose the sampling; use one");
    *quality = samplingQuality(recipe, request.sampling);
    return out;
  }
  std::vector<ErrorTarget> targets;
  std::string source;  // who asked, for messages
  if (!request.targetError.empty()) {
    source = "--target-error " + request.targetError;
    try {
      targets = parseErrorTargets(request.targetError);
    } catch (const std::invalid_argument& e) {
      throw UsageError(source + ": " + e.what());
    }
    if (!recipe.samplingLocation.empty())
      throw UsageError(source + " and " + recipe.samplingLocation +
                       " both choose the sampling; drop one (--target-error picks supersampling and band limit itself)");
  } else if (recipe.targetError > 0) {
    source = recipe.targetErrorLocation + ": [quality] target_error";
    targets = {ErrorTarget{primaryGridName(), recipe.targetError}};
  } else {
    return out;
  }
  if (!request.quality.empty())
    throw UsageError(source + " and --quality " + request.quality + " both choose the sampling; use one");
  if (!request.precision.empty())
    throw UsageError(source + " and --precision " + request.precision + " both choose the sampling; use one");
  ResolveOptions options;
  options.threads = request.threads;
  options.cacheDir = request.outDir;
  options.writeCache = !request.dryRun;
  out.resolution = resolveTargetError(recipe, frames, targets, options);
  *quality = out.resolution->choice.quality;
  std::fprintf(request.report, "%s\n", describeResolution(*out.resolution).c_str());
  return out;
}

}  // namespace vdbake::cli
