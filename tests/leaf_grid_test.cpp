// The leaf-grid path of noise::evaluate: recognised exactly when the points form a leaf grid,
// and bit-identical to the general path on every SIMD target, near and far from the origin and
// with periods (simplex: identical across targets, as close to the double reference).

#include <gtest/gtest.h>

#include <hwy/targets.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "noise/noise.h"

namespace vdbake::noise {
namespace {

/// A leaf grid at `origin` with the given spacing, expanded into leaf-order arrays.
struct Leaf {
  LeafGrid grid;
  std::vector<double> x = std::vector<double>(512), y = std::vector<double>(512), z = std::vector<double>(512);
  Leaf(double origin, double spacing) {
    for (int a = 0; a < 3; ++a)
      for (int j = 0; j < 8; ++j) grid.axis[a][j] = origin + (j + 0.5 + 0.1 * a) * spacing;
    for (size_t i = 0; i < 512; ++i) {
      x[i] = grid.axis[0][i >> 6];
      y[i] = grid.axis[1][(i >> 3) & 7];
      z[i] = grid.axis[2][i & 7];
    }
  }
};

TEST(LeafGrid, FoundExactlyWhenThePointsFormOne) {
  Leaf leaf(-3.25, 0.01);
  LeafGrid found;
  ASSERT_TRUE(findLeafGrid(leaf.x.data(), leaf.y.data(), leaf.z.data(), &found));
  EXPECT_EQ(0, std::memcmp(&found, &leaf.grid, sizeof found));
  // Any single point moved by one ulp on any axis breaks it.
  std::mt19937 rng(3);
  for (int trial = 0; trial < 60; ++trial) {
    Leaf moved = leaf;
    std::vector<double>* axes[3] = {&moved.x, &moved.y, &moved.z};
    double& v = (*axes[trial % 3])[rng() % 512];
    v = std::nextafter(v, 1e9);
    EXPECT_FALSE(findLeafGrid(moved.x.data(), moved.y.data(), moved.z.data(), &found)) << trial;
  }
  // Every slab alike but y varying along z inside a row (a warp by z could do it): not a grid.
  Leaf sheared = leaf;
  for (size_t i = 0; i < 512; ++i) sheared.y[i] += 1e-3 * static_cast<double>(i & 7);
  EXPECT_FALSE(findLeafGrid(sheared.x.data(), sheared.y.data(), sheared.z.data(), &found));
  // Likewise x varying inside a slab, z varying between rows.
  Leaf slabs = leaf, rows = leaf;
  for (size_t i = 0; i < 512; ++i) {
    slabs.x[i] += 1e-3 * static_cast<double>(i & 63);
    rows.z[i] += 1e-3 * static_cast<double>(i >> 3);
  }
  EXPECT_FALSE(findLeafGrid(slabs.x.data(), slabs.y.data(), slabs.z.data(), &found));
  EXPECT_FALSE(findLeafGrid(rows.x.data(), rows.y.data(), rows.z.data(), &found));
}

TEST(LeafGrid, BitIdenticalToTheGeneralPathOnEveryTarget) {
  // Simplex's leaf path skews per leaf (its own test below); far from the origin it too is the
  // general path bit for bit.
  const Basis bases[] = {Basis::kPerlin, Basis::kValueLinear, Basis::kValueCubic, Basis::kValueCell};
  const double origins[] = {0.0, -17.3, 1e4, 16777216.0, 1e9, -2147483651.0, 1e12};
  for (int64_t target : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(target);
    for (double origin : origins)
      for (int periodic = 0; periodic < 2; ++periodic) {
        Leaf leaf(origin, 0.037);
        NoiseTransform xf;
        xf.seed = 11;
        for (int a = 0; a < 3; ++a) {
          xf.scale[a] = 3.0 + a;
          xf.offset[a] = 0.25 * a;
          xf.period[a] = periodic ? 5 + a : 0;
        }
        for (Basis b : bases) {
          if (periodic && !basisSupportsPeriod(b)) continue;
          float fast[512], general[512];
          evaluate(b, leaf.grid, xf, fast);
          evaluate(b, leaf.x.data(), leaf.y.data(), leaf.z.data(), 512, xf, general);
          ASSERT_EQ(0, std::memcmp(fast, general, sizeof fast))
              << activeTarget() << " " << basisName(b) << " at " << origin << " periodic " << periodic;
        }
      }
  }
  hwy::SetSupportedTargetsForTest(0);
}

TEST(LeafGrid, PerlinLatticeFirstEqualsPerVoxelAtEveryCellSize) {
  // The Perlin leaf path tabulates the corners of each distinct x lattice plane once (up to 7
  // per leaf) and goes voxel by voxel beyond: spacings from a tiny part of a cell per leaf to 16
  // cells (every slab corner its own plane) cross that switch, periods of 1-3 cells make any
  // spacing share planes, and far origins (2^32, where the high key half carries, and 1e12)
  // keep their keys exact. Each leaf must equal the general path bit for bit, on every target,
  // and the double reference to float rounding.
  const double spacings[] = {1e-4, 0.004, 0.013, 0.05, 0.11, 0.2, 0.26, 0.3, 0.34, 0.38, 0.42, 0.5, 0.66, 0.7, 1.0, 2.3};
  const double origins[] = {0.0, -5.5, 4294967296.0, 4294967296.0 - 1.3, -4294967296.0 + 0.2, 1e12, -1e12};
  for (int64_t target : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(target);
    for (double origin : origins)
      for (double spacing : spacings)
        for (uint32_t period : {0u, 1u, 2u, 3u}) {
          Leaf leaf(origin, spacing);
          NoiseTransform xf;
          xf.seed = 5 + period;
          for (int a = 0; a < 3; ++a) {
            xf.scale[a] = 1.0 + 0.25 * a;  // x: 8 * spacing cells per leaf
            xf.offset[a] = -0.125 * a;
            xf.period[a] = period == 0 ? 0 : period + static_cast<uint32_t>(a);
          }
          float fast[512], general[512];
          evaluate(Basis::kPerlin, leaf.grid, xf, fast);
          evaluate(Basis::kPerlin, leaf.x.data(), leaf.y.data(), leaf.z.data(), 512, xf, general);
          ASSERT_EQ(0, std::memcmp(fast, general, sizeof fast))
              << activeTarget() << " at " << origin << " spacing " << spacing << " period " << period;
          if (target != hwy::SupportedAndGeneratedTargets().front()) continue;
          double worst = 0;
          for (size_t i = 0; i < 512; ++i)
            worst = std::max(worst, std::fabs(fast[i] - evaluateReference(Basis::kPerlin, leaf.x[i], leaf.y[i],
                                                                            leaf.z[i], xf)));
          // 1e-4 as Noise.FarFromOriginAsSharpAsNearIt: the float fraction of a 1e12 coordinate.
          EXPECT_LT(worst, std::fabs(origin) > 1e9 ? 1e-4 : 1e-5) << origin << " spacing " << spacing;
        }
  }
  hwy::SetSupportedTargetsForTest(0);
}

TEST(LeafGrid, SimplexSkewedPerLeafIsTheSameOnEveryTargetAndAsCloseToTheReference) {
  // The simplex leaf path skews the leaf's first point in double and adds two tabulated parts
  // per voxel: bits may differ from the point-by-point split where the two doubles round
  // differently, but never between SIMD targets, and the error against the double reference is
  // the point path's (a float ulp or two of the fraction apart). Spacings from a sliver of a cell
  // to 2.3 cells a voxel (fBm's top octaves), origins across the cell index's sign and the
  // 2^24 switch to the point path (beyond it: bit for bit the general path, 2^32 and 1e12).
  const double spacings[] = {1e-4, 0.013, 0.11, 0.3, 0.7, 1.0, 2.3};
  const double origins[] = {0.0, -5.5, -0.3, 1e4, 16777216.0 / 1.5 - 10.0, 16777216.0 + 0.3, 4294967296.0 - 1.3, 1e12, -1e12};
  // The list once: while a target is forced, SupportedAndGeneratedTargets() lists only it.
  const std::vector<int64_t> targets = hwy::SupportedAndGeneratedTargets();
  for (double origin : origins)
    for (double spacing : spacings) {
      Leaf leaf(origin, spacing);
      NoiseTransform xf;
      xf.seed = 9;
      for (int a = 0; a < 3; ++a) {
        xf.scale[a] = 1.0 + 0.25 * a;
        xf.offset[a] = -0.125 * a;
      }
      float first[512];
      for (int64_t target : targets) {
        hwy::SetSupportedTargetsForTest(target);
        float fast[512], general[512];
        evaluate(Basis::kSimplex, leaf.grid, xf, fast);
        if (target == targets.front()) std::memcpy(first, fast, sizeof fast);
        ASSERT_EQ(0, std::memcmp(fast, first, sizeof fast)) << activeTarget() << " at " << origin << " spacing " << spacing;
        evaluate(Basis::kSimplex, leaf.x.data(), leaf.y.data(), leaf.z.data(), 512, xf, general);
        if (std::fabs(origin) > 2e7) {
          ASSERT_EQ(0, std::memcmp(fast, general, sizeof fast)) << activeTarget() << " at " << origin;
          continue;
        }
        double worstFast = 0, worstGeneral = 0, apart = 0;
        for (size_t i = 0; i < 512; ++i) {
          const double ref = evaluateReference(Basis::kSimplex, leaf.x[i], leaf.y[i], leaf.z[i], xf);
          worstFast = std::max(worstFast, std::fabs(fast[i] - ref));
          worstGeneral = std::max(worstGeneral, std::fabs(general[i] - ref));
          apart = std::max(apart, std::fabs(static_cast<double>(fast[i]) - general[i]));
        }
        EXPECT_LT(worstFast, 1e-5) << activeTarget() << " at " << origin << " spacing " << spacing;
        EXPECT_LE(worstFast, worstGeneral + 1e-6) << activeTarget() << " at " << origin << " spacing " << spacing;
        EXPECT_LT(apart, 2e-6) << activeTarget() << " at " << origin << " spacing " << spacing;
      }
    }
  hwy::SetSupportedTargetsForTest(0);
}

TEST(LeafGrid, PerlinFractalAccumulateEqualsEvaluate) {
  // accumulate() (the fBm octave loop's entry) weighs the same leaf values into a double sum.
  Leaf leaf(4294967296.0 - 0.7, 0.09);
  NoiseTransform xf;
  xf.seed = 3;
  for (int64_t target : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(target);
    float raw[512];
    evaluate(Basis::kPerlin, leaf.grid, xf, raw);
    double sum[512];
    for (size_t i = 0; i < 512; ++i) sum[i] = 0.25 * static_cast<double>(i);
    accumulate(Basis::kPerlin, leaf.grid, xf, 0.375, sum);
    for (size_t i = 0; i < 512; ++i)
      ASSERT_EQ(0.25 * static_cast<double>(i) + 0.375 * static_cast<double>(raw[i]), sum[i]) << activeTarget() << " " << i;
  }
  hwy::SetSupportedTargetsForTest(0);
}

}  // namespace
}  // namespace vdbake::noise
