#include "cli/recipe_input.h"

#include "cli/commands.h"

namespace vdbake::cli {

void addRecipeInputOptions(CLI::App* cmd, RecipeInput& input) {
  cmd->add_option("recipe", input.path, "Recipe file (TOML), or - to read it from stdin")->required();
  cmd->add_option("--recipe-name", input.stdinName, "With -: the recipe's name in messages (NAME:line:col) and its default output stem");
  cmd->add_option("--base-dir", input.stdinBaseDir, "With -: the directory relative asset paths (meshes, level sets) resolve against");
}

void checkRecipeInput(const CLI::App* cmd, const RecipeInput& input) {
  if (input.isStdin()) return;
  for (const char* option : {"--recipe-name", "--base-dir"})
    if (cmd->count(option)) throw UsageError(std::string(option) + " applies only to a recipe read from stdin (-)");
}

}  // namespace vdbake::cli
