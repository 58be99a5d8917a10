// vdbake list: every node kind with its parameters (field/kind_listing.h, from the registry),
// every grid a recipe may bake (recipe/grid_type_listing.h, from the grid-type table) and the
// bake options (job/bake_request.h), as text, Markdown or JSON.

#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "field/kind_listing.h"
#include "job/bake_request.h"
#include "recipe/grid_type_listing.h"
#include "util/json.h"

namespace vdbake::cli {

Command addListCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("list", "List every node kind with its parameters, and every grid");
  auto markdown = std::make_shared<bool>(false);
  auto asJson = std::make_shared<bool>(false);
  cmd->add_flag("--markdown", *markdown, "Print the list as Markdown (docs/recipes.md's node reference)");
  cmd->add_flag("--json", *asJson, "Print the list as JSON (types, defaults, limits, slider ranges)")->excludes("--markdown");
  auto bakeOptions = std::make_shared<bool>(false);
  cmd->add_flag("--bake-options", *bakeOptions, "Print the bake options as a Markdown table (docs/cli.md's)")
      ->excludes("--markdown")
      ->excludes("--json");
  return {cmd, [markdown, asJson, bakeOptions]() {
    if (*bakeOptions) {
      std::printf("%s", job::bakeOptionsMarkdown().c_str());
    } else if (*asJson) {
      // For programs: the Blender add-on's property types and bake menus.
      json::Writer w;
      w.beginObject();
      field::writeKindsJson(w);
      writeGridTypesJson(w);
      job::writeBakeOptionsJson(w);
      w.end();
      std::printf("%s\n", w.str().c_str());
    } else {
      field::printKinds(stdout, *markdown);
      printGridTypes(stdout, *markdown);
    }
    return kExitOk;
  }};
}

}  // namespace vdbake::cli
