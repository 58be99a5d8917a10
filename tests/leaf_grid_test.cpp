// The leaf-grid path of noise::evaluate: recognised exactly when the points form a leaf grid,
// and bit-identical to the general path on every SIMD target, near and far from the origin and
// with periods.

#include <gtest/gtest.h>

#include <hwy/targets.h>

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
  const Basis bases[] = {Basis::kPerlin, Basis::kValueLinear, Basis::kValueCubic, Basis::kValueCell, Basis::kSimplex};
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

}  // namespace
}  // namespace vdbake::noise
