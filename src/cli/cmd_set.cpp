// vdbake set RECIPE key=value ...: writes values into the recipe file in place (by each value's
// source location; comments, order and spacing kept), after checking the result is a valid
// recipe. With "-" it reads stdin and prints the rewritten text (the add-on's Text datablocks).

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <stdexcept>

#include "cli/commands.h"
#include "cli/recipe_input.h"
#include "io/atomic_file.h"
#include "recipe/recipe_edit.h"

namespace vdbake::cli {
namespace {

void writeText(const std::string& path, const std::string& text) {
  AtomicFile file(path);
  {
    std::ofstream out(file.tempPath(), std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw std::runtime_error(path + ": cannot write the recipe (" + std::strerror(errno) + ")");
  }
  file.commit();
}

}  // namespace

Command addSetCommand(CLI::App& app) {
  auto input = std::make_shared<RecipeInput>();
  auto assignments = std::make_shared<std::vector<std::string>>();
  auto* cmd = app.add_subcommand("set", "Rewrite recipe values in place: vdbake set marble.toml fields.turb.octaves=4");
  addRecipeInputOptions(cmd, *input);
  cmd->add_option("assignments", *assignments, "key=value, the keys --set takes (repeatable)")->required();
  return {cmd, [cmd, input, assignments]() {
    checkRecipeInput(cmd, *input);
    const std::string path = input->isStdin() ? input->stdinName : input->path;
    const std::string text = readRecipeText(*input);
    const std::string edited = setRecipeValues(text, path, *assignments);
    // The edit must leave a recipe that bakes: the same checks as a bake, before anything is written.
    if (input->isStdin()) parseRecipe(edited, path, {}, input->stdinBaseDir);
    else parseRecipe(edited, path, {});
    if (input->isStdin()) std::fwrite(edited.data(), 1, edited.size(), stdout);
    else writeText(input->path, edited);
    return kExitOk;
  }};
}

}  // namespace vdbake::cli
