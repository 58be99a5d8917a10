// vdbake recipe RECIPE --json: the recipe as resolved JSON, every editable value with its
// source location (the Blender add-on's view of a recipe; it never parses TOML itself).

#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/recipe_input.h"
#include "recipe/recipe_json.h"

namespace vdbake::cli {

Command addRecipeCommand(CLI::App& app) {
  auto input = std::make_shared<RecipeInput>();
  auto json = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand("recipe", "Validate a recipe and print it resolved, with source locations");
  addRecipeInputOptions(cmd, *input);
  cmd->add_flag("--json", *json, "Print JSON (the only form for now; README: Machine-readable output)")->required();
  // `json` rides along though the action never reads it: CLI11 writes the flag into it during
  // parse, after this function returns (ASan caught the write into freed memory).
  return {cmd, [cmd, input, json]() {
    checkRecipeInput(cmd, *input);
    const Recipe recipe = loadRecipe(*input, {});
    std::printf("%s\n", recipeJson(recipe).c_str());
    return kExitOk;
  }};
}

}  // namespace vdbake::cli
