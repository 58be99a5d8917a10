// `--verify`: the error of the finished bake's setting measured, not estimated. The setting a
// target error chose (or any other) is baked on boxes disjoint from those the probe chose on,
// against the same 6^3 double reference, under the probe's cost cap; the figures scale to the
// whole domain as the probe's do (bake/box_error.h). The boxes are a pure function of the recipe,
// the frames and the probe's plan, so the measurement is the same on every machine. No CLI here.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "bake/box_error.h"
#include "bake/target_error.h"

namespace vdbake {

struct VerifyFigures {
  ProbePlan plan;                 ///< the boxes, none meeting a probe box
  std::vector<GridFigure> grids;  ///< the setting's measured whole-domain RMSE per recipe grid, worst frame
  double modelledCost = 0;        ///< cost-model units of the verification
  double capCost = 0;             ///< the probe's cap, which it stays under
  double seconds = 0;
};

/// Bakes the reference and `quality` on boxes disjoint from `probe`'s, at the probe's frames,
/// within `capCost` (the probe's: ProbeFigures::capCost). `threads` 0: all cores.
VerifyFigures verifyAccuracy(const Recipe& recipe, const Quality& quality, const ProbePlan& probe, double capCost, int threads);

struct VerifyOutcome {
  VerifyFigures figures;
  bool passed = true;
  std::string failure;  ///< one line naming the grid, the measured error and the target, when not passed
};

/// Verifies the setting a resolution chose against its targets (measured RMSE <= target).
VerifyOutcome verifyResolution(const Recipe& recipe, const TargetResolution& r, int threads);

/// The summary's "measured error": per target grid, the measured RMSE and whether it meets it.
std::string measuredErrorText(const TargetResolution& r, const VerifyOutcome& v);

/// The .vdb metadata of a verification: vdbake:measured_error and vdbake:verify ("passed" or the failure).
std::vector<std::pair<std::string, std::string>> verifyMetadata(const TargetResolution& r, const VerifyOutcome& v);

}  // namespace vdbake
