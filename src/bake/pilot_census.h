// The pilot census: what the probe's few boxes cannot show of an adaptive setting, the domain's mix
// of levels. An adaptive setting's error is every leaf's error at the level its pilot chose; the
// boxes measure that exactly on the leaves they hold, but a handful of boxes placed over the
// non-empty region can all sit where the field is roughest (flame 48^3: all four took 4 samples
// per axis at TOL 2e-3, so the estimate was ss4's, 4.6e-4, where the domain measured 9.8e-4: the
// error sat in leaves of middling roughness that took 2). The census evaluates only the pilot and
// halo of a spread of the leaves an adaptive bake evaluates (two one-sample blocks a leaf: about
// 180 leaves cost one probe box of 8^3) and bounds what the leaves below the top level add over
// it, from the roughness model calibrated on the probed leaves:
//
//   leaf SSE at level k  <=  leaf SSE at level 4  +  c_k * 512 (r / k^2)^2      (k = 1, 2)
//
// with c_k the largest ratio of excess (SSE at k minus SSE at 4) to the model's 512 (r / k^2)^2
// over the probed leaves, per grid and channel (no probed leaf with an excess: no bound from the
// census, the boxes' figures stand; the model's own ratio 1 is no floor, as a step on the voxel
// centres is exact at 2 samples where the model reads 3.7e-3); a probed leaf of roughness 0 with
// an excess (at 1 sample, the level it takes) adds it to every census leaf of roughness 0, at
// whatever level below the top. The adaptive setting's SSE then is
// at most the boxes' estimate (or bound) of the uniform top level plus the census' sum of those
// excesses, scaled from the sample to the leaves it stands for. Deterministic: every stride-th
// leaf of the plan, each leaf's roughness a function of the field alone.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "bake/box_error.h"
#include "bake/probe_boxes.h"
#include "recipe/recipe.h"

namespace vdbake {

/// The census may cost this share of the probe's cap (the boxes get the rest).
constexpr double kCensusShare = 0.1;

struct FrameCensus {
  int64_t frame = 0;
  std::vector<double> roughness;  ///< the sampled leaves' pilot roughness, plan order
  double population = 0;          ///< the leaves the adaptive plan keeps at this frame
};

struct PilotCensus {
  std::vector<FrameCensus> frames[2];  ///< [band limit] per probed frame (plan.frames order)
  uint64_t stride = 1;                 ///< every stride-th leaf of each plan
  uint64_t sampled = 0, population = 0;  ///< summed over frames and both band limits
  double modelledCost = 0;             ///< cost-model units
};

/// The census of `frames` under `budget` cost-model units: both band limits, one stride (the
/// smallest that fits, estimating each plan by `leafEstimate` leaves a frame).
PilotCensus takeCensus(const Recipe& recipe, const std::vector<int64_t>& frames, double leafEstimate, double budget,
                       int threads);

/// The roughness model's calibration on the probed leaves, per grid and channel.
class ExcessModel {
 public:
  explicit ExcessModel(size_t grids);
  /// One probed leaf: its roughness and its errors at 1, 2 and 4 samples per axis.
  void calibrate(double roughness, const BoxError& one, const BoxError& two, const BoxError& four);
  /// The SSE the census leaves of one frame add over the top level at `tolerance`, per grid and
  /// channel, scaled to the frame's population.
  std::vector<std::array<double, 3>> excess(const FrameCensus& census, double tolerance) const;
  /// The same with every leaf at `level` samples per axis (a level below the top one): the uniform bake.
  std::vector<std::array<double, 3>> excessAtLevel(const FrameCensus& census, int level) const;

 private:
  template <typename LevelOf>
  std::vector<std::array<double, 3>> sum(const FrameCensus& census, LevelOf levelOf) const;
  /// [grid][level index 0: 1 sample, 1: 2 samples][channel]: the largest excess / model.
  std::vector<std::array<std::array<double, 3>, 2>> mRatio;
  std::vector<std::array<double, 3>> mFlatExcess;  ///< [grid][channel]: the largest excess of a probed leaf of roughness 0
};

}  // namespace vdbake
