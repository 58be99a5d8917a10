// vdbake compare: are two .vdb files the same grids, tile for tile? (Exit 0 same, 1 different.)

#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "io/grid_compare.h"
#include "io/vdb_file.h"

namespace vdbake::cli {
namespace {

struct CompareArgs {
  std::string a, b;
};

int runCompare(const CompareArgs& args) {
  const VdbContents a = readVdb(args.a);
  const VdbContents b = readVdb(args.b);
  const std::string difference = compareGridSets(a.grids, b.grids);
  if (!difference.empty()) {
    std::printf("%s and %s differ: %s\n", args.a.c_str(), args.b.c_str(), difference.c_str());
    return kExitRuntime;
  }
  std::printf("%s and %s hold identical grids (voxels, tiles, classes, transforms)\n", args.a.c_str(), args.b.c_str());
  return kExitOk;
}

}  // namespace

Command addCompareCommand(CLI::App& app) {
  auto args = std::make_shared<CompareArgs>();
  auto* cmd = app.add_subcommand("compare", "Compare two .vdb files grid by grid, tile for tile (exit 0 identical, 1 not)");
  cmd->add_option("a", args->a, "A .vdb file")->required();
  cmd->add_option("b", args->b, "Another .vdb file")->required();
  return {cmd, [args]() { return runCompare(*args); }};
}

}  // namespace vdbake::cli
