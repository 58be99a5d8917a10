// vdbake compare: are two .vdb files the same grids, tile for tile? It answers as diff does, for
// this command alone, so that a script cannot read a typo as "they differ": exit 0 the same, 1
// they differ, 2 trouble (a missing, unreadable or damaged file; a bad command line, which CLI11
// and main already answer with 2).

#include <cstdio>
#include <exception>
#include <memory>
#include <new>
#include <string>

#include "cli/commands.h"
#include "io/grid_compare.h"
#include "io/vdb_file.h"

namespace vdbake::cli {
namespace {

constexpr int kSame = 0;
constexpr int kDiffer = 1;
constexpr int kTrouble = 2;

struct CompareArgs {
  std::string a, b;
};

int runCompare(const CompareArgs& args) {
  std::string difference;
  try {
    const VdbContents a = readVdb(args.a);
    const VdbContents b = readVdb(args.b);
    difference = compareGridSets(a.grids, b.grids);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "error: out of memory\n");
    return kTrouble;
  } catch (const std::exception& e) {  // main would answer 1, which here means "they differ"
    std::fprintf(stderr, "error: %s\n", e.what());
    return kTrouble;
  }
  if (!difference.empty()) {
    std::printf("%s and %s differ: %s\n", args.a.c_str(), args.b.c_str(), difference.c_str());
    return kDiffer;
  }
  std::printf("%s and %s hold identical grids (voxels, tiles, classes, transforms)\n", args.a.c_str(), args.b.c_str());
  return kSame;
}

}  // namespace

Command addCompareCommand(CLI::App& app) {
  auto args = std::make_shared<CompareArgs>();
  auto* cmd = app.add_subcommand(
      "compare", "Compare two .vdb files grid by grid, tile for tile (exit 0 identical, 1 they differ, 2 trouble)");
  cmd->add_option("a", args->a, "A .vdb file")->required();
  cmd->add_option("b", args->b, "Another .vdb file")->required();
  return {cmd, [args]() { return runCompare(*args); }};
}

}  // namespace vdbake::cli
