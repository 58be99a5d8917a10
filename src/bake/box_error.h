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
  double flips = 0;  ///< voxels expected to cross the grid's threshold (gained + lost), worst frame; 0 without one
};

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

/// Whole-domain figures from the error on each box of `plan`: per frame, the SSE scaled by the
/// box weights over the domain's voxels; the worst frame.
std::vector<GridFigure> figuresOf(const Recipe& recipe, const ProbePlan& plan, const std::vector<BoxError>& perBox);

/// Runs fn(b) for b in [0, count) on `threads` workers (0: all cores), box b on worker b mod
/// workers; results land by index, so sums over them run in one order at any thread count.
/// Rethrows the first worker's exception.
void forEachBox(size_t count, int threads, const std::function<void(size_t)>& fn);

}  // namespace vdbake
