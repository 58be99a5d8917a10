// vdbake info: what a .vdb holds, and the recipe it was baked from (text, or `--json`); the
// report is io/vdb_info.h's.

#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/vdb_input.h"
#include "io/vdb_info.h"

namespace vdbake::cli {

Command addInfoCommand(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  auto showRecipe = std::make_shared<bool>(true);
  auto asJson = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand("info", "Show the grids, metadata and recipe of a .vdb");
  cmd->add_option("file", *path, "A .vdb file")->required();
  cmd->add_flag("--recipe,!--no-recipe", *showRecipe, "Print the stored recipe (default on)");
  cmd->add_flag("--json", *asJson, "One JSON object: grids, metadata, the bake's key, recipe name and quality");
  return {cmd, [path, showRecipe, asJson]() {
    const VdbContents c = openVdbArgument(*path);
    if (*asJson) printVdbInfoJson(stdout, *path, c, *showRecipe);
    else printVdbInfo(stdout, *path, c, *showRecipe);
    return kExitOk;
  }};
}

}  // namespace vdbake::cli
