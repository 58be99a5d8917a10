// The bake key built from the bake request table (job/bake_key.h). A finished bake stays up to
// date only while its key is byte for byte what it was, so the key is checked against the former
// composition (BakeSettings::keyText and bakeKey at e3f135e, copied below) over every combination
// of the levers and scopes, and every option the table gives a key role must move the key: an
// option added to the table with a key role fails here until the key reads it.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "bake/region.h"
#include "job/bake_key.h"
#include "job/bake_request.h"
#include "recipe/hash.h"

namespace vdbake::job {
namespace {

/// 40 x 24 x 16 voxels of a constant field: the key reads the recipe's hash, not its voxels.
Recipe flat(const std::vector<std::string>& overrides = {}) {
  const char* text =
      "name = \"flat\"\n[domain]\nmin = [0, 0, 0]\nmax = [40, 24, 16]\nvoxel_size = 1\n"
      "[fields.f]\ntype = \"constant\"\nvalue = 0.5\n[grids.density]\nfield = \"f\"\n";
  return parseRecipe(text, "flat.toml", overrides);
}

/// The key text as it was composed before the table built it (bake/bake_settings.cpp, e3f135e).
std::string formerKeyText(const BakeSettings& s) {
  return " quality " + s.asked.quality + " precision " + s.asked.precision +
         (s.asked.sampling.empty() || !s.target.empty() ? "" : " sampling " + s.asked.sampling) +
         (s.target.empty() ? "" : " target " + s.target);
}

/// The key as it was composed from the text (bake/bake_settings.cpp's bakeKey, e3f135e).
std::string formerKey(const Recipe& r, bool half, const std::string& scope) {
  return toHex(fnv1a64(r.hash + (half ? " half " : " full ") + "region " + scope + " " + VDBAKE_VERSION));
}

TEST(BakeKey, TextIsTheFormerSpelling) {
  BakeSettings s;
  EXPECT_EQ(settingsKeyText(s), " quality  precision ");
  s.asked.quality = "final";
  s.asked.precision = "double";
  EXPECT_EQ(settingsKeyText(s), " quality final precision double");
  s.asked = {};
  s.asked.sampling = "ss2-band";
  EXPECT_EQ(settingsKeyText(s), " quality  precision  sampling ss2-band");
  s.asked.sampling.clear();
  s.target = "density=0.01";
  EXPECT_EQ(settingsKeyText(s), " quality  precision  target density=0.01");
  // A farm part's --sampling beside the target it resolves: the single bake's key.
  s.asked.sampling = "ss3-band";
  EXPECT_EQ(settingsKeyText(s), " quality  precision  target density=0.01");
}

TEST(BakeKey, EveryCombinationKeysAsBefore) {
  const Recipe r = flat();
  const VoxelRange box{{0, 8, 0}, {15, 23, 15}};
  int checked = 0;
  for (const char* quality : {"", "draft", "final"})
    for (const char* precision : {"", "double"})
      for (const char* sampling : {"", "ss2-band", "adaptive@0.01"})
        for (const char* target : {"", "density=0.01"})
          for (bool half : {false, true}) {
            BakeSettings s;
            s.half = half;
            s.asked = {quality, precision, sampling, target};
            s.target = target;
            const std::string former = formerKeyText(s);
            EXPECT_EQ(settingsKeyText(s), former);
            EXPECT_EQ(wholeBakeKey(r, s), formerKey(r, half, "all" + former));
            EXPECT_EQ(regionBakeKey(r, s, box), formerKey(r, half, describeRange(box) + former));
            EXPECT_EQ(partBakeKey(r, s, ".part02of04"), formerKey(r, half, "part.part02of04" + former));
            ++checked;
          }
  EXPECT_EQ(checked, 72);
}

/// Sets what option `name` keys with in `s`; false for an option this test does not know.
bool setKeyed(BakeSettings& s, const std::string& name, const std::string& value) {
  if (name == "quality") s.asked.quality = value;
  else if (name == "precision") s.asked.precision = value;
  else if (name == "sampling") s.asked.sampling = value;
  else if (name == "target_error") s.asked.targetError = s.target = value;
  else return false;
  return true;
}

TEST(BakeKey, EveryOptionWithAKeyRoleMovesTheKey) {
  const Recipe r = flat();
  const BakeSettings plain;
  const std::string plainKey = wholeBakeKey(r, plain);
  std::set<std::string> half, scope, recipe;
  for (const BakeOption& o : bakeOptions()) {
    switch (o.key) {
      case KeyRole::kSampling:
      case KeyRole::kSamplingGiven:
      case KeyRole::kTarget: {
        BakeSettings s;
        const std::string value = std::string("value-of-") + o.name;
        ASSERT_TRUE(setKeyed(s, o.name, value)) << o.name << " has a key role; check it here";
        EXPECT_NE(settingsKeyText(s).find(" " + value), std::string::npos) << o.name << ": " << settingsKeyText(s);
        EXPECT_NE(wholeBakeKey(r, s), plainKey) << o.name;
        break;
      }
      case KeyRole::kHalf: half.insert(o.name); break;
      case KeyRole::kScope: scope.insert(o.name); break;
      case KeyRole::kRecipe: recipe.insert(o.name); break;
      case KeyRole::kNone: break;
    }
  }
  // The structural roles: half or full, the voxels covered, the recipe's hash.
  EXPECT_EQ(half, std::set<std::string>({"half"}));
  BakeSettings halfSettings;
  halfSettings.half = true;
  EXPECT_NE(wholeBakeKey(r, halfSettings), plainKey);
  EXPECT_EQ(scope, std::set<std::string>({"region", "parts", "part"}));
  const VoxelRange box{{0, 8, 0}, {15, 23, 15}};
  std::set<std::string> keys = {plainKey, regionBakeKey(r, plain, box), partBakeKey(r, plain, ".part02of04"),
                                partBakeKey(r, plain, ".part03of04")};
  EXPECT_EQ(keys.size(), 4u);
  EXPECT_EQ(recipe, std::set<std::string>({"set", "frames"}));
  EXPECT_NE(wholeBakeKey(flat({"fields.f.value=0.25"}), plain), plainKey);
  // The resolved quality is not in the key (the arguments that chose it are).
  BakeSettings resolved;
  resolved.quality.supersample = 4;
  EXPECT_EQ(wholeBakeKey(r, resolved), plainKey);
}

}  // namespace
}  // namespace vdbake::job
