// vdbake in two pieces. The executable holds what runs without OpenVDB: the kernels, fields and
// recipes, the write layer, and the commands list, recipe and set. Everything that reads or
// writes volumes (scene, bake, io and the commands bake, info, slice, tradeoff, levelset, merge,
// compare, farm, convert) is the OpenVDB module, vdbake_openvdb.so beside the executable, loaded only for
// those commands. Loading libopenvdb costs about 60 ms of dynamic linking (64 k relocations, most
// of them its vtables and typeinfo, resolved whatever the binding mode), far more than the
// commands that do not need it take to run (README: "Start-up").
//
// The module resolves its references to the executable's code against the executable (which
// exports its symbols), so there is one copy of every room: one registry, one temporary list.
#pragma once

#include <stdexcept>

#include "cli/commands.h"
#include "scene/scene_kinds.h"

namespace vdbake::cli {

/// What the module hands the executable. The executable and its module come from one build:
/// `version` is checked, and the layout of this struct is the build's own.
struct OpenVdbModule {
  const char* version;  ///< VDBAKE_VERSION of the module's build
  Command (*addBake)(CLI::App&);
  Command (*addInfo)(CLI::App&);
  Command (*addSlice)(CLI::App&);
  Command (*addTradeoff)(CLI::App&);
  Command (*addLevelSet)(CLI::App&);
  Command (*addMerge)(CLI::App&);
  Command (*addCompare)(CLI::App&);
  Command (*addFarm)(CLI::App&);
  Command (*addConvert)(CLI::App&);
  const scene::SceneFactories* sceneFactories;
};

/// The module could not be loaded (missing, unreadable, from another build): a runtime failure.
struct ModuleError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Loads the module from the executable's directory (once; OpenVDB is initialised then) and
/// returns it. Throws ModuleError.
const OpenVdbModule& openVdbModule();

/// The scene kinds' factories, from the module (loaded on the first call): the source main
/// registers the scene kinds with.
const scene::SceneFactories& moduleSceneFactories();

/// Whether this command line needs the module before it is parsed: every command but list,
/// recipe and set, and a command line naming none (`--help` lists every command, `--standby`
/// is to be warm for any); `--version` alone does not. Top-level options take no values, so
/// the subcommand is the first argument that is not an option.
bool needsOpenVdbModule(int argc, char** argv);

}  // namespace vdbake::cli

/// The module's one entry point (openvdb_module_entry.cpp).
extern "C" const vdbake::cli::OpenVdbModule* vdbake_openvdb_module();
