// `vdbake farm`: the task graph of a farm bake (frames x parts, then a merge per frame) and the
// self-contained job set that runs it on Slurm. Every setting a task uses is resolved here,
// once, and passed explicitly on each task's command line.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bake/partition.h"
#include "io/bake_output.h"
#include "recipe/recipe.h"

namespace vdbake::cli {

/// What a farm bake is: the recipe snapshot and the bake options every task passes on.
struct FarmSpec {
  std::string vdbake;    ///< absolute path of the binary the tasks run
  std::string recipe;    ///< the snapshot, absolute
  std::string outDir;    ///< absolute; parts and merged frames go here
  std::string jobDir;    ///< outDir/farm: scripts, task lists, logs
  std::vector<std::string> sets;
  bool half = false;
  std::string compression;  ///< --compression for the parts and the merge; empty: auto
  std::string quality, precision;
  /// A target error's choice, resolved once when the job set is written (`bake --sampling`):
  /// every part of every frame bakes with it and none probes. Empty without a target.
  std::string sampling;
  std::string targetError;  ///< the target as resolved ("density=0.01"), recorded beside the choice
  std::string maxMemory;    ///< --max-memory as given (empty: each task's default)
  bool noCull = false;
  /// --nanovdb [--nanovdb-codec C]: each frame's merge writes the .nvdb (never a part). --usd:
  /// the farm writes the .usda with the job set.
  bool nanovdb = false;
  std::string nanoCodec;
  bool usd = false;
  int parts = 1;
  std::string frames;    ///< as given (empty: the recipe's)
  std::string partition; ///< Slurm partition (empty: the default)
  int maxParallel = 0;   ///< array throttle %K (0: none)
  int cpusPerTask = 0;   ///< 0: from the part's size
  /// The bake options as command-line arguments (--set ..., --half, --sampling, --max-memory, ...),
  /// the same for every task.
  std::vector<std::string> bakeOptions() const;
  /// One argument per line: how `farm status` and re-submission recover the spec.
  std::string serialise() const;
  static FarmSpec parse(const std::string& text);
};

struct FarmTask {
  std::string id;        ///< part_F_I or merge_F
  std::string kind;      ///< "part" or "merge"
  int64_t frame = 0;
  int part = 0;          ///< parts only
  std::vector<std::string> command;
  std::vector<std::string> inputs, outputs;
  std::vector<std::string> after;  ///< ids it waits for
  uint64_t memoryBytes = 0;
  int cpus = 1;
  std::string key;       ///< the bake key its output carries when done
};

/// What a frame's merge writes: the single bake's files, and the .nvdb with --nanovdb.
OutputPaths mergedPaths(const Recipe& recipe, const FarmSpec& spec, int64_t frame);

struct FarmPlan {
  Partition partition;
  std::vector<int64_t> frames;
  bool animated = false;
  std::vector<FarmTask> tasks;  ///< each frame's parts, then its merge
};

/// The plan of `spec` for `recipe` (the snapshot, loaded with spec.sets).
FarmPlan buildFarmPlan(const Recipe& recipe, const FarmSpec& spec);

/// The plan as JSON (README, "vdbake farm --plan json").
std::string farmPlanJson(const FarmPlan& plan, const FarmSpec& spec);

/// True when `task`'s output exists with its key (a part without previews; a merged frame with them).
bool taskDone(const Recipe& recipe, const FarmTask& task, const FarmSpec& spec, const FarmPlan& plan);

/// `s` quoted for sh.
std::string shellQuote(const std::string& s);

}  // namespace vdbake::cli
