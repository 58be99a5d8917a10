// `bake --target-error` on the command line: precedence against the explicit sampling levers,
// resolving the target once (bake/target_error.h) and what the bake then reports and stores.
#pragma once

#include <cstdio>

#include <optional>
#include <string>
#include <vector>

#include "bake/bake_settings.h"
#include "bake/target_error.h"
#include "io/bake_output.h"

namespace vdbake::job {

struct AccuracyRequest {
  std::string outDir;       ///< where the probe sidecar lives
  int threads = 0;
  bool dryRun = false;
  std::FILE* report = stdout;  ///< where the choice is printed (stderr when stdout carries JSON)
};

struct BakeAccuracy {
  std::optional<TargetResolution> resolution;  ///< set when a target error was asked for
  std::string expectedError() const;           ///< for the summary: the probe's bound, or "not measured"
  std::vector<std::pair<std::string, std::string>> metadata() const;  ///< for the .vdb: the probe figures
};

/// With a target error (settings->asked.targetError, else the recipe's [quality] target_error;
/// none after --sampling, which is its resolution), refuses explicit sampling levers beside it
/// (RequestError / RecipeError naming both), resolves the target for `frames`, prints the choice and
/// sets settings->quality and settings->target (so the key names the target) to it. Without
/// one, leaves `settings` alone.
BakeAccuracy resolveBakeAccuracy(const Recipe& recipe, const std::vector<int64_t>& frames, const AccuracyRequest& request,
                                 BakeSettings* settings);

}  // namespace vdbake::job
