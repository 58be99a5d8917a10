// `bake --target-error` on the command line: precedence against the explicit sampling levers,
// resolving the target once (bake/target_error.h) and what the bake then reports and stores.
#pragma once

#include <cstdio>

#include <optional>
#include <string>
#include <vector>

#include "bake/bake_settings.h"
#include "bake/target_error.h"
#include "bake/verify_error.h"
#include "io/bake_output.h"

namespace vdbake::job {

struct AccuracyRequest {
  std::string outDir;       ///< where the probe sidecar lives
  int threads = 0;
  bool dryRun = false;
  bool verify = false;         ///< --verify: measure the chosen setting's error (bake/verify_error.h)
  std::FILE* report = stdout;  ///< where the choice is printed (stderr when stdout carries JSON)
};

struct BakeAccuracy {
  std::optional<TargetResolution> resolution;  ///< set when a target error was asked for
  std::optional<VerifyOutcome> verification;   ///< set with --verify (and a target)
  /// For the summary: the probe's bound, or "not measured"; with --verify the measured error beside it.
  std::string expectedError() const;
  /// For the .vdb: the probe figures, and with --verify the measured error and its verdict.
  std::vector<std::pair<std::string, std::string>> metadata() const;
};

/// With a target error (settings->asked.targetError, else the recipe's [quality] target_error;
/// none after --sampling, which is its resolution), refuses explicit sampling levers beside it
/// (RequestError / RecipeError naming both), resolves the target for `frames`, prints the choice and
/// sets settings->quality and settings->target (so the key names the target) to it. Without
/// one, leaves `settings` alone. With request.verify (not on a dry run) it then measures the
/// choice on boxes disjoint from the probe's and prints the measured error; --verify without a
/// target error is a RequestError.
BakeAccuracy resolveBakeAccuracy(const Recipe& recipe, const std::vector<int64_t>& frames, const AccuracyRequest& request,
                                 BakeSettings* settings);

}  // namespace vdbake::job
