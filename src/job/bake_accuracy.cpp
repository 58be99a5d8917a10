#include "job/bake_accuracy.h"

#include <cstdio>
#include <stdexcept>

#include "io/probe_cache.h"
#include "job/request_error.h"
#include "job/target_resolution.h"

namespace vdbake::job {
namespace {

std::vector<ErrorTarget> parsedTargets(const std::string& text) {
  try {
    return parseErrorTargets(text);
  } catch (const std::invalid_argument& e) {
    throw RequestError("--target-error " + text + ": " + e.what());
  }
}

/// A farm part (--sampling S beside --target-error E): the farm resolved E and wrote its probe
/// results into OUTDIR; the part reads them, at the frames the farm probed, and never probes, so
/// its accuracy metadata and key are the single bake's. Silent: the farm reported the choice.
BakeAccuracy farmResolution(const Recipe& recipe, const AccuracyRequest& request, BakeSettings* settings) {
  const SamplingRequest& asked = settings->asked;
  if (request.verify) throw RequestError("--verify is the single bake's: a farm part (--sampling with --target-error) does not verify");
  ResolveOptions options;
  options.threads = request.threads;
  options.cacheDir = request.outDir;
  options.writeCache = false;
  options.requireCache = true;
  const std::vector<ErrorTarget> targets = parsedTargets(asked.targetError);
  const std::vector<int64_t> frames = probedFramesOf(probeCachePath(recipe, request.outDir));
  BakeAccuracy out;
  out.resolution = resolveTargetError(recipe, frames.empty() ? std::vector<int64_t>{0} : frames, targets, options);
  if (out.resolution->choice.candidate != asked.sampling)
    throw RequestError("--sampling " + asked.sampling + " with --target-error " + asked.targetError + ": the farm's probe results in " +
                     request.outDir + " chose " + out.resolution->choice.candidate);
  settings->quality = out.resolution->choice.quality;
  settings->target = formatTargets(out.resolution->targets);
  return out;
}

}  // namespace

std::string BakeAccuracy::expectedError() const {
  const std::string expected = expectedErrorText(resolution ? &*resolution : nullptr);
  return verification ? expected + "; measured " + measuredErrorText(*resolution, *verification) : expected;
}

std::vector<std::pair<std::string, std::string>> BakeAccuracy::metadata() const {
  auto m = resolutionMetadata(resolution ? &*resolution : nullptr);
  if (verification)
    for (auto& kv : verifyMetadata(*resolution, *verification)) m.push_back(std::move(kv));
  return m;
}

BakeAccuracy resolveBakeAccuracy(const Recipe& recipe, const std::vector<int64_t>& frames, const AccuracyRequest& request,
                                 BakeSettings* settings) {
  BakeAccuracy out;
  const SamplingRequest& asked = settings->asked;
  if (!asked.sampling.empty() && asked.targetError.empty()) return out;  // a sampling given explicitly
  if (!asked.sampling.empty()) return farmResolution(recipe, request, settings);
  std::vector<ErrorTarget> targets;
  std::string source;  // who asked, for messages
  if (!asked.targetError.empty()) {
    source = "--target-error " + asked.targetError;
    targets = parsedTargets(asked.targetError);
    if (!recipe.samplingLocation.empty())
      throw RequestError(source + " and " + recipe.samplingLocation +
                       " both choose the sampling; drop one (--target-error picks supersampling and band limit itself)");
  } else if (recipe.targetError > 0) {
    source = recipe.targetErrorLocation + ": [quality] target_error";
    targets = {ErrorTarget{primaryGridName(), recipe.targetError}};
  } else {
    if (request.verify) throw RequestError("--verify needs --target-error E (or [quality] target_error): it measures the error against the target");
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
  if (request.verify && !request.dryRun) {
    out.verification = verifyResolution(recipe, *out.resolution, request.threads);
    std::fprintf(request.report, "verify: %s, took %.2f s\n", measuredErrorText(*out.resolution, *out.verification).c_str(),
                 out.verification->figures.seconds);
  }
  return out;
}

}  // namespace vdbake::job
