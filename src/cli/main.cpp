// vdbake: bakes procedural solid textures into sparse OpenVDB volumes.

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include "cli/commands.h"
#include "cli/openvdb_module.h"
#include "cli/standby.h"
#include "io/temp_registry.h"
#include "job/request_error.h"
#include "noise/noise.h"
#include "recipe/recipe.h"
#include "scene/scene_kinds.h"
#include "util/command_line.h"

namespace {

/// The last resort for an exception nothing caught (thrown where it cannot propagate: a
/// destructor, a noexcept function, a thread of our own): one line and exit 1 instead of
/// "terminate called" and an abort, and no temporary left behind.
[[noreturn]] void reportUncaught() {
  const char* what = "unknown exception";
  std::string text;
  if (const std::exception_ptr e = std::current_exception()) {
    try {
      std::rethrow_exception(e);
    } catch (const std::bad_alloc&) {
      what = "out of memory";
    } catch (const std::exception& ex) {
      text = ex.what();
      what = text.c_str();
    } catch (...) {
    }
  }
  std::fprintf(stderr, "error: %s\n", what);
  std::fflush(stderr);
  vdbake::removeRegisteredTemporaries();
  _exit(vdbake::cli::kExitRuntime);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace vdbake::cli;
  std::set_terminate(reportUncaught);
  vdbake::removeTemporariesOnSignals();
  // Before anything reads the registry; their factories load the OpenVDB module when a recipe
  // first uses one (`vdbake recipe` of a masked recipe).
  vdbake::scene::registerSceneKinds(&moduleSceneFactories);
  CLI::App app{"vdbake " VDBAKE_VERSION " - bake procedural solid textures into sparse OpenVDB volumes"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "vdbake " VDBAKE_VERSION, "Print the version (vdbake " VDBAKE_VERSION ") and exit");
  // The commands that need OpenVDB come from its module, loaded only when the command line
  // names one of them or none of list, recipe, set (--help lists every command; --standby
  // loads it before its command arrives, which is what it is for). See cli/openvdb_module.h.
  const OpenVdbModule* vdb = nullptr;
  try {
    if (needsOpenVdbModule(argc, argv)) vdb = &openVdbModule();
  } catch (const ModuleError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitRuntime;
  }
  using Add = Command (*)(CLI::App&);
  std::vector<Add> adds = {addListCommand, addRecipeCommand, addSetCommand};
  if (vdb)  // in today's order, which --help shows
    adds = {vdb->addBake,  addListCommand, vdb->addInfo,    vdb->addSlice, vdb->addTradeoff, vdb->addLevelSet,
            vdb->addMerge, vdb->addCompare, vdb->addFarm, vdb->addConvert, addRecipeCommand, addSetCommand};
  std::vector<Command> commands;
  for (Add add : adds) commands.push_back(add(app));
  app.footer(kStandbyHelp);
  try {
    if (isStandby(argc, argv)) {
      const std::optional<std::vector<std::string>> args = readStandbyCommand();
      if (!args) return kExitOk;  // closed unused
      app.name(argv[0]);
      std::vector<std::string> reversed(args->rbegin(), args->rend());  // CLI11 takes them last first
      app.parse(reversed);
    } else {
      app.parse(argc, argv);
    }
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "error: %s\nRun with --help for more information.\n", e.what());
    return kExitBadInput;
  } catch (const vdbake::CommandLineError& e) {
    std::fprintf(stderr, "error: --standby: %s\n", e.what());
    return kExitBadInput;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::system_error& e) {
    std::fprintf(stderr, "error: --standby: %s\n", e.what());
    return kExitRuntime;
  }
  if (const char* simd = std::getenv("VDBAKE_SIMD"); simd && *simd && !vdbake::noise::capTarget(simd)) {
    std::fprintf(stderr, "error: VDBAKE_SIMD=%s: not a SIMD target this CPU and build support (e.g. AVX3, AVX2, SSE4, SCALAR)\n", simd);
    return kExitBadInput;
  }
  for (auto& command : commands) {
    if (!command.app->parsed()) continue;
    try {
      return command.run();
    } catch (const vdbake::RecipeError& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      return kExitBadInput;
    } catch (const UsageError& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      return kExitBadInput;
    } catch (const vdbake::job::RequestError& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      return kExitBadInput;
    } catch (const std::bad_alloc&) {
      std::fprintf(stderr, "error: out of memory\n");
      return kExitRuntime;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      return kExitRuntime;
    } catch (...) {
      std::fprintf(stderr, "error: unknown exception\n");
      return kExitRuntime;
    }
  }
  return kExitBadInput;
}
