// The Slurm side of a farm job set: part.sbatch (one part from a line of a task list),
// merge.sbatch (one frame's merge) and the submit script (job arrays, then each merge after its
// frame's parts). Everything a task needs is on its command line (job/farm_plan.h).
#pragma once

#include <string>
#include <vector>

#include "job/farm_plan.h"

namespace vdbake::job {

/// The cluster's MaxArraySize (`scontrol show config`; array indices stay below it), or
/// Slurm's default 1001 when it cannot be read (no Slurm here: writing a job set elsewhere).
int maxArraySize();

/// `dir/pattern` as the one word of an `#SBATCH --output=` line. sbatch splits those lines at
/// blanks, takes quotes and backslashes like sh and reads an unquoted # as a comment, so a path
/// holding any of them is double-quoted with " and \ escaped (others stay as they are).
/// RequestError for a directory sbatch cannot take whatever the quoting: a line break, or a %
/// (--output's patterns, %A %a %j, would read it).
std::string sbatchOutput(const std::string& dir, const std::string& pattern);

/// Writes part.sbatch and merge.sbatch into spec.jobDir.
void writeBatchScripts(const FarmPlan& plan, const FarmSpec& spec, const Recipe& recipe);

/// A submit script for `tasks` (a subset of the plan: those not done), writing their part list
/// to `taskList`: job arrays of at most MaxArraySize - 1 parts, then each frame's merge after
/// its parts. With --max-parallel K, at most K part tasks run at once over the whole set: each
/// array takes %K and waits for the array before it (afterany: a failed part does not stop the
/// rest). It prints "job ID" for every job it submits.
std::string submitScript(const FarmSpec& spec, const std::vector<const FarmTask*>& tasks, const std::string& taskList,
                         int arraySize);

/// The first sbatch line of a submit script for `parts` part tasks (the hint farm prints).
std::string firstArrayLine(const FarmSpec& spec, size_t parts, int arraySize);

}  // namespace vdbake::job
