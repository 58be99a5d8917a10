#include "bake/bake_settings.h"

#include "bake/adaptive.h"
#include "bake/target_error.h"

namespace vdbake {

Quality samplingQuality(const Recipe& recipe, const std::string& name) {
  Quality adaptive;
  try {
    if (parseAdaptiveName(name, &adaptive)) return adaptive;
  } catch (const std::invalid_argument& e) {
    throw SettingsError(e.what());
  }
  std::string names;
  for (const TargetCandidate& c : targetCandidates(recipe)) {
    if (c.quality.adaptiveTolerance > 0) continue;
    if (c.name == name) return c.quality;
    names += (names.empty() ? "" : ", ") + c.name;
  }
  throw SettingsError("--sampling " + name + ": expected one of " + names +
                      ", adaptive[-band][@TOL] (what --target-error chooses from)");
}

BakeSettings requestedSettings(const Recipe& recipe, bool half, const SamplingRequest& asked) {
  BakeSettings out;
  out.half = half;
  out.asked = asked;
  out.quality = recipe.quality;
  if (!overrideQuality(asked.quality, asked.precision, &out.quality)) {
    Quality unused;
    if (!asked.quality.empty() && !qualityPreset(asked.quality, &unused))
      throw SettingsError("--quality " + asked.quality + ": presets are draft, preview, final, reference");
    throw SettingsError("--precision " + asked.precision + ": expected float or double");
  }
  if (!asked.sampling.empty()) {
    // Beside --target-error, --sampling is a farm part's: the farm's resolution of that target
    // (cli/bake_accuracy.h reads and checks it).
    const std::string flag = "--sampling " + asked.sampling;
    if (!asked.quality.empty()) throw SettingsError(flag + " and --quality " + asked.quality + " both choose the sampling; use one");
    if (!asked.precision.empty())
      throw SettingsError(flag + " and --precision " + asked.precision + " both choose the sampling; use one");
    out.quality = samplingQuality(recipe, asked.sampling);
  }
  return out;
}

}  // namespace vdbake
