// The frames a command works on: an animated recipe's, or a --frames subset of them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "recipe/recipe.h"

namespace vdbake::job {

/// The frames to bake: the recipe's, or the --frames subset of them ("12" or "10-20"); {0} for
/// an unanimated recipe. RequestError for a bad or out-of-range argument.
std::vector<int64_t> framesToBake(const Recipe& recipe, const std::string& arg);

}  // namespace vdbake::job
