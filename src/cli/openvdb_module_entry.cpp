// The OpenVDB module's entry point (see openvdb_module.h): its commands and scene factories.

#include <openvdb/openvdb.h>

#include <cstdio>

#include "bake/bake_settings.h"
#include "cli/openvdb_module.h"
#include "scene/scene_factories.h"

namespace vdbake::cli {
namespace {

/// The library's bad input (SettingsError, as UsageError is the CLI's) is exit 2; main, which
/// knows no bake types, handles everything else.
template <Command (*add)(CLI::App&)>
Command withSettingsErrors(CLI::App& app) {
  Command command = add(app);
  command.run = [run = std::move(command.run)]() {
    try {
      return run();
    } catch (const SettingsError& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      return kExitBadInput;
    }
  };
  return command;
}

}  // namespace
}  // namespace vdbake::cli

extern "C" const vdbake::cli::OpenVdbModule* vdbake_openvdb_module() {
  using namespace vdbake::cli;
  openvdb::initialize();  // what every command of the module needs; once, at load
  static const OpenVdbModule module{VDBAKE_VERSION,
                                    &withSettingsErrors<addBakeCommand>,
                                    &withSettingsErrors<addInfoCommand>,
                                    &withSettingsErrors<addSliceCommand>,
                                    &withSettingsErrors<addTradeoffCommand>,
                                    &withSettingsErrors<addLevelSetCommand>,
                                    &withSettingsErrors<addMergeCommand>,
                                    &withSettingsErrors<addCompareCommand>,
                                    &withSettingsErrors<addFarmCommand>,
                                    &withSettingsErrors<addConvertCommand>,
                                    &vdbake::scene::linkedSceneFactories()};
  return &module;
}
