#include "cli/bake_accuracy.h"

#include <cstdio>
#include <stdexcept>

#include "cli/commands.h"
#include "io/probe_cache.h"

namespace vdbake::cli {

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

BakeSettings requestedSettings(const Recipe& recipe, bool half, const SamplingRequest& asked) {
  BakeSettings out;
  out.half = half;
  out.asked = asked;
  out.quality = recipe.quality;
  if (!overrideQuality(asked.quality, asked.precision, &out.quality)) {
    Quality unused;
    if (!asked.quality.empty() && !qualityPreset(asked.quality, &unused))
      throw UsageError("--quality " + asked.quality + ": presets are draft, preview, final, reference");
    throw UsageError("--precision " + asked.precision + ": expected float or double");
  }
  if (!asked.sampling.empty()) {
    const std::string flag = "--sampling " + asked.sampling;
    if (!asked.targetError.empty())
      throw UsageError(flag + " and --target-error " + asked.targetError + " both choose the sampling; use one");
    if (!asked.quality.empty()) throw UsageError(flag + " and --quality " + asked.quality + " both choose the sampling; use one");
    if (!asked.precision.empty())
      throw UsageError(flag + " and --precision " + asked.precision + " both choose the sampling; use one");
    out.quality = samplingQuality(recipe, asked.sampling);
  }
  return out;
}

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
  if (!asked.quality.empty())
    throw UsageError(source + " and --quality " + asked.quality + " both choose the sampling; use one");
  if (!asked.precision.empty())
    throw UsageError(source + " and --precision " + asked.precision + " both choose the sampling; use one");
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

}  // namespace vdbake::cli
