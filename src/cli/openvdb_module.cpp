#include "cli/openvdb_module.h"

#include <dlfcn.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <system_error>

namespace vdbake::cli {
namespace {

/// The module's path: beside the executable (/proc/self/exe, so a symlink to vdbake on PATH
/// still finds it).
std::string modulePath() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw ModuleError("cannot find the vdbake executable's directory (/proc/self/exe: " + ec.message() + ")");
  return (exe.parent_path() / VDBAKE_OPENVDB_MODULE).string();
}

const OpenVdbModule& load() {
  const std::string path = modulePath();
  // RTLD_NOW: a module that cannot bind fails here, with the symbol's name, not mid-command.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw ModuleError(std::string("cannot load vdbake's OpenVDB module: ") + dlerror());
  using Entry = const OpenVdbModule* (*)();
  const auto entry = reinterpret_cast<Entry>(dlsym(handle, "vdbake_openvdb_module"));
  if (!entry) throw ModuleError(path + " is not vdbake's OpenVDB module (no vdbake_openvdb_module)");
  const OpenVdbModule* module = entry();
  if (std::strcmp(module->version, VDBAKE_VERSION) != 0)
    throw ModuleError(path + " is from vdbake " + module->version + ", this is vdbake " VDBAKE_VERSION);
  return *module;  // never unloaded: its code runs until exit
}

}  // namespace

const OpenVdbModule& openVdbModule() {
  static const OpenVdbModule& module = load();  // a failed load throws, and the next call tries again
  return module;
}

const scene::SceneFactories& moduleSceneFactories() { return *openVdbModule().sceneFactories; }

bool needsOpenVdbModule(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg.empty() || arg[0] != '-') return arg != "list" && arg != "recipe" && arg != "set";
  }
  return !(argc == 2 && std::string_view(argv[1]) == "--version");
}

}  // namespace vdbake::cli
