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
};

struct BakeAccuracy {
  std::optional<TargetResolution> resolution;  ///< set when a target error was asked for
  std::string keyPart() const;                 ///< joins the bake key: the target, if any
  std::string expectedError() const;           ///< for the summary: the probe's bound, or "not measured"
  std::vector<std::pair<std::string, std::string>> metadata() const;  ///< for the .vdb: the probe figures
};

/// With a target error (flag or recipe), refuses explicit sampling levers (UsageError / RecipeError
/// naming both), resolves the target for `frames`, prints the choice and sets `quality` to it.
/// Without one, leaves `quality` alone.
BakeAccuracy resolveBakeAccuracy(const Recipe& recipe, const std::vector<int64_t>& frames, const AccuracyRequest& request,
                                 Quality* quality);

}  // namespace vdbake::cli
