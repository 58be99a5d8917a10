// vdbake bake: recipe -> sparse VDB grids + preview slices. Maps its arguments to a bake request
// and prints the bake's events (job/bake_job.h does the bake).

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/bake_request_options.h"
#include "cli/commands.h"
#include "cli/json_bake_events.h"
#include "cli/recipe_input.h"
#include "cli/text_bake_events.h"
#include "job/bake_job.h"

namespace vdbake::cli {
namespace {

using job::BakeEventList;

struct BakeArgs {
  RecipeInput input;
  job::BakeRequest request;  ///< every other option (job/bake_request.h)
};

/// The text printer, and in JSON mode the JSON printer after it (human text then goes to stderr,
/// and progress to JSON only). Every failure is an error event too (main still prints it).
int runBakeReporting(const BakeArgs& args) {
  const std::string& progress = args.request.text("progress");
  const bool json = progress == "json";
  std::FILE* text = json ? stderr : stdout;
  TextBakeEvents textEvents(text, progress == "text", args.request.flag("stats"));
  JsonBakeEvents jsonEvents;
  BakeEventList events(json ? std::vector<BakeEvents*>{&textEvents, &jsonEvents} : std::vector<BakeEvents*>{&textEvents});
  try {
    job::runBake(args.input, args.request, events, text);
    return kExitOk;
  } catch (const std::exception& e) {
    events.error(e.what());
    throw;
  }
}

}  // namespace

Command addBakeCommand(CLI::App& app) {
  auto args = std::make_shared<BakeArgs>();
  auto* cmd = app.add_subcommand("bake", "Bake a recipe into a .vdb and preview slices");
  addRecipeInputOptions(cmd, args->input);
  addBakeRequestOptions(*cmd, args->request, job::kBake);
  return {cmd, [cmd, args]() {
    checkRecipeInput(cmd, args->input);
    return runBakeReporting(*args);
  }};
}

}  // namespace vdbake::cli
