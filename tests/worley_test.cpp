// Worley noise: exactness against a brute-force search, the derived bounds, continuity, seeds,
// tiling, precision far from the origin, and the node kinds.

#include <gtest/gtest.h>

#include <hwy/targets.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "field/registry.h"
#include "noise/hash.h"
#include "noise/worley.h"

namespace vdbake::noise {
namespace {

struct MetricCase {
  WorleyMetric metric;
  double p;
  const char* name;
};
const MetricCase kMetrics[] = {{WorleyMetric::kEuclidean, 2, "euclidean"},
                               {WorleyMetric::kManhattan, 1, "manhattan"},
                               {WorleyMetric::kChebyshev, 1, "chebyshev"},
                               {WorleyMetric::kMinkowski, 0.5, "minkowski0.5"},
                               {WorleyMetric::kMinkowski, 3.0, "minkowski3"}};
const double kJitters[] = {0.0, 0.46, 0.8, 1.0};

double norm(const MetricCase& m, double x, double y, double z) {
  x = std::fabs(x), y = std::fabs(y), z = std::fabs(z);
  switch (m.metric) {
    case WorleyMetric::kEuclidean: return std::sqrt(x * x + y * y + z * z);
    case WorleyMetric::kManhattan: return x + y + z;
    case WorleyMetric::kChebyshev: return std::max({x, y, z});
    case WorleyMetric::kMinkowski: return std::pow(std::pow(x, m.p) + std::pow(y, m.p) + std::pow(z, m.p), 1 / m.p);
  }
  return 0;
}

WorleyParams params(const MetricCase& m, double jitter, WorleyOutput out = WorleyOutput::kF1) {
  WorleyParams w;
  w.metric = m.metric;
  w.minkowskiP = m.p;
  w.jitter = jitter;
  w.output = out;
  return w;
}

/// Brute force written from the header's contract alone (feature position, hash bits), in
/// double, over a cube of cells far larger than the derived search radius.
struct Brute {
  double f[4];           ///< the four nearest distances
  double cubeOnly[4];    ///< the same restricted to the 3x3x3 cells
  uint32_t nearestHash;  ///< hash h of the F1 cell
};

Brute bruteForce(const WorleyParams& w, const MetricCase& m, const double pos[3], const NoiseTransform& xf,
                 int radius) {
  double frac[3], cell[3];
  for (int a = 0; a < 3; ++a) {
    double u = pos[a] * xf.scale[a] + xf.offset[a];
    if (std::isnan(u)) u = 0;
    u = std::clamp(u, -kMaxLatticeCoord, kMaxLatticeCoord);
    cell[a] = std::floor(u);
    frac[a] = u - cell[a];
  }
  auto key = [&](int a, int d) {
    double c = cell[a] + d;
    if (w.period[a] > 0) {
      const double p = static_cast<double>(w.period[a]);
      c = std::fmod(c, p);
      if (c < 0) c += p;
    }
    return axisKey(a, splitLattice(c));
  };
  const uint32_t seed = mixSeed(xf.seed);
  Brute b;
  std::fill_n(b.f, 4, INFINITY);
  std::fill_n(b.cubeOnly, 4, INFINITY);
  b.nearestHash = 0;
  for (int dz = -radius; dz <= radius; ++dz)
    for (int dy = -radius; dy <= radius; ++dy)
      for (int dx = -radius; dx <= radius; ++dx) {
        const uint32_t h = mix32(seed ^ key(0, dx) ^ key(1, dy) ^ key(2, dz));
        const uint32_t h2 = mix32(h ^ kWorleyJitterSalt);
        const double r[3] = {(h >> 11) * 0x1p-21, (h2 >> 11) * 0x1p-21, (((h & 0x7ff) << 10) | (h2 & 0x3ff)) * 0x1p-21};
        const int d[3] = {dx, dy, dz};
        double o[3];
        for (int a = 0; a < 3; ++a) o[a] = d[a] + 0.5 + w.jitter * (r[a] - 0.5) - frac[a];
        const double dist = norm(m, o[0], o[1], o[2]);
        const bool inCube = std::abs(dx) <= 1 && std::abs(dy) <= 1 && std::abs(dz) <= 1;
        if (dist < b.f[0]) b.nearestHash = h;
        double v = dist;
        for (int k = 0; k < 4; ++k)
          if (v < b.f[k]) std::swap(b.f[k], v);
        if (inCube) {
          v = dist;
          for (int k = 0; k < 4; ++k)
            if (v < b.cubeOnly[k]) std::swap(b.cubeOnly[k], v);
        }
      }
  return b;
}

/// A search radius comfortably beyond what the header's bound requires.
int bruteRadius(const MetricCase& m, double jitter) {
  return static_cast<int>(std::ceil(worleyDistanceBound(m.metric, m.p, jitter, 4) - 0.5 + jitter / 2)) + 1;
}

struct Points {
  std::vector<double> x, y, z;
  void add(double a, double b, double c) {
    x.push_back(a);
    y.push_back(b);
    z.push_back(c);
  }
  size_t size() const { return x.size(); }
  std::vector<float> eval(const WorleyParams& w, const NoiseTransform& xf = {}) const {
    std::vector<float> out(size());
    evaluateWorley(w, x.data(), y.data(), z.data(), size(), xf, out.data());
    return out;
  }
};

Points randomPoints(size_t n, uint64_t seed, double center = 0, double spread = 50) {
  Points p;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-spread, spread);
  for (size_t i = 0; i < n; ++i) p.add(center + u(rng), u(rng), u(rng));
  return p;
}

/// Points on and next to cell faces, edges and corners, where far cells matter most.
Points adversarialPoints(size_t cells, uint64_t seed) {
  const double fracs[] = {0.0, 1e-7, 0.02, 0.5, 0.98, 1 - 1e-7, std::nextafter(1.0, 0.0)};
  Points p;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> cell(-1000, 1000);
  std::uniform_int_distribution<int> pick(0, 6);
  for (size_t i = 0; i < cells; ++i) {
    const double cx = cell(rng), cy = cell(rng), cz = cell(rng);
    for (int j = 0; j < 8; ++j) p.add(cx + fracs[pick(rng)], cy + fracs[pick(rng)], cz + fracs[pick(rng)]);
  }
  return p;
}

const WorleyOutput kFk[4] = {WorleyOutput::kF1, WorleyOutput::kF2, WorleyOutput::kF3, WorleyOutput::kF4};

TEST(Worley, MatchesBruteForceForEveryMetricJitterAndK) {
  for (const MetricCase& m : kMetrics) {
    const bool slow = m.metric == WorleyMetric::kMinkowski && m.p < 1;  // brute radius ~10
    for (double jitter : kJitters) {
      Points pts = randomPoints(slow ? 300 : 2000, 11);
      const Points adv = adversarialPoints(slow ? 40 : 250, 12);
      for (size_t i = 0; i < adv.size(); ++i) pts.add(adv.x[i], adv.y[i], adv.z[i]);
      const int radius = bruteRadius(m, jitter);
      std::vector<Brute> brute;
      for (size_t i = 0; i < pts.size(); ++i) {
        const double pos[3] = {pts.x[i], pts.y[i], pts.z[i]};
        brute.push_back(bruteForce(params(m, jitter), m, pos, {}, radius));
      }
      for (int k = 0; k < 4; ++k) {
        const auto out = pts.eval(params(m, jitter, kFk[k]));
        size_t beyond = 0;
        for (size_t i = 0; i < pts.size(); ++i) {
          const double truth = brute[i].f[k];
          ASSERT_NEAR(out[i], truth, 2e-6 * std::max(1.0, truth))
              << m.name << " jitter " << jitter << " F" << k + 1 << " at (" << pts.x[i] << ", " << pts.y[i]
              << ", " << pts.z[i] << ")";
          beyond += brute[i].cubeOnly[k] > truth + 1e-12;  // strictly closer outside (not a tie)
        }
        // The derivation: a 3x3x3 search is exact when B_k <= 1.5 - jitter/2.
        if (worleyDistanceBound(m.metric, m.p, jitter, k + 1) <= 1.5 - jitter / 2) {
          EXPECT_EQ(beyond, 0u) << m.name << " jitter " << jitter << " F" << k + 1;
        }
      }
    }
  }
}

TEST(Worley, FindsTheFarFeaturesA3x3x3SearchMisses) {
  // Random points rarely need far cells, so hunt for those that do: near lattice vertices (where
  // the k-th distance is largest), keep the points whose 3x3x3-only answer the far-cell bound
  // cannot confirm, and of those the ones where a big brute force finds a strictly closer far
  // feature. The kernel must match the brute force on every one of them.
  std::mt19937_64 rng(99);
  std::uniform_int_distribution<int> cell(-100000, 100000);
  std::uniform_real_distribution<double> nearFace(-0.06, 0.06);
  for (const MetricCase& m : kMetrics) {
    if (m.metric == WorleyMetric::kChebyshev) continue;  // F1 never needs far cells; F2+ below
    for (double jitter : {0.8, 1.0}) {
      const int radius = bruteRadius(m, jitter);
      for (int k = 0; k < 4; ++k) {
        Points found;
        std::vector<double> truth;
        const bool slow = m.metric == WorleyMetric::kMinkowski;  // pow per axis per cell
        const int tries = slow ? 20000 : 150000;
        for (int t = 0; t < tries && found.size() < (slow ? 15u : 40u); ++t) {
          double pos[3];
          for (double& c : pos) c = cell(rng) + nearFace(rng);
          const Brute cube = bruteForce(params(m, jitter), m, pos, {}, 1);
          double reach = INFINITY;
          for (double c : pos) reach = std::min({reach, c - std::floor(c), 1 - (c - std::floor(c))});
          reach += 1.5 - jitter / 2;
          if (cube.f[k] <= reach) continue;  // proven by the bound: no far cell can matter
          const Brute full = bruteForce(params(m, jitter), m, pos, {}, radius);
          if (!(full.f[k] < cube.f[k] - 1e-4)) continue;
          found.add(pos[0], pos[1], pos[2]);
          truth.push_back(full.f[k]);
        }
        // At full jitter such points are common enough to find for these metrics (Minkowski 3,
        // closer to Chebyshev, has few; at jitter 0.8 some metrics and k have none).
        if (jitter == 1.0 && !(m.metric == WorleyMetric::kMinkowski && m.p > 1)) {
          EXPECT_GE(found.size(), 3u) << m.name << " F" << k + 1;
        }
        const auto out = found.eval(params(m, jitter, kFk[k]));
        for (size_t i = 0; i < found.size(); ++i)
          ASSERT_NEAR(out[i], truth[i], 2e-6 * std::max(1.0, truth[i])) << m.name << " F" << k + 1;
        std::printf("%-13s jitter %.1f F%d: %2zu points where a 3x3x3 search is wrong, all exact\n", m.name,
                    jitter, k + 1, found.size());
      }
    }
  }
}

TEST(Worley, CellIdIsTheNearestCellsHash) {
  const MetricCase m = kMetrics[0];
  const Points pts = randomPoints(3000, 21);
  const auto id = pts.eval(params(m, 1.0, WorleyOutput::kCellId));
  const auto value = pts.eval(params(m, 1.0, WorleyOutput::kCellValue));
  for (size_t i = 0; i < pts.size(); ++i) {
    const double pos[3] = {pts.x[i], pts.y[i], pts.z[i]};
    const Brute b = bruteForce(params(m, 1.0), m, pos, {}, 3);
    if (b.f[1] - b.f[0] < 1e-5) continue;  // a near tie: either cell is right
    ASSERT_EQ(id[i], static_cast<float>(mix32(b.nearestHash ^ kWorleyIdSalt) >> 8) * 0x1p-24f);
    ASSERT_EQ(value[i], hashToValue(mix32(b.nearestHash ^ kWorleyValueSalt)));
  }
  double mean = 0;
  for (float v : id) mean += v;
  EXPECT_NEAR(mean / id.size(), 0.5, 0.03);
}

TEST(Worley, SimdMatchesScalarSearchBitForBit) {
  const Points pts = randomPoints(4096, 5);
  for (const MetricCase& m : kMetrics)
    for (double jitter : {0.3, 1.0})
      for (int o = 0; o <= static_cast<int>(WorleyOutput::kCellValue); ++o)
        for (bool squared : {false, true}) {
          WorleyParams w = params(m, jitter, static_cast<WorleyOutput>(o));
          w.squared = squared;
          w.weights[0] = -0.7, w.weights[1] = 0.4, w.weights[2] = 0.25, w.weights[3] = 0.1, w.bias = 0.3;
          const auto simd = pts.eval(w);
          std::vector<float> scalar(pts.size());
          detail::worleyScalar(w, pts.x.data(), pts.y.data(), pts.z.data(), pts.size(), {}, scalar.data());
          for (size_t i = 0; i < pts.size(); ++i)
            ASSERT_EQ(simd[i], scalar[i]) << m.name << " " << worleyOutputName(w.output) << " " << i;
        }
}

TEST(Worley, EverySimdTargetAgrees) {
  const Points pts = randomPoints(2048, 8);
  WorleyParams w = params(kMetrics[0], 1.0, WorleyOutput::kF2MinusF1);
  std::vector<std::vector<float>> results;
  std::string names;
  for (int64_t target : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(target);
    names += std::string(detail::worleyActiveTarget()) + " ";
    EXPECT_EQ(std::string(detail::worleyActiveTarget()), hwy::TargetName(target));
    results.push_back(pts.eval(w));
  }
  hwy::SetSupportedTargetsForTest(0);
  std::printf("worley targets compared: %s\n", names.c_str());
  for (size_t r = 1; r < results.size(); ++r) EXPECT_EQ(results[r], results[0]) << "target " << r;
}

TEST(Worley, OddBatchSizesMatchWholeBatches) {
  const Points pts = randomPoints(1500, 3);
  const WorleyParams w = params(kMetrics[0], 1.0, WorleyOutput::kF2);
  const auto whole = pts.eval(w);
  std::vector<float> part(531);
  evaluateWorley(w, pts.x.data() + 7, pts.y.data() + 7, pts.z.data() + 7, part.size(), {}, part.data());
  for (size_t i = 0; i < part.size(); ++i) ASSERT_EQ(part[i], whole[i + 7]);
}

// ---- bounds -----------------------------------------------------------------------------------

TEST(Worley, DerivedBoundIsTheSupremum) {
  // The k-th distance is monotone in each cell's feature distance and the features are
  // independent, so its supremum at q is the k-th smallest over cells of the farthest point of
  // each jitter box. Search q densely (one octant of the cell suffices by symmetry) and compare
  // with the closed form of worley.h.
  const int n = 16;
  for (const MetricCase& m : kMetrics)
    for (double j : {0.0, 0.3, 0.46, 0.8, 1.0}) {
      double worst[4] = {0, 0, 0, 0};
      for (int a = 0; a <= n; ++a)
        for (int b = a; b <= n; ++b)
          for (int c = b; c <= n; ++c) {
            const double q[3] = {0.5 * a / n, 0.5 * b / n, 0.5 * c / n};
            std::vector<double> far;
            for (int dz = -3; dz <= 3; ++dz)
              for (int dy = -3; dy <= 3; ++dy)
                for (int dx = -3; dx <= 3; ++dx)
                  far.push_back(norm(m, std::fabs(dx + 0.5 - q[0]) + j / 2, std::fabs(dy + 0.5 - q[1]) + j / 2,
                                     std::fabs(dz + 0.5 - q[2]) + j / 2));
            std::partial_sort(far.begin(), far.begin() + 4, far.end());
            for (int k = 0; k < 4; ++k) worst[k] = std::max(worst[k], far[k]);
          }
      for (int k = 0; k < 4; ++k)
        EXPECT_NEAR(worst[k], worleyDistanceBound(m.metric, m.p, j, k + 1), 1e-12)
            << m.name << " jitter " << j << " F" << k + 1;
    }
  EXPECT_NEAR(worleyDistanceBound(WorleyMetric::kEuclidean, 2, 1.0, 1), std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(worleyDistanceBound(WorleyMetric::kEuclidean, 2, 1.0, 3), std::sqrt(3.5), 1e-15);
  EXPECT_NEAR(worleyDistanceBound(WorleyMetric::kManhattan, 1, 1.0, 4), 3.0, 1e-15);
}

TEST(Worley, OutputsStayWithinDocumentedRange) {
  Points many = randomPoints(20000, 17, 0, 300), few = randomPoints(3000, 17, 0, 300);
  for (Points* pts : {&many, &few}) {
    const Points adv = adversarialPoints(pts->size() / 10, 18);  // near lattice vertices: F1 peaks
    for (size_t i = 0; i < adv.size(); ++i) pts->add(adv.x[i], adv.y[i], adv.z[i]);
  }
  for (const MetricCase& m : kMetrics)
    for (double jitter : kJitters)
      for (int o = 0; o <= static_cast<int>(WorleyOutput::kCellValue); ++o)
        for (bool squared : {false, true}) {
          WorleyParams w = params(m, jitter, static_cast<WorleyOutput>(o));
          w.squared = squared;
          w.weights[0] = -1, w.weights[1] = 0.5, w.weights[3] = 0.25, w.bias = 1;
          const WorleyRange r = worleyOutputRange(w);
          const auto out = (m.metric == WorleyMetric::kMinkowski ? few : many).eval(w);
          const auto [lo, hi] = std::minmax_element(out.begin(), out.end());
          ASSERT_GE(*lo, r.lo) << m.name << " " << worleyOutputName(w.output);
          ASSERT_LE(*hi, r.hi) << m.name << " " << worleyOutputName(w.output);
          if (w.output == WorleyOutput::kF1 && !squared) {  // not degenerate: a good part of the range
            EXPECT_GT(*hi, 0.4 * r.hi) << m.name << " jitter " << jitter;
          }
        }
}

TEST(Worley, FullJitterF1ExceedsTheReachOfA3x3x3Search) {
  // At a lattice vertex a 3x3x3 search only proves distances up to 1.5 - jitter/2 = 1 at full
  // jitter; F1 there goes beyond it (towards the supremum sqrt 3, when all eight surrounding
  // features sit in far corners), which is why the search must be able to widen.
  Points pts;
  for (int i = 0; i < 200000; ++i) pts.add(i % 97, (i / 97) % 89, i / (97 * 89));
  const auto out = pts.eval(params(kMetrics[0], 1.0));
  const float peak = *std::max_element(out.begin(), out.end());
  EXPECT_LE(peak, std::sqrt(3.0) * (1 + 1e-6));
  EXPECT_GT(peak, 1.05);
}

// ---- continuity, seeds, tiling, precision -------------------------------------------------------

TEST(Worley, DistancesAreOneLipschitzInTheirMetric) {
  // F_k is the k-th smallest of 1-Lipschitz functions (for a metric: p >= 1), so 1-Lipschitz.
  std::mt19937_64 rng(4);
  std::normal_distribution<double> g;
  for (const MetricCase& m : kMetrics) {
    if (m.metric == WorleyMetric::kMinkowski && m.p < 1) continue;  // not a metric below p = 1
    Points pts;
    std::vector<double> step;
    for (int walk = 0; walk < 40; ++walk) {
      double dir[3] = {g(rng), g(rng), g(rng)};
      const double len = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
      const double h = 2e-3;
      for (double& d : dir) d *= h / len;
      const double s = norm(m, dir[0], dir[1], dir[2]);
      const double start[3] = {g(rng) * 20, g(rng) * 20, g(rng) * 20};
      for (int i = 0; i < 2000; ++i) {
        pts.add(start[0] + i * dir[0], start[1] + i * dir[1], start[2] + i * dir[2]);
        step.push_back(i ? s : 0);
      }
    }
    for (double jitter : {0.5, 1.0})
      for (int k = 0; k < 4; ++k) {
        const auto out = pts.eval(params(m, jitter, kFk[k]));
        size_t moving = 0;
        for (size_t i = 1; i < out.size(); ++i) {
          if (step[i] == 0) continue;
          ASSERT_LE(std::fabs(out[i] - out[i - 1]), step[i] * (1 + 1e-6) + 2e-6) << m.name << " F" << k + 1;
          moving += out[i] != out[i - 1];
        }
        EXPECT_GT(moving, out.size() * 9 / 10);
      }
  }
}

TEST(Worley, SeedChangesOutputAndReproduces) {
  const Points pts = randomPoints(4096, 9);
  NoiseTransform a, b;
  a.seed = 1;
  b.seed = 2;
  for (WorleyOutput o : {WorleyOutput::kF1, WorleyOutput::kF2MinusF1, WorleyOutput::kCellId}) {
    const WorleyParams w = params(kMetrics[0], 1.0, o);
    const auto va = pts.eval(w, a), vb = pts.eval(w, b), va2 = pts.eval(w, a);
    EXPECT_EQ(va, va2);
    size_t differ = 0;
    for (size_t i = 0; i < va.size(); ++i) differ += va[i] != vb[i];
    EXPECT_GT(differ, va.size() * 9 / 10) << worleyOutputName(o);
  }
}

TEST(Worley, PeriodicPatternTiles) {
  WorleyParams w = params(kMetrics[0], 1.0, WorleyOutput::kF2MinusF1);
  w.period[0] = 8, w.period[1] = 3, w.period[2] = 1;
  NoiseTransform xf;
  xf.scale[0] = xf.scale[1] = xf.scale[2] = 4;  // tiles of 2 x 0.75 x 0.25 world units
  // Opposite faces of a tile, and a point and its translates by whole tiles, match exactly.
  Points face, other;
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 2000; ++i) {
    const double y = u(rng), z = u(rng);
    face.add(-1.0, y, z);
    other.add(1.0, y, z);
    face.add(u(rng), -0.5, z);
    other.add(face.x.back(), 0.25, z);
    face.add(u(rng), y, -0.75);
    other.add(face.x.back(), y, 5.25);
  }
  EXPECT_EQ(face.eval(w, xf), other.eval(w, xf));
  // Tiles far apart in both directions, and against the brute force with wrapping.
  const Points pts = randomPoints(3000, 13, 0, 1);
  Points moved;
  for (size_t i = 0; i < pts.size(); ++i) moved.add(pts.x[i] - 2.0 * 1000003, pts.y[i] + 0.75 * 4001, pts.z[i] - 0.25 * 77);
  const auto base = pts.eval(w, xf), far = moved.eval(w, xf);
  for (size_t i = 0; i < pts.size(); ++i) ASSERT_NEAR(base[i], far[i], 2e-5);
  const MetricCase m = kMetrics[0];
  for (int k = 0; k < 4; ++k) {
    WorleyParams wk = w;
    wk.output = kFk[k];
    const auto out = pts.eval(wk, xf);
    for (size_t i = 0; i < pts.size(); ++i) {
      const double pos[3] = {pts.x[i], pts.y[i], pts.z[i]};
      ASSERT_NEAR(out[i], bruteForce(wk, m, pos, xf, 3).f[k], 2e-6) << "F" << k + 1;
    }
  }
  // Not periodic on an axis without a period.
  WorleyParams open = w;
  open.period[0] = 0;
  EXPECT_NE(face.eval(open, xf), other.eval(open, xf));
}

TEST(Worley, FarFromOriginAsSharpAsNearIt) {
  // The same sampling pattern at the origin and far away: same statistics, not blocky, and equal
  // to the double reference (precision does not depend on where the cell is).
  auto sample = [](double center, double spacing) {
    Points p;
    for (int i = 0; i < 16384; ++i) p.add(center + spacing * (i % 128), 1.6 * spacing * (i / 128), 0.5 + 0.1 * (i % 7));
    return p;
  };
  const WorleyParams w = params(kMetrics[0], 1.0, WorleyOutput::kF1);
  auto stats = [](const std::vector<float>& v) {
    double s = 0, sq = 0;
    for (float x : v) s += x, sq += double(x) * x;
    const double mean = s / v.size();
    return std::pair<double, double>(mean, sq / v.size() - mean * mean);
  };
  const auto [mean0, var0] = stats(sample(0, 0.37).eval(w));  // ~3500 cells: stable statistics
  for (double center : {1e9, 1e12, -1e12, 4294967296.0 + 0.5, -2147483648.0 - 3.0}) {
    const auto [mean, var] = stats(sample(center, 0.37).eval(w));
    EXPECT_NEAR(mean, mean0, 0.02) << center;
    EXPECT_NEAR(var, var0, 0.15 * var0) << center;
    const Points p = sample(center, 0.013);  // fine sampling: sharp, not blocky
    const auto out = p.eval(w);
    size_t distinct = 0;
    double worst = 0;
    for (size_t i = 0; i < out.size(); ++i) {
      ASSERT_TRUE(std::isfinite(out[i]));
      if (i % 128 && out[i] != out[i - 1]) ++distinct;
      worst = std::max(worst, std::fabs(out[i] - evaluateWorleyReference(w, p.x[i], p.y[i], p.z[i], {})));
    }
    EXPECT_GT(distinct, out.size() * 9 / 10) << "blocky at " << center;
    EXPECT_LT(worst, 1e-5) << "imprecise at " << center;
  }
}

TEST(Worley, NaNAndInfiniteInputGiveFiniteOutput) {
  Points p;
  for (double v : {std::nan(""), HUGE_VAL, -HUGE_VAL, 1e300, -1e300}) {
    p.add(v, 0.3, 0.4);
    p.add(0.3, v, v);
  }
  for (const MetricCase& m : kMetrics)
    for (int o = 0; o <= static_cast<int>(WorleyOutput::kCellValue); ++o)
      for (float v : p.eval(params(m, 1.0, static_cast<WorleyOutput>(o))))
        EXPECT_TRUE(std::isfinite(v)) << m.name;
}

TEST(Worley, CombinationsAndSteps) {
  const Points pts = randomPoints(2048, 10);
  const MetricCase m = kMetrics[0];
  const auto f1 = pts.eval(params(m, 1.0, WorleyOutput::kF1));
  const auto f2 = pts.eval(params(m, 1.0, WorleyOutput::kF2));
  const auto diff = pts.eval(params(m, 1.0, WorleyOutput::kF2MinusF1));
  WorleyParams inv = params(m, 1.0, WorleyOutput::kCombination);
  inv.weights[0] = -1, inv.bias = 1;
  const auto one = pts.eval(inv);
  WorleyParams sq = params(m, 1.0, WorleyOutput::kF1);
  sq.squared = true;
  const auto f1sq = pts.eval(sq);
  WorleyParams hard = params(m, 1.0, WorleyOutput::kF2MinusF1);
  hard.step = true, hard.stepAt = 0.1;
  WorleyParams soft = hard;
  soft.stepWidth = 0.05;
  const auto h = pts.eval(hard), s = pts.eval(soft);
  for (size_t i = 0; i < pts.size(); ++i) {
    EXPECT_EQ(diff[i], f2[i] - f1[i]);
    EXPECT_NEAR(one[i], 1 - f1[i], 1e-6);
    EXPECT_NEAR(f1sq[i], f1[i] * f1[i], 1e-6);
    EXPECT_EQ(h[i], diff[i] >= 0.1f ? 1.0f : 0.0f);
    EXPECT_GE(s[i], 0.0f);
    EXPECT_LE(s[i], 1.0f);
    if (diff[i] < 0.075f) {
      EXPECT_EQ(s[i], 0.0f);
    }
    if (diff[i] > 0.125f) {
      EXPECT_EQ(s[i], 1.0f);
    }
  }
}

TEST(Worley, JitterZeroIsTheRegularGrid) {
  const Points pts = randomPoints(1000, 14);
  const auto out = pts.eval(params(kMetrics[0], 0.0));
  for (size_t i = 0; i < pts.size(); ++i) {
    const double dx = pts.x[i] - std::floor(pts.x[i]) - 0.5, dy = pts.y[i] - std::floor(pts.y[i]) - 0.5,
                 dz = pts.z[i] - std::floor(pts.z[i]) - 0.5;
    EXPECT_NEAR(out[i], std::sqrt(dx * dx + dy * dy + dz * dz), 1e-6);
  }
}

// ---- node kinds ---------------------------------------------------------------------------------

field::FieldNodePtr makeNode(const std::string& kind, const std::vector<std::pair<std::string, field::ParamValue>>& set,
                             uint32_t seed = 0) {
  const field::NodeKind* k = field::findKind(kind);
  EXPECT_NE(k, nullptr) << kind;
  field::ParamValues v;
  for (const auto& p : k->params) v.set(p.name, p.defaultValue);
  for (const auto& [name, value] : set) v.set(name, value);
  field::BuildContext ctx;
  ctx.recipeSeed = seed;
  return k->factory(v, ctx);
}

std::vector<double> run(const field::FieldNode& node, const field::BlockPositions& p) {
  std::vector<double> out(field::kBlockSize);
  node.evaluate(field::BlockContext(p, field::EvalSettings{}, nullptr), out.data());
  return out;
}

field::BlockPositions randomBlock(uint64_t seed) {
  field::BlockPositions p;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-3, 3);
  for (size_t i = 0; i < field::kBlockSize; ++i) p.x[i] = u(rng), p.y[i] = u(rng), p.z[i] = u(rng);
  return p;
}

TEST(Worley, NodeMatchesKernelAndSeedsDecorrelate) {
  const auto p = randomBlock(1);
  const auto node = makeNode("worley", {{"output", std::string("f2_minus_f1")}, {"seed", 3.0}}, 4);
  WorleyParams w = params(kMetrics[0], 1.0, WorleyOutput::kF2MinusF1);
  NoiseTransform xf;
  xf.scale[0] = xf.scale[1] = xf.scale[2] = 4;
  xf.seed = 7;
  std::vector<float> expect(field::kBlockSize);
  evaluateWorley(w, p.x, p.y, p.z, field::kBlockSize, xf, expect.data());
  const auto got = run(*node, p);
  for (size_t i = 0; i < field::kBlockSize; ++i) ASSERT_EQ(got[i], expect[i]);
  EXPECT_NE(run(*makeNode("worley", {}, 1), p), run(*makeNode("worley", {}, 2), p));
  EXPECT_EQ(run(*makeNode("worley", {}, 1), p), run(*makeNode("worley", {}, 1), p));
}

TEST(Worley, FractalNodeStaysWithinGainSumBound) {
  for (double gain : {0.5, 1.0}) {
    const auto node = makeNode("worley_fractal", {{"octaves", 5.0}, {"gain", gain}});
    const auto normalized = makeNode("worley_fractal", {{"octaves", 5.0}, {"gain", gain}, {"normalize", true}});
    double sum = 0, w = 1;
    for (int o = 0; o < 5; ++o, w *= gain) sum += w;
    const double bound = std::sqrt(3.0) * (1 + 1e-6);
    double peak = 0;
    for (uint64_t s = 0; s < 20; ++s) {
      const auto p = randomBlock(s);
      for (double v : run(*node, p)) {
        ASSERT_GE(v, 0.0);
        ASSERT_LE(v, bound * sum);
        peak = std::max(peak, v);
      }
      for (double v : run(*normalized, p)) ASSERT_LE(v, bound);
    }
    EXPECT_GT(peak, 0.3 * sum);
  }
}

}  // namespace
}  // namespace vdbake::noise
