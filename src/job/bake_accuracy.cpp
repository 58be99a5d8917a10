#include "job/bake_accuracy.h"

#include <cstdio>
#include <stdexcept>

#include "job/request_error.h"
#include "io/probe_cache.h"

namespace vdbake::job {

std::string BakeAccuracy::expectedError() const { return expectedErrorText(resolution ? &*resolution : nullptr); }

std::vector<std::pair<std::string, std::string>> BakeAccuracy::metadata() const { return resolutionMetadata(resolution ? &*resolution : nullptr); }

BakeAccuracy resolveBakeAccuracy(const Recipe& recipe, const std::vector<int64_t>& frames, const AccuracyRequest& request,
                                 BakeSettings* settings) {
  BakeAccuracy out;
  const SamplingRequest& asked = settings->asked;
  if (!asked.sampling.empty()) return out;  // the sampling is a target's resolution made elsewhere
  std::vector<ErrorTarget> targets;
  std::string source;  // who asked, for messages
  if (!asked.targetError.empty()) {
    source = "--target-error " + asked.targetError;
    try {
      targets = parseErrorTargets(asked.targetError);
    } catch (const std::invalid_argument& e) {
      throw RequestError(source + ": " + e.what());
    }
    if (!recipe.samplingLocation.empty())
      throw RequestError(source + " and " + recipe.samplingLocation +
                       " both choose the sampling; drop one (--target-error picks supersampling and band limit itself)");
  } else if (recipe.targetError > 0) {
    source = recipe.targetErrorLocation + ": [quality] target_error";
    targets = {ErrorTarget{primaryGridName(), recipe.targetError}};
  } else {
    return out;
  }
  if (!asked.quality.empty())
    throw RequestError(source + " and --quality " + asked.quality + " both choose the sampling; use one");
  if (!asked.precision.empty())
    throw RequestError(source + " and --precision " + asked.precision + " both choose the sampling; use one");
  ResolveOptions options;
  options.threads = request.threads;
  options.cacheDir = request.outDir;
  options.writeCache = !request.dryRun;
  out.resolution = resolveTargetError(recipe, frames, targets, options);
  settings->quality = out.resolution->choice.quality;
  settings->target = formatTargets(out.resolution->targets);
  std::fprintf(request.report, "%s\n", describeResolution(*out.resolution).c_str());
  return out;
}

}  // namespace vdbake::job
