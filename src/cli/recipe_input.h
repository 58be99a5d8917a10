// The recipe argument every recipe-reading command shares: a file, or "-" for stdin with
// --recipe-name (for messages, NAME:line:col) and --base-dir (for relative asset paths).
#pragma once

#include <CLI/CLI.hpp>

#include "recipe/recipe.h"

namespace vdbake::cli {

void addRecipeInputOptions(CLI::App* cmd, RecipeInput& input);
/// Refuses --recipe-name / --base-dir without "-" (they would be silently ignored). UsageError.
void checkRecipeInput(const CLI::App* cmd, const RecipeInput& input);

}  // namespace vdbake::cli
