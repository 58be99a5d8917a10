#include "job/target_resolution.h"

#include "bake/probe_boxes.h"
#include "io/probe_cache.h"

namespace vdbake::job {

TargetResolution resolveTargetError(const Recipe& recipe, const std::vector<int64_t>& frames,
                                    const std::vector<ErrorTarget>& targets, const ResolveOptions& options) {
  checkTargetGrids(recipe, targets);
  TargetResolution r;
  r.targets = targets;
  const std::string key = probeCacheKey(recipe, probeFrames(frames), formatTargets(targets));
  const std::string sidecar = options.cacheDir.empty() ? std::string() : probeCachePath(recipe, options.cacheDir);
  if (!sidecar.empty() && readProbeCache(sidecar, key, recipe, &r.figures)) {
    r.figures.fromCache = true;
  } else if (options.requireCache) {
    throw RecipeError("--target-error " + formatTargets(targets) + ": " +
                      (sidecar.empty() ? std::string("no output directory") : sidecar) +
                      " does not hold the farm's probe results for this recipe and target (missing, or of another "
                      "bake); write the job set again with vdbake farm");
  } else {
    r.figures = measureProbes(recipe, frames, options.threads);
    if (!sidecar.empty() && options.writeCache) writeProbeCache(sidecar, key, r.figures);
  }
  r.choice = chooseCandidate(recipe, r.figures, targets);
  return r;
}

}  // namespace vdbake::job
