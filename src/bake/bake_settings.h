// The settings a bake runs with, resolved once (from the command line, a farm's spec, a
// target error's probe). Every caller that names a bake (bake, its farm parts, farm's task list,
// the merge that carries a part's whole key) keys it from this one object (job/bake_key.h), so
// two spellings of one key cannot drift.
#pragma once

#include <stdexcept>
#include <string>

#include "recipe/recipe.h"

namespace vdbake {

/// The levers that choose the sampling, as they were given (empty: not given). The key records
/// them as given rather than the quality they resolve to, so keys made before stay the same.
struct SamplingRequest {
  std::string quality;      ///< --quality preset name
  std::string precision;    ///< --precision: float | double
  std::string sampling;     ///< --sampling: a target error's choice made elsewhere (a farm's)
  std::string targetError;  ///< --target-error as given (only checked: the key holds the resolved target)
};

struct BakeSettings {
  bool half = false;        ///< --half or the recipe's half
  Quality quality;          ///< the sampling the bake runs with, resolved
  SamplingRequest asked;    ///< what chose it
  std::string target;       ///< a target error resolved for this bake (formatTargets), "" when none
};

/// Sampling levers that cannot go together or do not exist (bad input: the CLI exits 2).
struct SettingsError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The quality of --target-error's candidate `name` (ss1, ss1-band, ss2, ... ss5-band: float
/// kernels, k^3 samples, band limit or not; adaptive[-band][@TOL]: bake/adaptive.h), exactly as
/// a resolution would choose it. Throws SettingsError naming the candidates for another name.
Quality samplingQuality(const Recipe& recipe, const std::string& name);

/// The settings `asked` for (bake's or a farm spec's levers): the recipe's quality under the
/// --quality preset and --precision, or, with --sampling, the candidate's quality (refusing
/// --quality and --precision beside it: SettingsError naming both; beside --target-error it is
/// a farm part's copy of the farm's resolution). A target error is resolved after
/// (cli/bake_accuracy.h, resolveBakeAccuracy).
BakeSettings requestedSettings(const Recipe& recipe, bool half, const SamplingRequest& asked);

}  // namespace vdbake
