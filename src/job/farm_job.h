// `vdbake farm`'s work: writing a self-contained Slurm job set for a bake split into frames x
// parts (merged per frame), submitting what of it is not done, and reading its state back from
// the files (`farm status`). The CLI maps its arguments to a FarmSpec and prints what these return.
#pragma once

#include <cstdio>
#include <string>

#include "job/farm_plan.h"
#include "job/farm_spec.h"

namespace vdbake::job {

struct FarmJobSet {
  FarmSpec spec;  ///< as written to OUT/farm/spec (a target error resolved, the recipe its snapshot)
  Recipe recipe;  ///< the snapshot, loaded
  FarmPlan plan;
};

/// Writes the job set of `recipePath` for `spec` (vdbake, outDir, jobDir, farm's settings and
/// request filled in): refuses bad settings before writing anything, resolves a target error
/// once for every frame (printing the choice to `report`), snapshots the recipe and its files
/// into OUT/farm/recipe, and writes spec, VERSION, plan.json, the batch scripts, tasks.txt and
/// submit.sh. RequestError / RecipeError for bad input.
FarmJobSet writeFarmJobSet(const std::string& recipePath, FarmSpec spec, std::FILE* report);

/// What farm says after writing a set it does not submit: where it is and how to submit it (the
/// first array line with the cluster's MaxArraySize).
std::string describeJobSet(const FarmJobSet& set);

/// Submits the tasks of `set` that are not done (cancelling the pending jobs of an earlier
/// submission first); returns what farm prints. std::runtime_error when sbatch fails.
std::string submitFarmJobSet(const FarmJobSet& set);

/// `farm status OUTDIR`: which frames are merged and the state of the other frames' parts.
std::string farmStatus(const std::string& outDir);

}  // namespace vdbake::job
