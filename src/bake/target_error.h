// Accuracy on demand: "this bake, no worse than E RMS against the exact cell average, as fast as
// possible". Each candidate setting's error is estimated on a few small probe boxes
// (bake/probe_boxes.h) against a finer double-kernel reference, and the cheapest candidate in the
// fixed cost model (bake/cost_model.h) whose bound (the estimate's upper 95% confidence bound from
// the spread of the boxes: bake/box_error.h; adaptive settings also by the pilot census of the
// leaves no box holds: bake/pilot_census.h) is <= E wins. Resolve once (resolveTargetError),
// then pass the chosen Quality to every frame and every farm part.
// No CLI here.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "bake/box_error.h"
#include "bake/probe_boxes.h"
#include "recipe/recipe.h"

namespace vdbake {

/// One grid's allowed RMSE over the whole domain against the reference, inactive voxels = 0
/// (the convention of `vdbake tradeoff`); vector and color grids: their largest component RMSE.
struct ErrorTarget {
  std::string grid = primaryGridName();
  double rmse = 0;
};

/// "E" (the primary grid, density) or "grid=E,grid=E,...". Throws std::invalid_argument with a one-line
/// message (no flag name: the caller adds its own) on anything else or E <= 0.
std::vector<ErrorTarget> parseErrorTargets(const std::string& text);

/// The probe may cost this share of the cheapest bake it can choose, in the cost model...
constexpr double kProbeShare = 0.2;
/// ...or this many seconds of one core at kModelUnitsPerSecond, whichever is more.
constexpr double kProbeFloorSeconds = 2.0;
/// The reference: supersample 6^3 with double kernels, no band limit (tradeoff's); its own
/// convergence is the gap to 4^3, the smallest error it can certify.
constexpr int kReferenceSamples = 6;
constexpr int kConvergenceSamples = 4;
/// A reference of k^3 samples a voxel: double kernels, every octave (kReferenceSamples: the one
/// errors are measured against, by the probe, --verify and the accuracy benchmarks).
Quality referenceQuality(int k = kReferenceSamples);

struct TargetCandidate {
  std::string name;  ///< "ss1", "ss1-band", ... "ss5" (k^3 samples, band limit or every octave), "adaptive@0.001", ...
  Quality quality;   ///< float kernels; preset "custom"
  double voxelCost = 0;  ///< in the cost model; adaptive: its most (4^3 samples), the probe measures its own
};

/// The samples per axis the probe bakes on its boxes: every uniform candidate's, since the error
/// need not fall monotonically with k (a step on the voxel centres, as the flame's burner plane at
/// 48^3, is hit by the centre sample of every odd k: ss2 3.2e-3, ss3 5.1e-3, ss4 4.7e-4, ss5
/// 3.0e-3), so no candidate is placed between measured ones. Adaptive settings are scored from
/// the per-leaf errors of these bakes.
constexpr int kMeasuredSamples[] = {1, 2, 3, 4, 5};
/// The tolerances of the adaptive candidates (bake/adaptive.h), loosest first.
constexpr double kAdaptiveTolerances[] = {1e-1, 5e-2, 2e-2, 1e-2, 5e-3, 2e-3, 1e-3, 5e-4, 2e-4, 1e-4, 5e-5, 2e-5};

/// Float kernels x supersample 1..5 x band limit {on, off}, cheapest first in the cost model
/// (ties: fewer samples, then band limited first), then adaptive sampling at each of
/// kAdaptiveTolerances, band limited and not (their cost is the probe's).
std::vector<TargetCandidate> targetCandidates(const Recipe& recipe);

struct CandidateFigures {
  std::string name;
  std::vector<GridFigure> grids;  ///< recipe grid order
  double voxelCost = 0;           ///< cost model units per evaluated voxel (adaptive: its probed mix of levels)
  /// How the figures were made: "measured" (baked on the boxes), "per leaf" (adaptive: each probed
  /// leaf's error at the level its pilot chose), "per leaf and census" (and the pilot census' bound
  /// on the other leaves: bake/pilot_census.h).
  std::string source = "measured";
};

struct ProbeFigures {
  ProbePlan plan;
  std::vector<CandidateFigures> candidates;  ///< targetCandidates order (the choice ranks them by voxelCost)
  std::vector<GridFigure> referenceGap;      ///< 4^3 against 6^3 double, per grid
  /// The pilot census (bake/pilot_census.h): leaf pilots evaluated, of the leaves they stand for
  /// (summed over the probed frames and both band limits).
  uint64_t censusSampled = 0, censusPopulation = 0;
  double modelledCost = 0;                   ///< of the probe, cost-model units (boxes and census)
  double capCost = 0;                        ///< the budget it was planned under
  double seconds = 0;                        ///< wall time of the probe (0 when read from the sidecar)
  bool fromCache = false;
};

/// Plans the probe under the budget (kProbeShare / kProbeFloorSeconds) and bakes the reference,
/// the convergence reference and kMeasuredSamples (band limited and not) on its boxes, the
/// one-sample bakes with their pilots' roughness (and so their halos). `threads` 0: all cores.
ProbeFigures measureProbes(const Recipe& recipe, const std::vector<int64_t>& frames, int threads);

struct GridChoice {
  std::string grid;
  double target = 0;
  double estimate = 0;  ///< the candidate's probe estimate
  double bound = 0;     ///< the estimate's confidence bound (GridFigure::bound): the error this bake promises
  double flips = 0;
};

struct TargetChoice {
  std::string candidate;
  Quality quality;
  std::vector<GridChoice> grids;  ///< one per target
};

/// The cheapest candidate (by CandidateFigures::voxelCost) meeting every target. Throws RecipeError (bad input: exit 2) naming
/// the smallest reachable error when a target lies below the reference's convergence gap or no
/// candidate meets it, or when a target names a grid the recipe does not have.
TargetChoice chooseCandidate(const Recipe& recipe, const ProbeFigures& figures, const std::vector<ErrorTarget>& targets);

struct TargetResolution {
  std::vector<ErrorTarget> targets;
  ProbeFigures figures;
  TargetChoice choice;
};

/// Throws RecipeError when a target names a grid the recipe does not have: checked before
/// probing, so a misspelt grid does not cost a probe. (The resolution with its sidecar,
/// resolveTargetError, is job/target_resolution.h.)
void checkTargetGrids(const Recipe& recipe, const std::vector<ErrorTarget>& targets);

/// Text of the targets, for bake keys and messages: "density=0.001,temperature=0.01".
std::string formatTargets(const std::vector<ErrorTarget>& targets);

/// The report: choice, probe figures, expected flips, the probe's cost (lines, no trailing newline).
/// Without `run`, not how long the probe took nor whether the sidecar held it: what the .vdb
/// stores, the same for the single bake and for farm parts reading its sidecar.
std::string describeResolution(const TargetResolution& r, bool run = true);

/// A bake summary's "expected error": the promised bound per target, or "not measured".
std::string expectedErrorText(const TargetResolution* r);

/// The .vdb metadata of a resolution (vdbake:target_error, vdbake:expected_error, ...).
std::vector<std::pair<std::string, std::string>> resolutionMetadata(const TargetResolution* r);

}  // namespace vdbake
