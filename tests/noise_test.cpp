// Properties of the batch noise kernels: agreement with the double reference, documented
// bounds, statistics, continuity, seeds, precision far from the origin.

#include <gtest/gtest.h>

#include <hwy/targets.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <cmath>
#include <random>
#include <vector>

#include "noise/noise.h"

namespace vdbake::noise {
namespace {

const Basis kAllBases[] = {Basis::kPerlin, Basis::kValueCell, Basis::kValueLinear, Basis::kValueCubic};

struct Points {
  std::vector<double> x, y, z;
  explicit Points(size_t n, double center = 0.0, double spread = 50.0, uint64_t seed = 1) : x(n), y(n), z(n) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-spread, spread);
    for (size_t i = 0; i < n; ++i) {
      x[i] = center + u(rng);
      y[i] = u(rng);
      z[i] = u(rng);
    }
  }
  std::vector<float> eval(Basis b, const NoiseTransform& xf) const {
    std::vector<float> out(x.size());
    evaluate(b, x.data(), y.data(), z.data(), x.size(), xf, out.data());
    return out;
  }
};

TEST(Noise, MatchesDoubleReference) {
  const Points pts(20000);
  NoiseTransform xf;
  xf.seed = 42;
  for (Basis b : kAllBases) {
    const auto out = pts.eval(b, xf);
    double worst = 0;
    for (size_t i = 0; i < out.size(); ++i)
      worst = std::max(worst, std::fabs(out[i] - evaluateReference(b, pts.x[i], pts.y[i], pts.z[i], xf)));
    EXPECT_LT(worst, 1e-5) << basisName(b);
  }
}

TEST(Noise, OddBatchSizesMatchWholeBatches) {
  const Points pts(1000);
  NoiseTransform xf;
  const auto whole = pts.eval(Basis::kPerlin, xf);
  std::vector<float> part(37);
  evaluate(Basis::kPerlin, pts.x.data() + 5, pts.y.data() + 5, pts.z.data() + 5, 37, xf, part.data());
  for (size_t i = 0; i < part.size(); ++i) EXPECT_EQ(part[i], whole[i + 5]);
}

TEST(Noise, StaysWithinDocumentedBound) {
  const Points pts(200000, 0.0, 1000.0, 7);
  for (Basis b : kAllBases) {
    NoiseTransform xf;
    const auto out = pts.eval(b, xf);
    const auto [lo, hi] = std::minmax_element(out.begin(), out.end());
    EXPECT_LE(std::fabs(*lo), basisBound(b)) << basisName(b);
    EXPECT_LE(std::fabs(*hi), basisBound(b)) << basisName(b);
    // Not degenerate: uses a good part of its range.
    EXPECT_GT(*hi - *lo, 0.9 * basisBound(b)) << basisName(b);
  }
}

TEST(Noise, PerlinBoundHoldsNearCellCentres) {
  // The maximum of gradient noise sits near cell centres: search them densely over many cells.
  double worst = 0;
  NoiseTransform xf;
  for (int cell = 0; cell < 4000; ++cell)
    for (double d : {0.35, 0.5, 0.65})
      for (double e : {0.35, 0.5, 0.65})
        for (double f : {0.35, 0.5, 0.65})
          worst = std::max(worst, std::fabs(evaluateReference(Basis::kPerlin, cell + d, (cell * 7) % 101 + e,
                                                               (cell * 13) % 89 + f, xf)));
  EXPECT_LE(worst, kPerlinBound);
  EXPECT_GT(worst, 0.8);
}

TEST(Noise, MeanNearZeroAndVarianceStable) {
  const Points pts(200000, 0.0, 500.0, 3);
  for (Basis b : kAllBases) {
    const auto out = pts.eval(b, NoiseTransform{});
    double sum = 0, sq = 0;
    for (float v : out) {
      sum += v;
      sq += double(v) * v;
    }
    const double mean = sum / out.size(), var = sq / out.size() - mean * mean;
    EXPECT_NEAR(mean, 0.0, 0.02) << basisName(b);
    EXPECT_GT(var, 0.01) << basisName(b);
  }
}

TEST(Noise, PerlinIsZeroOnLatticePoints) {
  NoiseTransform xf;
  for (int i = -5; i < 5; ++i) EXPECT_EQ(evaluateReference(Basis::kPerlin, i, 2 * i, -3 * i, xf), 0.0);
}

TEST(Noise, ContinuousWithinLipschitzBound) {
  // Steps of 1e-3 lattice units: smooth bases change by at most a few times the step.
  const size_t n = 4096;
  std::vector<double> x(n), y(n, 0.37), z(n, 0.71);
  for (size_t i = 0; i < n; ++i) x[i] = -2.0 + 1e-3 * static_cast<double>(i);
  for (Basis b : {Basis::kPerlin, Basis::kValueLinear, Basis::kValueCubic}) {
    std::vector<float> out(n);
    evaluate(b, x.data(), y.data(), z.data(), n, NoiseTransform{}, out.data());
    for (size_t i = 1; i < n; ++i) ASSERT_LT(std::fabs(out[i] - out[i - 1]), 1e-2) << basisName(b) << " at " << x[i];
  }
}

TEST(Noise, SeedChangesOutputAndReproduces) {
  const Points pts(4096);
  NoiseTransform a, b;
  a.seed = 1;
  b.seed = 2;
  for (Basis basis : kAllBases) {
    const auto va = pts.eval(basis, a), vb = pts.eval(basis, b), va2 = pts.eval(basis, a);
    EXPECT_EQ(va, va2);
    size_t differ = 0;
    for (size_t i = 0; i < va.size(); ++i) differ += va[i] != vb[i];
    EXPECT_GT(differ, va.size() * 9 / 10) << basisName(basis);
  }
}

TEST(Noise, FarFromOriginAsSharpAsNearIt) {
  // The same local pattern of sample offsets at the origin and far away: statistics agree, the
  // field is not blocky (neighbouring samples differ), and nothing is NaN.
  for (double center : {1e4, 1e6, 16777216.0, 1e9, 1e12, 2147483648.0 + 3.0, -2147483648.0 - 3.0}) {
    const size_t n = 8192;
    std::vector<double> x(n), y(n), z(n);
    for (size_t i = 0; i < n; ++i) {
      x[i] = center + 0.013 * static_cast<double>(i % 64);
      y[i] = 0.021 * static_cast<double>(i / 64);
      z[i] = 0.5;
    }
    for (Basis b : {Basis::kPerlin, Basis::kValueLinear}) {
      std::vector<float> out(n);
      evaluate(b, x.data(), y.data(), z.data(), n, NoiseTransform{}, out.data());
      size_t distinct = 0;
      double worst = 0;
      for (size_t i = 0; i < n; ++i) {
        ASSERT_TRUE(std::isfinite(out[i]));
        if (i % 64 && out[i] != out[i - 1]) ++distinct;
        worst = std::max(worst, std::fabs(out[i] - evaluateReference(b, x[i], y[i], z[i], NoiseTransform{})));
      }
      EXPECT_GT(distinct, n * 9 / 10) << "blocky at " << center;
      EXPECT_LT(worst, 1e-4) << "imprecise at " << center;
    }
  }
}

TEST(Noise, NegativeIntegersLandInTheirOwnCell) {
  // Cell noise just below and at -3 belong to different cells; at -3 and -2.6 to the same.
  NoiseTransform xf;
  auto cell = [&](double x) { return evaluateReference(Basis::kValueCell, x, 0.2, 0.2, xf); };
  EXPECT_EQ(cell(-3.0), cell(-3.4));
  EXPECT_NE(cell(-3.0), cell(-3.6));
}

TEST(Noise, NaNCoordinatesGiveFiniteOutput) {
  std::vector<double> x = {std::nan(""), INFINITY, -INFINITY, 1.0}, y(4, 0.3), z(4, 0.4);
  x.resize(16, 0.5);
  y.resize(16, 0.3);
  z.resize(16, 0.4);
  for (Basis b : kAllBases) {
    std::vector<float> out(16);
    evaluate(b, x.data(), y.data(), z.data(), 16, NoiseTransform{}, out.data());
    for (float v : out) EXPECT_TRUE(std::isfinite(v)) << basisName(b);
  }
}

TEST(Noise, EverySimdTargetAgrees) {
  // Force each compiled-in target the CPU supports; results agree within float rounding.
  const Points pts(2048);
  NoiseTransform xf;
  std::vector<std::vector<float>> results;
  std::vector<std::string> names;
  for (int64_t target : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(target);
    names.push_back(activeTarget());
    EXPECT_EQ(names.back(), hwy::TargetName(target));  // the dispatcher really switched
    for (Basis b : kAllBases) results.push_back(pts.eval(b, xf));
  }
  hwy::SetSupportedTargetsForTest(0);
  std::string all;
  for (const auto& n : names) all += n + " ";
  RecordProperty("targets", all);
  std::printf("targets compared: %s\n", all.c_str());
  const size_t perTarget = std::size(kAllBases);
  ASSERT_GE(results.size(), perTarget);
  for (size_t r = perTarget; r < results.size(); ++r)
    for (size_t i = 0; i < results[r].size(); ++i)
      ASSERT_NEAR(results[r][i], results[r % perTarget][i], 2e-6) << "target set " << r / perTarget;
}

}  // namespace
}  // namespace vdbake::noise
