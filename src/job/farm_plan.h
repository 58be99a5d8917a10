// `vdbake farm`: the task graph of a farm bake (frames x parts, then a merge per frame) and the
// self-contained job set that runs it on Slurm. Every setting a task uses is resolved here,
// once, and passed explicitly on each task's command line.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bake/partition.h"
#include "job/farm_spec.h"
#include "recipe/recipe.h"

namespace vdbake::job {

/// A task of the graph: a part's bake or a frame's merge.
enum class TaskKind { kPart, kMerge };
const char* taskKindName(TaskKind kind);  ///< "part", "merge" (plan.json's `kind`)

struct FarmTask {
  std::string id;        ///< part_F_I or merge_F
  TaskKind kind = TaskKind::kPart;
  int64_t frame = 0;
  int part = 0;          ///< parts only
  std::vector<std::string> command;
  std::vector<std::string> inputs, outputs;
  std::vector<std::string> after;  ///< ids it waits for
  uint64_t memoryBytes = 0;
  int cpus = 1;
  std::string key;       ///< the bake key its output carries when done
};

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

}  // namespace vdbake::job
