#include "bake/bake_settings.h"

#include "bake/region.h"
#include "recipe/hash.h"

namespace vdbake {

std::string BakeSettings::keyText() const {
  // An empty --sampling and no target add nothing, so keys made before either existed stay.
  return " quality " + asked.quality + " precision " + asked.precision +
         (asked.sampling.empty() ? "" : " sampling " + asked.sampling) + (target.empty() ? "" : " target " + target);
}

std::string BakeSettings::wholeKey(const Recipe& recipe) const { return bakeKey(recipe, half, "all" + keyText()); }

std::string BakeSettings::regionKey(const Recipe& recipe, const VoxelRange& range) const {
  return bakeKey(recipe, half, describeRange(range) + keyText());
}

std::string BakeSettings::partKey(const Recipe& recipe, const std::string& partSuffix) const {
  return bakeKey(recipe, half, "part" + partSuffix + keyText());
}

std::string bakeKey(const Recipe& recipe, bool half, const std::string& scope) {
  const std::string s = recipe.hash + (half ? " half " : " full ") + "region " + scope + " " + VDBAKE_VERSION_STRING;
  return toHex(fnv1a64(s));
}

}  // namespace vdbake
