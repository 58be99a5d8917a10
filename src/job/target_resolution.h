// A target error resolved to one sampling (bake/target_error.h) through the sidecar of probe
// results (io/probe_cache.h: `NAME.probe` in the output directory), so a re-bake with the same
// recipe, overrides, frames and target does not probe again, and a farm's parts read the farm's.
#pragma once

#include <string>
#include <vector>

#include "bake/target_error.h"

namespace vdbake::job {

struct ResolveOptions {
  int threads = 0;
  /// Where the sidecar of probe results lives (`NAME.probe` inside); empty: none.
  std::string cacheDir;
  bool writeCache = true;  ///< false: read the sidecar only (a dry run writes nothing)
  /// Never probe: a sidecar that does not hold this resolution is a RecipeError (a farm part
  /// reading its farm's resolution).
  bool requireCache = false;
};

/// Resolves `targets` for the frames `frames` of `recipe` to one Quality: reads the sidecar
/// when it holds this recipe hash (overrides included), these frames and targets, else probes
/// and writes it. Throws as chooseCandidate (and checkTargetGrids, before any probe).
TargetResolution resolveTargetError(const Recipe& recipe, const std::vector<int64_t>& frames,
                                    const std::vector<ErrorTarget>& targets, const ResolveOptions& options);

}  // namespace vdbake::job
