// `bake --target-error` on the command line: precedence against the explicit sampling levers,
// resolving the target once (bake/target_error.h) and what the bake then reports and stores.
#pragma once

#include <cstdio>

#include <optional>
#include <string>
#include <vector>

#include "bake/target_error.h"
#include "io/bake_output.h"

namespace vdbake::cli {

struct AccuracyRequest {
  std::string targetError;  ///< --target-error (empty: the recipe's [quality] target_error, if any)
  std::string quality;      ///< --quality, when given
  std::string precision;    ///< --precision, when given
  std::string outDir;       ///< where the probe sidecar lives
  int threads = 0;
  bool dryRun = false;
  std::FILE* report = stdout;  ///< where the choice is printed (stderr when stdout carries JSON)
  /// --sampling: a target's choice resolved elsewhere (a farm's job set), given by its candidate
  /// name; it replaces any target error, so the task does not probe.
  std::string sampling;
};

struct BakeAccuracy {
  std::optional<TargetResolution> resolution;  ///< set when a target error was asked for
  std::string keyPart() const;                 ///< joins the bake key: the target, if any
  std::string expectedError() const;           ///< for the summary: the probe's bound, or "not measured"
  std::vector<std::pair<std::string, std::string>> metadata() const;  ///< for the .vdb: the probe figures
};

/// The quality of --target-error's candidate `name` (ss1, ss1-band, ss2, ... ss4-band: float
/// kernels, k^3 samples, band limit or not), exactly as a resolution would choose it. Throws
/// UsageError naming the candidates for another name.
Quality samplingQuality(const Recipe& recipe, const std::string& name);

/// With --sampling, refuses --target-error, --quality and --precision beside it and sets `quality`
/// to the candidate's (a recipe's target_error is not probed: the sampling is its resolution).
/// Else, with a target error (flag or recipe), refuses explicit sampling levers (UsageError /
/// RecipeError naming both), resolves the target for `frames`, prints the choice and sets
/// `quality` to it. Without either, leaves `quality` alone.
BakeAccuracy resolveBakeAccuracy(const Recipe& recipe, const std::vector<int64_t>& frames, const AccuracyRequest& request,
                                 Quality* quality);

}  // namespace vdbake::cli
