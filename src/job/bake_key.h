// The bake key: what identifies the files a bake produces (io/bake_output.h's outputsUpToDate
// compares it), built here alone from the settings and the bake request table
// (job/bake_request.cpp): each option's KeyRole says how it enters the key (half or full, the
// scope's voxels, the recipe hash, or a word of the settings' text), and the settings' text is
// its options' words in table order. The text is byte for byte what it was before the table built
// it (tests/bake_key_test.cpp fails when it changes or misses a keyed option); the program version
// in the key is what re-bakes finished bakes when a release changes what they would hold.
#pragma once

#include <string>

#include "bake/bake_settings.h"
#include "bake/culling.h"
#include "recipe/recipe.h"

namespace vdbake::job {

/// Identifies what a bake produces: recipe, overrides, options (half, the scope of the domain
/// and the settings' key text) and program version. Two bakes with the same key produce the same file.
std::string bakeKey(const Recipe& recipe, bool half, const std::string& scope);
/// What of the settings joins a key besides the recipe, half and the scope:
/// " quality Q precision P", then " target T" or " sampling S" when there is one.
std::string settingsKeyText(const BakeSettings& settings);
/// The key of a bake of the whole domain (also the key a farm's merged file carries).
std::string wholeBakeKey(const Recipe& recipe, const BakeSettings& settings);
/// The key of a --region bake: it names the voxels the region covers.
std::string regionBakeKey(const Recipe& recipe, const BakeSettings& settings, const VoxelRange& range);
/// The key of a farm part, its own (parts of one bake differ in it); `partSuffix`: ".part03of04".
std::string partBakeKey(const Recipe& recipe, const BakeSettings& settings, const std::string& partSuffix);

}  // namespace vdbake::job
