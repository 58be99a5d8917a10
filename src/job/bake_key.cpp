#include "job/bake_key.h"

#include <stdexcept>

#include "bake/region.h"
#include "job/bake_request.h"
#include "recipe/hash.h"

namespace vdbake::job {
namespace {

/// The value a keyed sampling option enters the key with, from the settings the bake resolved.
std::string keyedValue(const BakeSettings& s, const BakeOption& o) {
  const std::string name = o.name;
  if (name == "quality") return s.asked.quality;
  if (name == "precision") return s.asked.precision;
  if (name == "sampling") return s.asked.sampling;
  if (name == "target_error") return s.target;  // the resolved targets (formatTargets), not the text given
  throw std::logic_error("bake option `" + name + "` has a key role in job/bake_request.cpp, but job/bake_key.cpp "
                         "does not read its value from the settings");
}

}  // namespace

std::string bakeKey(const Recipe& recipe, bool half, const std::string& scope) {
  const std::string s = recipe.hash + (half ? " half " : " full ") + "region " + scope + " " + VDBAKE_VERSION;
  return toHex(fnv1a64(s));
}

std::string settingsKeyText(const BakeSettings& settings) {
  std::string text;
  for (const BakeOption& o : bakeOptions()) {
    switch (o.key) {
      case KeyRole::kSampling:  // in keys since the first: even empty, so those keys stay
        text += std::string(" ") + o.name + " " + keyedValue(settings, o);
        break;
      case KeyRole::kSamplingGiven: {
        // Absent when not given, so keys made before the option existed stay; a resolved target
        // names the sampling it chose (a farm part's --sampling beside it keys as the single bake).
        const std::string value = keyedValue(settings, o);
        if (!value.empty() && settings.target.empty()) text += std::string(" ") + o.name + " " + value;
        break;
      }
      case KeyRole::kTarget:
        if (const std::string value = keyedValue(settings, o); !value.empty()) text += " target " + value;
        break;
      case KeyRole::kNone:  // how, not what, is baked
      case KeyRole::kHalf:  // bakeKey's half or full
      case KeyRole::kScope:  // the key's scope: the caller's whole, region or part
      case KeyRole::kRecipe:  // the recipe's hash
        break;
    }
  }
  return text;
}

std::string wholeBakeKey(const Recipe& recipe, const BakeSettings& settings) {
  return bakeKey(recipe, settings.half, "all" + settingsKeyText(settings));
}

std::string regionBakeKey(const Recipe& recipe, const BakeSettings& settings, const VoxelRange& range) {
  return bakeKey(recipe, settings.half, describeRange(range) + settingsKeyText(settings));
}

std::string partBakeKey(const Recipe& recipe, const BakeSettings& settings, const std::string& partSuffix) {
  return bakeKey(recipe, settings.half, "part" + partSuffix + settingsKeyText(settings));
}

}  // namespace vdbake::job
