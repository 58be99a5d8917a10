// The per-leaf Worley plan (worley_leaf.h): bit for bit the per-voxel exact search on random
// leaf grids, near and far from the origin (1e12 and 2^32 included), at jitter 0 and 1, for every
// metric it takes, every distance output, periods, and every SIMD target; taken on the leaves a
// bake samples; declined where it cannot prove itself.

#include <gtest/gtest.h>

#include <hwy/targets.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "noise/noise.h"
#include "noise/worley.h"
#include "noise/worley_leaf.h"

namespace vdbake::noise {
namespace {

/// A leaf grid: axis a's 8 coordinates origin[a] + (j + 0.5) * spacing, expanded to leaf order.
struct Leaf {
  LeafGrid grid;
  std::vector<double> x = std::vector<double>(512), y = std::vector<double>(512), z = std::vector<double>(512);
  Leaf(const double origin[3], double spacing) {
    for (int a = 0; a < 3; ++a)
      for (int j = 0; j < 8; ++j) grid.axis[a][j] = origin[a] + (j + 0.5) * spacing;
    for (size_t i = 0; i < 512; ++i) {
      x[i] = grid.axis[0][i >> 6];
      y[i] = grid.axis[1][(i >> 3) & 7];
      z[i] = grid.axis[2][i & 7];
    }
  }
};

const WorleyMetric kLeafMetrics[] = {WorleyMetric::kEuclidean, WorleyMetric::kManhattan, WorleyMetric::kChebyshev};
const WorleyOutput kDistanceOutputs[] = {WorleyOutput::kF1, WorleyOutput::kF2, WorleyOutput::kF3, WorleyOutput::kF4,
                                         WorleyOutput::kF2MinusF1, WorleyOutput::kCombination};

/// Evaluates the leaf through evaluateWorley (which takes the plan where it holds) and through
/// the per-voxel scalar exact search; returns whether the plan was taken.
bool compareLeaf(const WorleyParams& w, const Leaf& leaf, const NoiseTransform& xf, const std::string& what) {
  std::vector<float> fast(512), reference(512);
  evaluateWorley(w, leaf.x.data(), leaf.y.data(), leaf.z.data(), 512, xf, fast.data());
  detail::worleyScalar(w, leaf.x.data(), leaf.y.data(), leaf.z.data(), 512, xf, reference.data());
  for (size_t i = 0; i < 512; ++i) {
    EXPECT_EQ(fast[i], reference[i]) << what << " voxel " << i;
    if (fast[i] != reference[i]) break;
  }
  detail::WorleyLeafPlan plan;
  return detail::planWorleyLeaf(w, leaf.grid, xf, &plan);
}

TEST(WorleyLeaf, PlanMatchesThePerVoxelSearchBitForBit) {
  const double origins[] = {0.0, -17.3, 1e4, 4294967296.0, -2147483651.0, 1e12};
  const double spacings[] = {1.0 / 32, 0.004, 0.1, 0.3, 0.45};  // noise units per voxel
  const double jitters[] = {0.0, 0.3, 0.4641, 1.0};
  std::mt19937_64 rng(24);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int64_t target : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(target);
    int planned = 0, leaves = 0;
    for (int trial = 0; trial < 240; ++trial) {
      WorleyParams w;
      w.metric = kLeafMetrics[rng() % 3];
      w.jitter = jitters[rng() % 4];
      w.output = kDistanceOutputs[rng() % 6];
      w.squared = rng() % 2;
      w.weights[0] = -0.7, w.weights[1] = 0.4, w.weights[2] = 0.25, w.weights[3] = 0.1, w.bias = 0.3;
      if (trial % 7 == 0) w.weights[2] = w.weights[3] = 0.0;  // combination of F1, F2 only
      if (trial % 5 == 0) {
        w.step = true;
        w.stepAt = 0.4;
        w.stepWidth = trial % 10 == 0 ? 0.0 : 0.2;
      }
      if (trial % 4 == 0)
        for (int64_t& p : w.period) p = 3 + static_cast<int64_t>(rng() % 5);
      const double o = origins[rng() % 6];
      const double spacing = spacings[rng() % 5];
      NoiseTransform xf;
      xf.seed = static_cast<uint32_t>(rng());
      double origin[3];
      for (int a = 0; a < 3; ++a) origin[a] = o + 8.0 * unit(rng);  // noise units: scale 1
      const Leaf leaf(origin, spacing);
      const std::string what = std::string(hwy::TargetName(target)) + " trial " + std::to_string(trial) + " " +
                               std::string(worleyMetricName(w.metric)) + " " +
                               std::string(worleyOutputName(w.output)) + " jitter " + std::to_string(w.jitter) +
                               " origin " + std::to_string(o) + " spacing " + std::to_string(spacing);
      planned += compareLeaf(w, leaf, xf, what);
      ++leaves;
      if (HasFailure()) return;
    }
    // Most random leaves are planned (the wide spacings and far ranges decline some).
    EXPECT_GT(planned, leaves / 2) << hwy::TargetName(target);
  }
  hwy::SetSupportedTargetsForTest(0);
}

TEST(WorleyLeaf, TakenOnTheLeavesOfTheWorleyBench) {
  // recipes/bench/worley.toml: frequency 8 over the unit cube at 256^3, F1, jitter 1.
  WorleyParams w;
  NoiseTransform xf;
  for (double& s : xf.scale) s = 8.0;
  int planned = 0, leaves = 0;
  std::mt19937_64 rng(8);
  for (int trial = 0; trial < 64; ++trial, ++leaves) {
    double origin[3];
    for (double& v : origin) v = static_cast<double>(rng() % 32) * 8.0 / 256.0;
    const Leaf leaf(origin, 1.0 / 256.0);
    planned += compareLeaf(w, leaf, xf, "bench leaf " + std::to_string(trial));
  }
  EXPECT_GE(planned, leaves * 9 / 10);
}

TEST(WorleyLeaf, DeclinedWhereItCannotProveItself) {
  const double origin[3] = {0.3, -2.1, 5.7};
  WorleyParams w;
  detail::WorleyLeafPlan plan;
  const Leaf bench(origin, 1.0 / 32);
  ASSERT_TRUE(detail::planWorleyLeaf(w, bench.grid, {}, &plan));
  EXPECT_GT(plan.count, 0);
  EXPECT_LE(plan.count, detail::kMaxCandidates);
  // Outputs that read the nearest cell's hash, and Minkowski: the per-voxel path.
  for (WorleyOutput o : {WorleyOutput::kCellId, WorleyOutput::kCellValue}) {
    WorleyParams c = w;
    c.output = o;
    EXPECT_FALSE(detail::planWorleyLeaf(c, bench.grid, {}, &plan));
    compareLeaf(c, bench, {}, std::string(worleyOutputName(o)));
  }
  WorleyParams minkowski = w;
  minkowski.metric = WorleyMetric::kMinkowski;
  EXPECT_FALSE(detail::planWorleyLeaf(minkowski, bench.grid, {}, &plan));
  // A leaf over more than kMaxLeafCells cells per axis.
  const Leaf wide(origin, 0.5);
  EXPECT_FALSE(detail::planWorleyLeaf(w, wide.grid, {}, &plan));
  compareLeaf(w, wide, {}, "wide leaf");
  // NaN coordinates (mapped to 0 by the kernels).
  Leaf nan = bench;
  nan.grid.axis[1][3] = std::nan("");
  for (size_t i = 0; i < 512; ++i) nan.y[i] = nan.grid.axis[1][(i >> 3) & 7];
  EXPECT_FALSE(detail::planWorleyLeaf(w, nan.grid, {}, &plan));
  compareLeaf(w, nan, {}, "NaN leaf");
}

}  // namespace
}  // namespace vdbake::noise
