// What a farm bake is (`vdbake farm`): the recipe snapshot, the farm's own settings and the
// bake request every task passes on, written to OUT/farm/spec and read back by `farm status`
// and re-submission. The request's lines come from the bake-option table (job/bake_request.h).
// Light: no OpenVDB.
#pragma once

#include <string>
#include <vector>

#include "job/bake_request.h"

namespace vdbake::job {

struct FarmSpec {
  std::string vdbake;    ///< absolute path of the binary the tasks run
  std::string recipe;    ///< the snapshot, absolute
  std::string outDir;    ///< absolute; parts and merged frames go here
  std::string jobDir;    ///< outDir/farm: scripts, task lists, logs
  int parts = 1;
  std::string partition; ///< Slurm partition (empty: the default)
  int maxParallel = 0;   ///< throttle: at most this many part tasks at once over the whole set (0: none)
  int cpusPerTask = 0;   ///< 0: from the part's size
  /// The bake options farm takes (job::kFarm). A target error is resolved once when the job
  /// set is written: `target_error` then holds the target as resolved ("density=0.01") and
  /// `sampling` its choice, which every part bakes with (none probes).
  BakeRequest request;

  /// The options every part task passes to its bake (--set ..., --half, --sampling, ...), in
  /// table order: the table's Forward::kParts and kPartsAndMerge options.
  std::vector<std::string> partOptions() const;
  /// The options every merge passes (Forward::kPartsAndMerge and kMerge: --compression, --nanovdb ...).
  std::vector<std::string> mergeOptions() const;
  /// One setting per line: how `farm status` and re-submission recover the spec.
  std::string serialise() const;
  /// The inverse of serialise (also of the spec files of earlier versions: the same keys).
  static FarmSpec parse(const std::string& text);
};

}  // namespace vdbake::job
