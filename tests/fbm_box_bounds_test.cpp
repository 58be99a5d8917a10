// fBm's bound over a box (fbmRangeInBox: the low octaves from a 4^3 lattice of exact values
// plus their Lipschitz reach, the others by amplitude) holds every value the kernels give inside
// the box, and is tight enough to cull on leaf-sized boxes.
//
// Why dense samples: the lattice bound is weakest at the corners of its sub-boxes, farthest from
// every lattice point, and the Lipschitz constants (noise.h) are worst cases over hashes found
// by search, not by a formula. A 17^3 grid of each box hits every sub-box corner exactly, and
// boxes are placed at random against the noise lattices, so a constant or a reach that is too
// small shows up as a sample outside its bound (the test fails with a reach a quarter short).

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "field/registry.h"

namespace vdbake::field {
namespace {

constexpr int kGrid = 17;  // samples per axis: i / 16 of the box, so every quarter is hit

FieldNodePtr fbmNode(const std::string& basis, const std::string& shape, Vec3 frequency, double octaves,
                     double gain, double lacunarity) {
  const NodeKind& kind = *findKind("fbm");
  ParamValues v;
  for (const auto& p : kind.params)
    if (!p.optional) v.set(p.name, p.defaultValue);
  v.set("basis", basis);
  v.set("basis_mode", shape);
  v.set("frequency", frequency);
  v.set("octaves", octaves);
  v.set("gain", gain);
  v.set("lacunarity", lacunarity);
  BuildContext ctx;
  ctx.recipeSeed = 5;
  return kind.factory(v, ctx);
}

struct Sampled {
  double lo = INFINITY, hi = -INFINITY;
};

/// The node's values on the kGrid^3 grid of the box [lo, hi] (blocks of 512), at `precision`.
Sampled sampleBox(const FieldNode& node, const double lo[3], const double hi[3], noise::Precision precision) {
  Sampled s;
  BlockPositions p;
  std::vector<double> out(kBlockSize);
  EvalSettings settings;
  settings.precision = precision;
  const int total = kGrid * kGrid * kGrid;
  for (int first = 0; first < total; first += static_cast<int>(kBlockSize)) {
    const int count = std::min(total - first, static_cast<int>(kBlockSize));
    for (size_t i = 0; i < kBlockSize; ++i) {
      const int g = first + std::min(static_cast<int>(i), count - 1);  // pad with the last point
      const int ijk[3] = {g / (kGrid * kGrid), g / kGrid % kGrid, g % kGrid};
      double* c[3] = {p.x, p.y, p.z};
      for (int a = 0; a < 3; ++a) c[a][i] = lo[a] + (hi[a] - lo[a]) * (ijk[a] / (kGrid - 1.0));
    }
    node.evaluate(BlockContext(p, settings, nullptr), out.data());
    for (int i = 0; i < count; ++i) {
      s.lo = std::min(s.lo, out[i]);
      s.hi = std::max(s.hi, out[i]);
    }
  }
  return s;
}

/// Random boxes whose low octaves fall in the lattice regime: edges from a quarter to four
/// lattice cells of octave 0, anywhere against the lattice (and anisotropic when asked).
void expectBoundsHoldDensely(const FieldNode& node, double cell, const std::string& what, int boxes) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int k = 0; k < boxes; ++k) {
    double lo[3], hi[3];
    const double edge = cell * std::pow(2.0, -2.0 + 4.0 * u(rng));
    for (int a = 0; a < 3; ++a) {
      lo[a] = -3 + 6 * u(rng);
      hi[a] = lo[a] + edge * (0.5 + u(rng));
    }
    BoundsContext box;
    for (int a = 0; a < 3; ++a) {
      box.lo[a] = lo[a];
      box.hi[a] = hi[a];
    }
    const Interval cheap = node.bounds(box);
    box.tight = true;
    const Interval r = node.bounds(box);
    // The double reference is slow: every third box.
    for (noise::Precision precision : {noise::Precision::kFloat, noise::Precision::kDouble}) {
      if (precision == noise::Precision::kDouble && k % 3 != 0) continue;
      const Sampled s = sampleBox(node, lo, hi, precision);
      const std::string where = what + " box " + std::to_string(k) + " precision " + std::string(noise::precisionName(precision));
      ASSERT_GE(s.lo, r.lo) << where;
      ASSERT_LE(s.hi, r.hi) << where;
      ASSERT_GE(s.lo, cheap.lo) << where << " (cheap bound)";
      ASSERT_LE(s.hi, cheap.hi) << where << " (cheap bound)";
    }
  }
}

TEST(FbmBoxBounds, OneOctaveHoldsEveryDenseSampleForEveryLatticeBasisAndShape) {
  // One octave: nothing but the lattice values and their reach make the bound, so a reach or a
  // lattice placement that is short shows (half the reach fails here).
  for (const std::string basis : {"perlin", "simplex", "value_linear", "value_cubic"})
    for (const std::string shape : {"signed", "abs", "ridge"}) {
      const auto node = fbmNode(basis, shape, Vec3{4, 4, 4}, 1, 0.5, 2);
      expectBoundsHoldDensely(*node, 0.25, basis + " " + shape, 80);
    }
}

TEST(FbmBoxBounds, SixOctavesHoldEveryDenseSample) {
  for (const std::string basis : {"perlin", "simplex", "value_cubic"}) {
    const auto node = fbmNode(basis, "signed", Vec3{4, 4, 4}, 6, 0.5, 2);
    expectBoundsHoldDensely(*node, 0.25, basis, 60);
  }
}

TEST(FbmBoxBounds, HoldForAnisotropicFrequencyHighGainAndOddLacunarity) {
  const auto node = fbmNode("perlin", "signed", Vec3{2, 7, 3}, 5.5, 0.9, 2.7);
  expectBoundsHoldDensely(*node, 0.3, "perlin anisotropic", 150);
}

TEST(FbmBoxBounds, PerlinOnManyLeafSizedBoxes) {
  // The benchmark's fBm (recipes/bench/sparse.toml) on its leaves' size: the case culling uses.
  const auto node = fbmNode("perlin", "signed", Vec3{4, 4, 4}, 8, 0.5, 2);
  expectBoundsHoldDensely(*node, 8 * 7.0 / 256, "perlin leaves", 400);
}

TEST(FbmBoxBounds, TightOnLeafSizedBoxes) {
  // The sparse benchmark's fBm on boxes of its leaves' voxel centres (7/256 across): the cheap
  // bound (centre values) is about 6.2x the sampled range there, which kept twice the leaves
  // that hold an active voxel; the tight one (the lattice) about 3.1x.
  const auto node = fbmNode("perlin", "signed", Vec3{4, 4, 4}, 8, 0.5, 2);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  double boundWidth = 0, cheapWidth = 0, sampledWidth = 0;
  for (int k = 0; k < 200; ++k) {
    double lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = u(rng);
      hi[a] = lo[a] + 7.0 / 256;
    }
    BoundsContext box;
    for (int a = 0; a < 3; ++a) {
      box.lo[a] = lo[a];
      box.hi[a] = hi[a];
    }
    const Interval cheap = node->bounds(box);
    box.tight = true;
    const Interval r = node->bounds(box);
    const Sampled s = sampleBox(*node, lo, hi, noise::Precision::kFloat);
    boundWidth += r.hi - r.lo;
    cheapWidth += cheap.hi - cheap.lo;
    sampledWidth += s.hi - s.lo;
  }
  EXPECT_LT(boundWidth, 3.5 * sampledWidth) << boundWidth / sampledWidth;
  EXPECT_GT(cheapWidth, 4.5 * sampledWidth) << cheapWidth / sampledWidth;  // what the lattice buys
}

}  // namespace
}  // namespace vdbake::field
