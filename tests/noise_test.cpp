// Properties of the batch noise kernels: agreement with the double reference, documented
// bounds, statistics, continuity, seeds, precision far from the origin.

#include <gtest/gtest.h>

#include <hwy/targets.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <string>
#include <cmath>
#include <random>
#include <vector>

#include "noise/hash.h"
#include "noise/noise.h"

namespace vdbake::noise {
namespace {

const Basis kAllBases[] = {Basis::kPerlin, Basis::kValueCell, Basis::kValueLinear, Basis::kValueCubic,
                           Basis::kSimplex};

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
  // Steps of 1e-3 lattice units along lines in several directions (the diagonal one runs through
  // simplex ties x = y = z): no step changes more than the documented Lipschitz constant times
  // the step length, plus float rounding.
  const size_t n = 8192;
  const double step = 1e-3;
  const double dirs[][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}, {0.3, -0.8, 0.52}};
  for (const auto& dir : dirs) {
    const double len = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    std::vector<double> x(n), y(n), z(n);
    for (size_t i = 0; i < n; ++i) {
      const double t = step * static_cast<double>(i) / len;
      x[i] = -2.0 + dir[0] * t;
      y[i] = (dir[0] == 1 && dir[1] == 1 ? -2.0 : 0.37) + dir[1] * t;
      z[i] = (dir[0] == 1 && dir[1] == 1 ? -2.0 : 0.71) + dir[2] * t;
    }
    for (Basis b : {Basis::kPerlin, Basis::kValueLinear, Basis::kValueCubic, Basis::kSimplex}) {
      std::vector<float> out(n);
      evaluate(b, x.data(), y.data(), z.data(), n, NoiseTransform{}, out.data());
      const double limit = basisLipschitz(b) * step + 4e-6;
      for (size_t i = 1; i < n; ++i)
        ASSERT_LE(std::fabs(out[i] - out[i - 1]), limit) << basisName(b) << " at " << x[i] << " " << y[i] << " " << z[i];
    }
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
    for (Basis b : {Basis::kPerlin, Basis::kValueLinear, Basis::kSimplex}) {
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


// ---- simplex ------------------------------------------------------------------------------------

/// Adversarial worst case of 3D simplex at u: every corner picks its best gradient (sum of its
/// two largest |offset| components). Written here independently of the library.
double simplexWorstCase(const double u[3]) {
  const double F = 1.0 / 3.0, G = 1.0 / 6.0;
  const double s = (u[0] + u[1] + u[2]) * F;
  double fs[3];
  for (int a = 0; a < 3; ++a) fs[a] = u[a] + s - std::floor(u[a] + s);
  int order[3] = {0, 1, 2};
  std::stable_sort(order, order + 3, [&](int a, int b) { return fs[a] > fs[b]; });
  double d[3], total = 0;
  const double t0 = (fs[0] + fs[1] + fs[2]) * G;
  for (int a = 0; a < 3; ++a) d[a] = fs[a] - t0;
  for (int k = 0; k <= 3; ++k) {
    if (k > 0)
      for (int a = 0; a < 3; ++a) d[a] += G - (a == order[k - 1] ? 1.0 : 0.0);
    const double t = 0.5 - (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    double m[3] = {std::fabs(d[0]), std::fabs(d[1]), std::fabs(d[2])};
    std::sort(m, m + 3);
    if (t > 0) total += t * t * t * t * (m[1] + m[2]);
  }
  return total * kSimplexScale;
}

TEST(NoiseSimplex, BoundIsTheWorstCaseOverAllHashes) {
  // A grid over one skewed cell (all six simplices) never exceeds the bound, and the documented
  // maximum at (1/3, 2/3, 1/2) (unskewed; found by the search in noise_reference.cpp) reaches it.
  double worst = 0;
  const int g = 64;
  for (int i = 0; i < g; ++i)
    for (int j = 0; j < g; ++j)
      for (int k = 0; k < g; ++k) {
        const double fs[3] = {(i + 0.5) / g, (j + 0.5) / g, (k + 0.5) / g};
        const double t = (fs[0] + fs[1] + fs[2]) / 6.0;
        const double u[3] = {fs[0] - t, fs[1] - t, fs[2] - t};
        worst = std::max(worst, simplexWorstCase(u));
      }
  EXPECT_LE(worst, kSimplexBound);
  const double peak[3] = {0.333149, 0.666851, 0.5};
  EXPECT_NEAR(simplexWorstCase(peak), kSimplexBound, 2e-4);
  EXPECT_LE(simplexWorstCase(peak), kSimplexBound);
}

TEST(NoiseSimplex, BoundHoldsAtAdversarialPoints) {
  // Real hashes at the worst-case offset in many simplex cells, lattice points, faces, ties and
  // fractions a hair below 1, near and far from the origin.
  std::vector<double> x, y, z;
  std::mt19937_64 rng(9);
  std::uniform_int_distribution<int64_t> cell(-1000000, 1000000);
  for (int i = 0; i < 50000; ++i) {
    const double c[3] = {double(cell(rng)), double(cell(rng)), double(cell(rng))};
    const double t = (c[0] + c[1] + c[2]) / 6.0;  // unskewed lattice point
    x.push_back(c[0] - t + 0.333149);
    y.push_back(c[1] - t + 0.666851);
    z.push_back(c[2] - t + 0.5);
  }
  for (double base : {0.0, -7.0, 1e9, -1e12, 2147483648.0, 4294967296.0 - 1e-6}) {
    for (double f : {0.0, 1e-9, 0.25, 0.5, 1.0 - 1e-9, 1.0 - 0x1p-40}) {
      x.push_back(base + f);  // ties x = y = z
      y.push_back(base + f);
      z.push_back(base + f);
      x.push_back(base + f);
      y.push_back(base);
      z.push_back(-base - f);
      x.push_back(base + f);
      y.push_back(0.5);
      z.push_back(base);
    }
  }
  std::vector<float> out(x.size());
  evaluate(Basis::kSimplex, x.data(), y.data(), z.data(), x.size(), NoiseTransform{}, out.data());
  double worst = 0;
  for (size_t i = 0; i < out.size(); ++i) {
    ASSERT_TRUE(std::isfinite(out[i]));
    worst = std::max(worst, double(std::fabs(out[i])));
    ASSERT_NEAR(out[i], evaluateReference(Basis::kSimplex, x[i], y[i], z[i], NoiseTransform{}), 1e-5)
        << x[i] << " " << y[i] << " " << z[i];
  }
  EXPECT_LE(worst, kSimplexBound);
  EXPECT_GT(worst, 0.8);  // the adversarial offsets do reach far into the range
}

TEST(NoiseSimplex, ZeroAtSimplexLatticePoints) {
  // At a lattice vertex its own term has d = 0 and every other corner is at distance^2 >= 0.5.
  NoiseTransform xf;
  for (int i = -4; i < 4; ++i) {
    const double c[3] = {double(i), double(2 * i + 1), double(-3 * i)};
    const double t = (c[0] + c[1] + c[2]) / 6.0;
    EXPECT_NEAR(evaluateReference(Basis::kSimplex, c[0] - t, c[1] - t, c[2] - t, xf), 0.0, 1e-12);
  }
}

TEST(NoiseSimplex, IgnoresPeriods) {
  const Points pts(512);
  NoiseTransform plain, periodic;
  periodic.period[0] = periodic.period[1] = periodic.period[2] = 4;
  EXPECT_FALSE(basisSupportsPeriod(Basis::kSimplex));
  EXPECT_EQ(pts.eval(Basis::kSimplex, plain), pts.eval(Basis::kSimplex, periodic));
}

TEST(NoiseSimplex, RmsNearDocumented) {
  const Points pts(200000, 0.0, 500.0, 13);
  const auto out = pts.eval(Basis::kSimplex, NoiseTransform{});
  double sq = 0;
  for (float v : out) sq += double(v) * v;
  // rms of the raw kernel sum is 0.005103 (Monte Carlo with random gradients), times 76.8.
  EXPECT_NEAR(std::sqrt(sq / out.size()), 0.3919, 0.01);
}

// ---- periodic lattice noise ---------------------------------------------------------------------

const Basis kPeriodicBases[] = {Basis::kPerlin, Basis::kValueCell, Basis::kValueLinear,
                                Basis::kValueCubic};

/// Random points on a 2^-20 grid, so x + k * period is exact in double and both land on the same
/// fraction bit for bit.
Points dyadicPoints(size_t n, double spread, uint64_t seed) {
  Points p(n, 0.0, spread, seed);
  for (auto* v : {&p.x, &p.y, &p.z})
    for (double& c : *v) c = std::round(c * 0x1p20) * 0x1p-20;
  return p;
}

TEST(NoisePeriodic, RepeatsEveryPeriodIncludingNegative) {
  const Points pts = dyadicPoints(4096, 300.0, 21);
  for (uint32_t period : {1u, 2u, 3u, 7u, 64u, 1000u}) {
    NoiseTransform xf;
    xf.seed = 5;
    xf.period[0] = period;
    xf.period[1] = period + 1;
    xf.period[2] = 2 * period + 3;
    for (Basis b : kPeriodicBases) {
      const auto base = pts.eval(b, xf);
      for (int64_t k : {-1000, -3, -1, 1, 2, 77}) {
        for (int axis = 0; axis < 3; ++axis) {
          Points moved = pts;
          std::vector<double>& c = axis == 0 ? moved.x : axis == 1 ? moved.y : moved.z;
          for (double& v : c) v += double(k) * xf.period[axis];
          ASSERT_EQ(moved.eval(b, xf), base) << basisName(b) << " period " << period << " k " << k
                                             << " axis " << axis;
        }
      }
    }
  }
}

TEST(NoisePeriodic, MatchesIntegerReference) {
  // The SIMD kernels reduce cells in double, the reference in int64: both agree, also near
  // 2^31 / 2^32 cell boundaries, far from the origin and for the largest period.
  for (uint32_t period : {1u, 5u, 4096u, 4294967295u}) {
    for (double center : {0.0, -2147483648.0, 4294967296.0, -1e12, 1e15}) {
      const Points pts(2048, center, 20.0, period);
      NoiseTransform xf;
      xf.seed = 77;
      xf.period[0] = xf.period[1] = xf.period[2] = period;
      for (Basis b : kPeriodicBases) {
        const auto out = pts.eval(b, xf);
        double worst = 0;
        for (size_t i = 0; i < out.size(); ++i)
          worst = std::max(worst, std::fabs(out[i] - evaluateReference(b, pts.x[i], pts.y[i], pts.z[i], xf)));
        EXPECT_LT(worst, 1e-5) << basisName(b) << " period " << period << " at " << center;
      }
    }
  }
}

TEST(NoisePeriodic, EqualsPlainNoiseInsideFirstPeriod) {
  Points pts(4096, 0.0, 1.0, 3);
  for (auto* v : {&pts.x, &pts.y, &pts.z})
    for (double& c : *v) c = 1.0 + (c + 1.0) * 4.0;  // [1, 9): cubic's corners -1..2 stay in [0, 11)
  NoiseTransform plain, periodic;
  periodic.period[0] = periodic.period[1] = periodic.period[2] = 1u << 20;
  for (Basis b : kPeriodicBases) EXPECT_EQ(pts.eval(b, plain), pts.eval(b, periodic)) << basisName(b);
}

TEST(NoisePeriodic, VolumeOfWholePeriodsTilesSeamlessly) {
  // World [0, 2) with frequency 3.5 and period 7: opposite faces of the volume carry the same
  // values, so copies of the volume placed side by side join without a seam.
  NoiseTransform xf;
  for (int a = 0; a < 3; ++a) {
    xf.scale[a] = 3.5;
    xf.period[a] = 7;
  }
  const size_t n = 2048;
  std::vector<double> x(n), y(n), z(n), x2(n);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0.0, 2.0);
  for (size_t i = 0; i < n; ++i) {
    x[i] = 0.0;
    x2[i] = 2.0;
    y[i] = u(rng);
    z[i] = u(rng);
  }
  for (Basis b : kPeriodicBases) {
    std::vector<float> a(n), c(n);
    evaluate(b, x.data(), y.data(), z.data(), n, xf, a.data());
    evaluate(b, x2.data(), y.data(), z.data(), n, xf, c.data());
    EXPECT_EQ(a, c) << basisName(b);
  }
}

// ---- analytic gradients -------------------------------------------------------------------------

struct GradientBatch {
  std::vector<float> value, d[3];
};

GradientBatch evalGradient(Basis b, const Points& p, const NoiseTransform& xf) {
  GradientBatch g;
  const size_t n = p.x.size();
  g.value.resize(n);
  for (auto& d : g.d) d.resize(n);
  evaluateGradient(b, p.x.data(), p.y.data(), p.z.data(), n, xf, g.value.data(), g.d[0].data(),
                   g.d[1].data(), g.d[2].data());
  return g;
}

TEST(NoiseGradient, ValueIsBitForBitEvaluate) {
  const Points pts(3000, 0.0, 80.0, 31);
  NoiseTransform xf;
  xf.seed = 9;
  xf.period[1] = 11;  // ignored by simplex; exercised by the lattice bases
  for (Basis b : kAllBases) EXPECT_EQ(evalGradient(b, pts, xf).value, pts.eval(b, xf)) << basisName(b);
}

TEST(NoiseGradient, MatchesDoubleReference) {
  for (double center : {0.0, 1e9, -1e12}) {
    const Points pts(8192, center, 60.0, 17);
    NoiseTransform xf;
    xf.seed = 3;
    for (Basis b : kAllBases) {
      const auto g = evalGradient(b, pts, xf);
      double worst = 0;
      for (size_t i = 0; i < g.value.size(); ++i) {
        const NoiseSample r = evaluateGradientReference(b, pts.x[i], pts.y[i], pts.z[i], xf);
        worst = std::max(worst, std::fabs(g.value[i] - r.value));
        for (int a = 0; a < 3; ++a) worst = std::max(worst, std::fabs(g.d[a][i] - r.d[a]));
      }
      EXPECT_LT(worst, 2e-5) << basisName(b) << " at " << center;
    }
  }
}

TEST(NoiseGradient, ReferenceMatchesCentralDifferences) {
  // Central differences of the double reference, h = 1e-5: truncation error ~h^2 * |n'''| and
  // rounding ~1e-16 / h, both far below 1e-6. Value linear and cubic are only piecewise
  // polynomial across cell faces, so points within 2h of a face are skipped for them.
  const double h = 1e-5;
  const Points pts(4000, 0.0, 40.0, 23);
  NoiseTransform xf;
  xf.seed = 12;
  for (Basis b : {Basis::kPerlin, Basis::kSimplex, Basis::kValueLinear, Basis::kValueCubic}) {
    double worst = 0;
    size_t checked = 0;
    for (size_t i = 0; i < pts.x.size(); ++i) {
      const double p[3] = {pts.x[i], pts.y[i], pts.z[i]};
      bool nearFace = false;
      for (double c : p) nearFace |= std::fabs(c - std::round(c)) < 2 * h;
      if (nearFace && b != Basis::kPerlin && b != Basis::kSimplex) continue;
      const NoiseSample r = evaluateGradientReference(b, p[0], p[1], p[2], xf);
      for (int a = 0; a < 3; ++a) {
        double lo[3] = {p[0], p[1], p[2]}, hi[3] = {p[0], p[1], p[2]};
        lo[a] -= h;
        hi[a] += h;
        const double fd = (evaluateReference(b, hi[0], hi[1], hi[2], xf) -
                           evaluateReference(b, lo[0], lo[1], lo[2], xf)) / (2 * h);
        worst = std::max(worst, std::fabs(fd - r.d[a]));
      }
      ++checked;
    }
    EXPECT_GT(checked, 3900u) << basisName(b);
    EXPECT_LT(worst, 1e-6) << basisName(b);
  }
}

TEST(NoiseGradient, WithinLipschitzConstant) {
  const Points pts(100000, 0.0, 1000.0, 29);
  for (Basis b : {Basis::kPerlin, Basis::kSimplex, Basis::kValueLinear, Basis::kValueCubic}) {
    const auto g = evalGradient(b, pts, NoiseTransform{});
    double worst = 0;
    for (size_t i = 0; i < g.value.size(); ++i)
      worst = std::max(worst, std::sqrt(double(g.d[0][i]) * g.d[0][i] + double(g.d[1][i]) * g.d[1][i] +
                                        double(g.d[2][i]) * g.d[2][i]));
    EXPECT_LE(worst, basisLipschitz(b)) << basisName(b);
    EXPECT_GT(worst, 0.5 * basisLipschitz(b)) << basisName(b);  // the constant is not loose
  }
}

TEST(NoiseGradient, SimplexGradientIsContinuous) {
  // The 0.5 falloff radius keeps every kernel inside its simplex, so even the gradient is
  // continuous across simplex faces: along a fine line it changes by at most a small multiple of
  // the step (with Gustavson's 0.6 it would jump at faces).
  const size_t n = 20000;
  const double step = 1e-4;
  Points line(n);
  for (size_t i = 0; i < n; ++i) {
    const double t = step * static_cast<double>(i);
    line.x[i] = 0.1 + 0.57 * t;
    line.y[i] = -0.3 + 0.41 * t;
    line.z[i] = 0.2 + 0.71 * t;
  }
  const auto g = evalGradient(Basis::kSimplex, line, NoiseTransform{});
  double worst = 0;
  for (size_t i = 1; i < n; ++i)
    for (int a = 0; a < 3; ++a) worst = std::max(worst, double(std::fabs(g.d[a][i] - g.d[a][i - 1])));
  EXPECT_LT(worst, 200 * step);
}

TEST(NoiseGradient, PeriodicGradientsTile) {
  const Points pts = dyadicPoints(2048, 100.0, 41);
  NoiseTransform xf;
  xf.period[0] = 6;
  xf.period[1] = 9;
  xf.period[2] = 1;
  for (Basis b : {Basis::kPerlin, Basis::kValueLinear, Basis::kValueCubic}) {
    Points moved = pts;
    for (size_t i = 0; i < moved.x.size(); ++i) {
      moved.x[i] -= 6 * 7;
      moved.y[i] += 9 * 3;
      moved.z[i] -= 5;
    }
    const auto a = evalGradient(b, pts, xf), c = evalGradient(b, moved, xf);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(a.d[k], c.d[k]) << basisName(b);
  }
}

TEST(NoiseGradient, NaNCoordinatesGiveFiniteOutput) {
  Points pts(16);
  pts.x[0] = std::nan("");
  pts.y[1] = INFINITY;
  pts.z[2] = -INFINITY;
  for (Basis b : kAllBases) {
    const auto g = evalGradient(b, pts, NoiseTransform{});
    for (size_t i = 0; i < 16; ++i) {
      EXPECT_TRUE(std::isfinite(g.value[i])) << basisName(b);
      for (int a = 0; a < 3; ++a) EXPECT_TRUE(std::isfinite(g.d[a][i])) << basisName(b);
    }
  }
}

TEST(NoiseGradient, EverySimdTargetAgrees) {
  const Points pts(1024, 0.0, 30.0, 8);
  NoiseTransform xf;
  xf.period[2] = 5;
  std::vector<std::vector<float>> results;
  for (int64_t target : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(target);
    for (Basis b : kAllBases) {
      auto g = evalGradient(b, pts, xf);
      for (auto& d : g.d) results.push_back(d);
    }
  }
  hwy::SetSupportedTargetsForTest(0);
  const size_t perTarget = 3 * std::size(kAllBases);
  ASSERT_GE(results.size(), perTarget);
  for (size_t r = perTarget; r < results.size(); ++r)
    for (size_t i = 0; i < results[r].size(); ++i)
      ASSERT_NEAR(results[r][i], results[r % perTarget][i], 1e-5) << "target set " << r / perTarget;
}

// ---- lattice index helpers ----------------------------------------------------------------------

TEST(NoiseHash, IntegerLatticeIndexMatchesDoubleSplit) {
  // latticeIndexOf (int64, used by the references) equals splitLattice / stepLattice (the double
  // path the SIMD split mirrors), including across the 2^31 and 2^32 boundaries.
  std::vector<int64_t> cells = {0, 1, -1, 2147483647LL, 2147483648LL, -2147483648LL, -2147483649LL,
                                4294967295LL, 4294967296LL, -4294967296LL, (1LL << 52) - 2, -(1LL << 52)};
  std::mt19937_64 rng(2);
  for (int i = 0; i < 10000; ++i) cells.push_back(static_cast<int64_t>(rng() >> 12) - (1LL << 51));
  for (int64_t c : cells) {
    const LatticeIndex a = latticeIndexOf(c), b = splitLattice(static_cast<double>(c));
    ASSERT_EQ(a.lo, b.lo) << c;
    ASSERT_EQ(a.hi, b.hi) << c;
    for (int d : {-1, 1, 2}) {
      const LatticeIndex s = stepLattice(b, d), t = latticeIndexOf(c + d);
      ASSERT_EQ(s.lo, t.lo) << c << " + " << d;
      ASSERT_EQ(s.hi, t.hi) << c << " + " << d;
    }
  }
  EXPECT_EQ(wrapPeriod(-1, 7), 6);
  EXPECT_EQ(wrapPeriod(-14, 7), 0);
  EXPECT_EQ(wrapPeriod(13, 7), 6);
  const int64_t far = -(1LL << 52) - 3;
  EXPECT_EQ(wrapPeriod(far, 4294967295u), far % 4294967295LL + 4294967295LL);
}

TEST(NoiseHash, GradientVectorMatchesGradientDot) {
  for (uint32_t k = 0; k < 16; ++k) {
    const uint32_t h = k << 28;
    double g[3];
    gradientVector(h, g);
    EXPECT_EQ(std::fabs(g[0]) + std::fabs(g[1]) + std::fabs(g[2]), 2.0);
    for (const auto& p : {std::array<double, 3>{0.3, -0.7, 0.11}, std::array<double, 3>{-2, 5, 1}})
      EXPECT_EQ(gradientDot(h, p[0], p[1], p[2]), g[0] * p[0] + g[1] * p[1] + g[2] * p[2]) << k;
  }
}

}  // namespace
}  // namespace vdbake::noise
