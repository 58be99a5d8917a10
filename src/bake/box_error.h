// The probe's arithmetic of error on boxes: a bake against a reference on the leaves of a box
// (squared error per channel, threshold flips), and the whole-domain figures a set of weighted
// boxes stands for. Shared by the probe that chooses (bake/target_error.h) and the verification
// that measures the finished setting on other boxes (bake/verify_error.h).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "bake/baker.h"
#include "bake/probe_boxes.h"
#include "recipe/recipe.h"

namespace vdbake {

struct GridFigure {
  std::string grid;
  double rmse = 0;   ///< whole-domain estimate, the worst probed frame
  /// The estimate's upper confidence bound, from the spread of the boxes (samplingBound): what the
  /// probe can promise; the worst probed frame.
  double bound = 0;
  double flips = 0;  ///< voxels expected to cross the grid's threshold (gained + lost), worst frame; 0 without one
};

/// The confidence of GridFigure::bound: one-sided, Student's t at the boxes' degrees of freedom.
constexpr double kBoundConfidence = 0.95;

/// The upper bound on a whole-domain SSE estimated from n equally weighted boxes drawn from
/// `blocks` blocks (sse[b]: box b's SSE; the estimate is blocks x their mean): the estimate plus
/// t(kBoundConfidence, n - 1) standard errors, the error of a mean of n values drawn without
/// replacement from `blocks` (finite population correction 1 - n / blocks, so a probe covering
/// every block has none). With one box of several blocks nothing measures the spread: the
/// estimate times kSingleBoxMargin.
double samplingBound(const std::vector<double>& sse, double blocks);
constexpr double kSingleBoxMargin = 2.25;  ///< on the SSE: 1.5 on the RMSE, the margin before bounds were measured

/// Per recipe grid, over some voxels: squared error sums per channel, and threshold flips.
struct BoxError {
  std::vector<std::array<double, 3>> sse;
  std::vector<uint64_t> flips;
  explicit BoxError(size_t grids = 0) : sse(grids, {0.0, 0.0, 0.0}), flips(grids, 0) {}
  void add(const BoxError& o);
};

/// The leaves (domain leaf index, voxels of the box inside it) a box covers, in index order.
std::vector<std::pair<uint64_t, VoxelRange>> leavesOf(const Recipe& recipe, const VoxelRange& box);

/// Errors of `test` against `ref` (inactive voxels = 0) on each leaf of the box (leavesOf order).
std::vector<BoxError> compareBox(const Recipe& recipe, const BakeResult& ref, const BakeResult& test, const VoxelRange& box);

/// The sum of per-leaf errors.
BoxError total(const std::vector<BoxError>& leaves, size_t grids);

/// One frame's whole-domain SSE of one grid from the boxes of `plan` at that frame, per channel:
/// the box SSEs scaled by their weights, and each one's samplingBound.
struct FrameSse {
  std::array<double, 3> sse{}, bound{};
  double flips = 0;  ///< expected threshold flips
};
FrameSse frameSse(const ProbePlan& plan, const std::vector<BoxError>& perBox, size_t grid, int64_t frame);

/// Whole-domain figures from the error on each box of `plan`: per frame, the SSE scaled by the
/// box weights over the domain's voxels; the worst frame.
std::vector<GridFigure> figuresOf(const Recipe& recipe, const ProbePlan& plan, const std::vector<BoxError>& perBox);

/// Runs fn(b) for b in [0, count) on `threads` workers (0: all cores), box b on worker b mod
/// workers; results land by index, so sums over them run in one order at any thread count.
/// Rethrows the first worker's exception.
void forEachBox(size_t count, int threads, const std::function<void(size_t)>& fn);

}  // namespace vdbake
