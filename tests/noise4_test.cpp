// Properties of the 4D batch kernels (Perlin and simplex): agreement with the double reference,
// documented bounds, statistics, continuity in every axis including w (time), seeds, periods,
// precision far from the origin, NaN policy, SIMD target agreement.

#include <gtest/gtest.h>

#include <hwy/targets.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "noise/noise.h"

namespace vdbake::noise {
namespace {

const Basis4 kAllBases4[] = {Basis4::kPerlin, Basis4::kSimplex};

struct Points4 {
  std::vector<double> c[4];
  explicit Points4(size_t n, double center = 0.0, double spread = 50.0, uint64_t seed = 1) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-spread, spread);
    for (auto& v : c) v.resize(n);
    for (size_t i = 0; i < n; ++i)
      for (int a = 0; a < 4; ++a) c[a][i] = (a == 0 || a == 3 ? center : 0.0) + u(rng);
  }
  size_t size() const { return c[0].size(); }
  std::vector<float> eval(Basis4 b, const NoiseTransform4& xf) const {
    std::vector<float> out(size());
    evaluate4(b, c[0].data(), c[1].data(), c[2].data(), c[3].data(), size(), xf, out.data());
    return out;
  }
  double reference(Basis4 b, size_t i, const NoiseTransform4& xf) const {
    return evaluate4Reference(b, c[0][i], c[1][i], c[2][i], c[3][i], xf);
  }
};

double worstDifference(Basis4 b, const Points4& p, const NoiseTransform4& xf) {
  const auto out = p.eval(b, xf);
  double worst = 0;
  for (size_t i = 0; i < out.size(); ++i) worst = std::max(worst, std::fabs(out[i] - p.reference(b, i, xf)));
  return worst;
}

TEST(Noise4, MatchesDoubleReference) {
  NoiseTransform4 xf;
  xf.seed = 42;
  xf.scale[3] = 0.37;
  xf.offset[2] = -3.25;
  for (Basis4 b : kAllBases4) EXPECT_LT(worstDifference(b, Points4(20000), xf), 1e-5) << basisName(b);
}

TEST(Noise4, OddBatchSizesMatchWholeBatches) {
  const Points4 pts(1100);
  for (Basis4 b : kAllBases4) {
    const auto whole = pts.eval(b, NoiseTransform4{});
    std::vector<float> part(600);
    evaluate4(b, pts.c[0].data() + 3, pts.c[1].data() + 3, pts.c[2].data() + 3, pts.c[3].data() + 3,
              part.size(), NoiseTransform4{}, part.data());
    for (size_t i = 0; i < part.size(); ++i) ASSERT_EQ(part[i], whole[i + 3]) << basisName(b);
  }
}

/// Adversarial worst case over all hashes at a 4D point, written independently of the library:
/// each corner takes its best gradient, the sum of its three largest |offset| components.
double top3(const double d[4]) {
  double m[4] = {std::fabs(d[0]), std::fabs(d[1]), std::fabs(d[2]), std::fabs(d[3])};
  std::sort(m, m + 4);
  return m[1] + m[2] + m[3];
}

double perlin4WorstCase(const double f[4]) {
  double total = 0;
  for (int m = 0; m < 16; ++m) {
    double w = 1, d[4];
    for (int a = 0; a < 4; ++a) {
      const int up = (m >> a) & 1;
      const double t = f[a], q = t * t * t * (t * (t * 6 - 15) + 10);
      w *= up ? q : 1 - q;
      d[a] = t - up;
    }
    total += w * top3(d);
  }
  return total;
}

double simplex4WorstCase(const double fs[4]) {  // fs: skewed fraction in the unit cell
  const double G = (5.0 - std::sqrt(5.0)) / 20.0;
  int order[4] = {0, 1, 2, 3};
  std::stable_sort(order, order + 4, [&](int a, int b) { return fs[a] > fs[b]; });
  double d[4], total = 0;
  const double t0 = (fs[0] + fs[1] + fs[2] + fs[3]) * G;
  for (int a = 0; a < 4; ++a) d[a] = fs[a] - t0;
  for (int k = 0; k <= 4; ++k) {
    if (k > 0)
      for (int a = 0; a < 4; ++a) d[a] += G - (a == order[k - 1] ? 1.0 : 0.0);
    const double t = 0.5 - (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] + d[3] * d[3]);
    if (t > 0) total += t * t * t * t * top3(d);
  }
  return total * kSimplex4Scale;
}

TEST(Noise4, BoundsAreTheWorstCaseOverAllHashes) {
  // A grid over one cell stays within the documented bounds, and the documented maxima (found
  // by the search described in noise_reference.cpp) reach them.
  double worstPerlin = 0, worstSimplex = 0;
  const int g = 20;
  for (int i = 0; i < g * g * g * g; ++i) {
    const double f[4] = {(i % g + 0.5) / g, (i / g % g + 0.5) / g, (i / g / g % g + 0.5) / g,
                         (i / g / g / g + 0.5) / g};
    worstPerlin = std::max(worstPerlin, perlin4WorstCase(f));
    worstSimplex = std::max(worstSimplex, simplex4WorstCase(f));
  }
  EXPECT_LE(worstPerlin, kPerlin4Bound);
  EXPECT_LE(worstSimplex, kSimplex4Bound);
  const double perlinPeak[4] = {0.518375, 0.356412, 0.508074, 0.5};
  EXPECT_NEAR(perlin4WorstCase(perlinPeak), kPerlin4Bound, 2e-4);
  // The simplex peak, (0.000012, 0.136086, 0.136086, 0.136086) unskewed, as a skewed fraction.
  const double u[4] = {0.000012, 0.136086, 0.136086, 0.136086};
  const double s = (u[0] + u[1] + u[2] + u[3]) * (std::sqrt(5.0) - 1.0) / 4.0;
  double fs[4];
  for (int a = 0; a < 4; ++a) fs[a] = u[a] + s - std::floor(u[a] + s);
  EXPECT_NEAR(simplex4WorstCase(fs), kSimplex4Bound, 2e-4);
}

TEST(Noise4, StaysWithinDocumentedBound) {
  // Random points, then adversarial ones: near the worst-case offsets in many cells, lattice
  // points, faces, fractions a hair below 1, ties in the simplex order.
  Points4 pts(200000, 0.0, 1000.0, 7);
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int64_t> cell(-100000, 100000);
  const double perlinPeak[4] = {0.518375, 0.356412, 0.508074, 0.5};
  for (int i = 0; i < 20000; ++i)
    for (int a = 0; a < 4; ++a) pts.c[a].push_back(double(cell(rng)) + perlinPeak[a]);
  for (double base : {0.0, -5.0, 1e9, 2147483648.0})
    for (double f : {0.0, 1e-9, 0.5, 1.0 - 1e-9})
      for (int a = 0; a < 4; ++a) pts.c[a].push_back(base + (a == 1 ? 0.0 : f));
  for (Basis4 b : kAllBases4) {
    const auto out = pts.eval(b, NoiseTransform4{});
    const auto [lo, hi] = std::minmax_element(out.begin(), out.end());
    EXPECT_LE(std::fabs(*lo), basisBound(b)) << basisName(b);
    EXPECT_LE(std::fabs(*hi), basisBound(b)) << basisName(b);
    EXPECT_GT(*hi - *lo, 0.9 * basisBound(b)) << basisName(b);
    for (float v : out) ASSERT_TRUE(std::isfinite(v));
  }
}

TEST(Noise4, MeanNearZeroAndRmsAsDocumented) {
  const Points4 pts(200000, 0.0, 500.0, 3);
  // Perlin 4D is raw (rms 0.293, close to 3D Perlin's 0.270); simplex 4D is 62.7 * 0.004041.
  const double rms[] = {0.2927, 0.2534};
  for (Basis4 b : kAllBases4) {
    const auto out = pts.eval(b, NoiseTransform4{});
    double sum = 0, sq = 0;
    for (float v : out) {
      sum += v;
      sq += double(v) * v;
    }
    EXPECT_NEAR(sum / out.size(), 0.0, 0.02) << basisName(b);
    EXPECT_NEAR(std::sqrt(sq / out.size()), rms[static_cast<int>(b)], 0.01) << basisName(b);
  }
}

TEST(Noise4, PerlinIsZeroOnLatticePoints) {
  for (int i = -5; i < 5; ++i)
    EXPECT_EQ(evaluate4Reference(Basis4::kPerlin, i, 2 * i, -3 * i, 7 * i, NoiseTransform4{}), 0.0);
}

TEST(Noise4, ContinuousInEveryAxisIncludingTime) {
  // Steps of 1e-3 along each axis and a diagonal: never more than Lipschitz * step (+ rounding),
  // so an animation advancing w by small steps evolves smoothly.
  const size_t n = 8192;
  const double step = 1e-3;
  const double dirs[][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}, {0.5, 0.5, 0.5, 0.5}};
  for (const auto& dir : dirs) {
    Points4 line(n);
    for (size_t i = 0; i < n; ++i)
      for (int a = 0; a < 4; ++a) line.c[a][i] = 0.37 * (a + 1) - 2.0 + dir[a] * step * static_cast<double>(i);
    for (Basis4 b : kAllBases4) {
      const auto out = line.eval(b, NoiseTransform4{});
      const double limit = basisLipschitz(b) * step + 4e-6;
      size_t moved = 0;
      for (size_t i = 1; i < n; ++i) {
        ASSERT_LE(std::fabs(out[i] - out[i - 1]), limit) << basisName(b) << " step " << i;
        moved += out[i] != out[i - 1];
      }
      EXPECT_GT(moved, n * 9 / 10) << basisName(b);  // the axis is really used
    }
  }
}

TEST(Noise4, TimeSlicesDecorrelate) {
  // Slices one lattice unit apart in w are unrelated patterns (the w axis has its own hash key).
  Points4 a(20000, 0.0, 100.0, 5);
  Points4 b = a;
  for (double& w : b.c[3]) w += 1.0;
  for (Basis4 basis : kAllBases4) {
    const auto va = a.eval(basis, NoiseTransform4{}), vb = b.eval(basis, NoiseTransform4{});
    double sab = 0, saa = 0, sbb = 0;
    for (size_t i = 0; i < va.size(); ++i) {
      sab += double(va[i]) * vb[i];
      saa += double(va[i]) * va[i];
      sbb += double(vb[i]) * vb[i];
    }
    EXPECT_LT(std::fabs(sab / std::sqrt(saa * sbb)), 0.1) << basisName(basis);
  }
}

TEST(Noise4, TiesInTheSimplexOrderMatchReference) {
  // Equal coordinates give equal skewed fractions: the simplex must still be one valid simplex
  // (ties broken by axis order), as in the reference. Recipes hit these on axis-aligned slices.
  Points4 pts(0);
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  for (int i = 0; i < 4096; ++i) {
    const double a = std::round(u(rng) * 64) / 64, b = std::round(u(rng) * 64) / 64;
    const double pattern[4][4] = {{a, a, a, a}, {a, b, a, b}, {a, a, b, b}, {b, a, a, a}};
    for (int a4 = 0; a4 < 4; ++a4) pts.c[a4].push_back(pattern[i % 4][a4]);
  }
  for (Basis4 b : kAllBases4) EXPECT_LT(worstDifference(b, pts, NoiseTransform4{}), 1e-5) << basisName(b);
}

TEST(Noise4, SeedChangesOutputAndReproduces) {
  const Points4 pts(4096);
  NoiseTransform4 a, b;
  a.seed = 1;
  b.seed = 2;
  for (Basis4 basis : kAllBases4) {
    const auto va = pts.eval(basis, a), vb = pts.eval(basis, b), va2 = pts.eval(basis, a);
    EXPECT_EQ(va, va2);
    size_t differ = 0;
    for (size_t i = 0; i < va.size(); ++i) differ += va[i] != vb[i];
    EXPECT_GT(differ, va.size() * 9 / 10) << basisName(basis);
  }
}

TEST(Noise4, PerlinPeriodsTileEveryAxisIncludingNegative) {
  // Points on a 2^-20 grid so shifts by whole periods are exact.
  Points4 pts(4096, 0.0, 200.0, 11);
  for (auto& v : pts.c)
    for (double& x : v) x = std::round(x * 0x1p20) * 0x1p-20;
  NoiseTransform4 xf;
  const uint32_t periods[4] = {3, 8, 1, 5};
  std::copy(periods, periods + 4, xf.period);
  const auto base = pts.eval(Basis4::kPerlin, xf);
  for (int axis = 0; axis < 4; ++axis)
    for (int64_t k : {-100, -1, 1, 3}) {
      Points4 moved = pts;
      for (double& x : moved.c[axis]) x += double(k) * periods[axis];
      ASSERT_EQ(moved.eval(Basis4::kPerlin, xf), base) << "axis " << axis << " k " << k;
    }
  EXPECT_LT(worstDifference(Basis4::kPerlin, pts, xf), 1e-5);  // the int64 reference agrees
  EXPECT_TRUE(basisSupportsPeriod(Basis4::kPerlin));
  EXPECT_FALSE(basisSupportsPeriod(Basis4::kSimplex));
}

TEST(Noise4, SeamlessLoopOnACircle) {
  // A loop of T frames: (z, w) on a circle of radius r. Every step, including the wrap from
  // frame T - 1 back to frame 0, changes a voxel by at most Lipschitz * chord, and the loop moves
  // (it is not a constant).
  const size_t n = 512, frames = 64;
  const double r = 2.0, pi = 3.14159265358979323846;
  std::vector<double> x(n), y(n), z(n), w(n);
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  for (size_t i = 0; i < n; ++i) {
    x[i] = u(rng);
    y[i] = u(rng);
  }
  for (Basis4 b : kAllBases4) {
    std::vector<float> first, prev, cur(n);
    double change = 0;
    for (size_t f = 0; f <= frames; ++f) {
      const double angle = 2.0 * pi * static_cast<double>(f % frames) / frames;
      std::fill(z.begin(), z.end(), r * std::cos(angle));
      std::fill(w.begin(), w.end(), r * std::sin(angle));
      evaluate4(b, x.data(), y.data(), z.data(), w.data(), n, NoiseTransform4{}, cur.data());
      if (f == 0) first = cur;
      if (f > 0) {
        const double chord = 2.0 * r * std::sin(pi / frames);
        for (size_t i = 0; i < n; ++i) {
          ASSERT_LE(std::fabs(cur[i] - prev[i]), basisLipschitz(b) * chord + 4e-6) << basisName(b);
          change = std::max(change, double(std::fabs(cur[i] - first[i])));
        }
      }
      prev = cur;
    }
    EXPECT_GT(change, 0.3) << basisName(b);
  }
}

TEST(Noise4, FarFromOriginAsSharpAsNearIt) {
  for (double center : {1e6, 1e9, 1e12, 2147483648.0 + 3.0, -2147483648.0 - 3.0, -1e12}) {
    const size_t n = 8192;
    Points4 grid(n);
    for (size_t i = 0; i < n; ++i) {
      grid.c[0][i] = center + 0.013 * static_cast<double>(i % 64);
      grid.c[1][i] = 0.021 * static_cast<double>(i / 64);
      grid.c[2][i] = 0.5;
      grid.c[3][i] = center + 0.25;  // time far from 0 too
    }
    for (Basis4 b : kAllBases4) {
      const auto out = grid.eval(b, NoiseTransform4{});
      size_t distinct = 0;
      for (size_t i = 0; i < n; ++i) {
        ASSERT_TRUE(std::isfinite(out[i]));
        if (i % 64 && out[i] != out[i - 1]) ++distinct;
      }
      EXPECT_GT(distinct, n * 9 / 10) << basisName(b) << " blocky at " << center;
      EXPECT_LT(worstDifference(b, grid, NoiseTransform4{}), 1e-5) << basisName(b) << " at " << center;
    }
  }
}

TEST(Noise4, SameLocalPatternFarAway) {
  // Along a fine line, the rms step between neighbouring samples (a measure of sharpness) is the
  // same at 1e12 as at the origin: the skew in double loses no detail far away.
  for (Basis4 b : kAllBases4) {
    double spread[2];
    int k = 0;
    for (double center : {0.0, 1e12}) {
      const size_t n = 4096;
      Points4 line(n);
      for (size_t i = 0; i < n; ++i) {
        line.c[0][i] = center + 0.01 * static_cast<double>(i);
        line.c[1][i] = 0.3;
        line.c[2][i] = 0.6;
        line.c[3][i] = center;
      }
      const auto out = line.eval(b, NoiseTransform4{});
      double sq = 0;
      for (size_t i = 1; i < n; ++i) sq += double(out[i] - out[i - 1]) * (out[i] - out[i - 1]);
      spread[k++] = std::sqrt(sq / (n - 1));
    }
    EXPECT_NEAR(spread[1] / spread[0], 1.0, 0.35) << basisName(b);
  }
}

TEST(Noise4, NaNCoordinatesGiveFiniteOutput) {
  Points4 pts(16);
  pts.c[0][0] = std::nan("");
  pts.c[1][1] = INFINITY;
  pts.c[2][2] = -INFINITY;
  pts.c[3][3] = std::nan("");
  for (Basis4 b : kAllBases4) {
    NoiseTransform4 xf;
    xf.period[3] = 4;
    for (float v : pts.eval(b, xf)) EXPECT_TRUE(std::isfinite(v)) << basisName(b);
  }
}

TEST(Noise4, EverySimdTargetAgrees) {
  const Points4 pts(2048);
  NoiseTransform4 xf;
  xf.period[1] = 6;
  std::vector<std::vector<float>> results;
  for (int64_t target : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(target);
    EXPECT_EQ(std::string(activeTarget()), hwy::TargetName(target));
    for (Basis4 b : kAllBases4) results.push_back(pts.eval(b, xf));
  }
  hwy::SetSupportedTargetsForTest(0);
  const size_t perTarget = std::size(kAllBases4);
  ASSERT_GE(results.size(), perTarget);
  for (size_t r = perTarget; r < results.size(); ++r)
    for (size_t i = 0; i < results[r].size(); ++i)
      ASSERT_NEAR(results[r][i], results[r % perTarget][i], 2e-6) << "target set " << r / perTarget;
}

// ---- 4D analytic gradients ----------------------------------------------------------------------

struct Gradient4Batch {
  std::vector<float> value, d[4];
};

Gradient4Batch evalGradient4(Basis4 b, const Points4& p, const NoiseTransform4& xf) {
  Gradient4Batch g;
  const size_t n = p.size();
  g.value.resize(n);
  for (auto& d : g.d) d.resize(n);
  evaluate4Gradient(b, p.c[0].data(), p.c[1].data(), p.c[2].data(), p.c[3].data(), n, xf,
                    g.value.data(), g.d[0].data(), g.d[1].data(), g.d[2].data(), g.d[3].data());
  return g;
}

TEST(Noise4Gradient, ValueIsBitForBitEvaluate4) {
  const Points4 pts(3000, 0.0, 80.0, 31);
  NoiseTransform4 xf;
  xf.seed = 4;
  xf.period[3] = 9;
  for (Basis4 b : kAllBases4) EXPECT_EQ(evalGradient4(b, pts, xf).value, pts.eval(b, xf)) << basisName(b);
}

TEST(Noise4Gradient, MatchesDoubleReference) {
  for (double center : {0.0, 1e9, -1e12}) {
    const Points4 pts(8192, center, 60.0, 19);
    NoiseTransform4 xf;
    xf.seed = 6;
    for (Basis4 b : kAllBases4) {
      const auto g = evalGradient4(b, pts, xf);
      double worst = 0;
      for (size_t i = 0; i < pts.size(); ++i) {
        const NoiseSample4 r =
            evaluate4GradientReference(b, pts.c[0][i], pts.c[1][i], pts.c[2][i], pts.c[3][i], xf);
        worst = std::max(worst, std::fabs(g.value[i] - r.value));
        for (int a = 0; a < 4; ++a) worst = std::max(worst, std::fabs(g.d[a][i] - r.d[a]));
      }
      EXPECT_LT(worst, 2e-5) << basisName(b) << " at " << center;
    }
  }
}

TEST(Noise4Gradient, ReferenceMatchesCentralDifferences) {
  // h = 1e-5: truncation ~h^2 |n'''| and rounding ~1e-16 / h, both far below 1e-6.
  const double h = 1e-5;
  const Points4 pts(3000, 0.0, 40.0, 23);
  NoiseTransform4 xf;
  xf.seed = 12;
  for (Basis4 b : kAllBases4) {
    double worst = 0;
    for (size_t i = 0; i < pts.size(); ++i) {
      const double p[4] = {pts.c[0][i], pts.c[1][i], pts.c[2][i], pts.c[3][i]};
      const NoiseSample4 r = evaluate4GradientReference(b, p[0], p[1], p[2], p[3], xf);
      for (int a = 0; a < 4; ++a) {
        double lo[4] = {p[0], p[1], p[2], p[3]}, hi[4] = {p[0], p[1], p[2], p[3]};
        lo[a] -= h;
        hi[a] += h;
        const double fd = (evaluate4Reference(b, hi[0], hi[1], hi[2], hi[3], xf) -
                           evaluate4Reference(b, lo[0], lo[1], lo[2], lo[3], xf)) / (2 * h);
        worst = std::max(worst, std::fabs(fd - r.d[a]));
      }
    }
    EXPECT_LT(worst, 1e-6) << basisName(b);
  }
}

TEST(Noise4Gradient, WithinLipschitzConstant) {
  const Points4 pts(100000, 0.0, 1000.0, 29);
  for (Basis4 b : kAllBases4) {
    const auto g = evalGradient4(b, pts, NoiseTransform4{});
    double worst = 0;
    for (size_t i = 0; i < pts.size(); ++i) {
      double sq = 0;
      for (int a = 0; a < 4; ++a) sq += double(g.d[a][i]) * g.d[a][i];
      worst = std::max(worst, std::sqrt(sq));
    }
    EXPECT_LE(worst, basisLipschitz(b)) << basisName(b);
    EXPECT_GT(worst, 0.4 * basisLipschitz(b)) << basisName(b);
  }
}

TEST(Noise4Gradient, PeriodicAndFiniteAndSameOnEveryTarget) {
  Points4 pts(1024, 0.0, 30.0, 8);
  for (auto& v : pts.c)
    for (double& x : v) x = std::round(x * 0x1p20) * 0x1p-20;
  pts.c[0][0] = std::nan("");
  pts.c[3][1] = INFINITY;
  NoiseTransform4 xf;
  xf.period[0] = 4;
  xf.period[3] = 3;
  Points4 moved = pts;
  for (double& x : moved.c[0]) x += 8;
  for (double& x : moved.c[3]) x -= 3;
  moved.c[0][0] = std::nan("");
  moved.c[3][1] = INFINITY;
  const auto a = evalGradient4(Basis4::kPerlin, pts, xf), c = evalGradient4(Basis4::kPerlin, moved, xf);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(a.d[k], c.d[k]);
  std::vector<std::vector<float>> results;
  for (int64_t target : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(target);
    for (Basis4 b : kAllBases4) {
      auto g = evalGradient4(b, pts, xf);
      for (auto& d : g.d) {
        for (float v : d) ASSERT_TRUE(std::isfinite(v));
        results.push_back(d);
      }
    }
  }
  hwy::SetSupportedTargetsForTest(0);
  const size_t perTarget = 4 * std::size(kAllBases4);
  ASSERT_GE(results.size(), perTarget);
  for (size_t r = perTarget; r < results.size(); ++r)
    for (size_t i = 0; i < results[r].size(); ++i)
      ASSERT_NEAR(results[r][i], results[r % perTarget][i], 1e-5) << "target set " << r / perTarget;
}

TEST(Noise4, NamesRoundTrip) {
  for (Basis4 b : kAllBases4) {
    Basis4 parsed;
    ASSERT_TRUE(parseBasis(basisName(b), &parsed));
    EXPECT_EQ(parsed, b);
  }
  Basis4 unused;
  EXPECT_FALSE(parseBasis("value_linear", &unused));
}

}  // namespace
}  // namespace vdbake::noise
