// Scalar side of worley.h: the exact shell search, the output bounds, and the batch entry point.
//
// The shell search runs in float for the lanes the SIMD 3x3x3 stage cannot prove exact (with the
// SIMD stage's operations in the same order, so both give the same bits), in double for the
// Minkowski metric (|d|^p leaves float range for large p) and for the reference.

#include <algorithm>
#include <cmath>
#include <limits>

#include "noise/hash.h"
#include "noise/worley.h"
#include "noise/worley_leaf.h"

namespace vdbake::noise {
namespace {

using detail::kWorleyChunk;

/// Largest shell radius the search may need: ceil(B4 + jitter/2 - 0.5) is largest for the smallest
/// Minkowski exponent at jitter 1: 9 (B4 = 3^(1/0.5) = 9). A little margin for rounding.
constexpr int kMaxRadius = 12;
static_assert(kMinMinkowskiP == 0.5, "kMaxRadius assumes B4 <= 9: update it with the exponent floor");
constexpr int kTableSize = 2 * kMaxRadius + 1;

/// A query point split into its int64 cell and the fraction inside it, both exact in double.
struct PointSplit {
  double frac[3];
  int64_t cell[3];
};

/// Same operations as the SIMD split (no FMA: the library builds with -ffp-contract=off).
void splitPoint(const double pos[3], const NoiseTransform& xf, PointSplit& s) {
  for (int a = 0; a < 3; ++a) {
    double u = pos[a] * xf.scale[a] + xf.offset[a];
    if (std::isnan(u)) u = 0.0;
    u = std::clamp(u, -kMaxLatticeCoord, kMaxLatticeCoord);
    const double f = std::floor(u);
    s.frac[a] = u - f;
    s.cell[a] = static_cast<int64_t>(f);
  }
}

inline int64_t wrapCell(int64_t c, int64_t period) {
  if (period <= 0) return c;
  const int64_t m = c % period;
  return m < 0 ? m + period : m;
}

/// Per-metric arithmetic on the "measure" the search compares: a monotone function of the
/// distance that is cheap to accumulate (squared euclidean, sum of powers for Minkowski).
/// `axis` maps a signed axis offset to its share, `combine` accumulates shares.
template <WorleyMetric M, typename T>
struct MetricOps {
  T p = 1, invP = 1;
  T axis(T o) const {
    if constexpr (M == WorleyMetric::kEuclidean) return o * o;
    else if constexpr (M == WorleyMetric::kMinkowski) return std::pow(std::fabs(o), p);
    else return std::fabs(o);
  }
  static T combine(T a, T b) {
    if constexpr (M == WorleyMetric::kChebyshev) return std::max(a, b);
    else return a + b;
  }
  T distance(T m) const {
    if constexpr (M == WorleyMetric::kEuclidean) return std::sqrt(m);
    else if constexpr (M == WorleyMetric::kMinkowski) return std::pow(m, invP);
    else return m;
  }
  T squaredDistance(T m) const {
    if constexpr (M == WorleyMetric::kEuclidean) return m;
    else {
      const T d = distance(m);
      return d * d;
    }
  }
};

/// The K smallest measures found so far, ascending, and the hash of the nearest cell.
template <typename T>
struct Nearest {
  T m[4];
  uint32_t hash = 0;
};

/// Everything about the parameters the per-point search needs, converted once per batch.
template <typename T>
struct SearchSetup {
  uint32_t seed;
  T jitter, halfJitter;
  int64_t period[3];
  SearchSetup(const WorleyParams& params, uint32_t rawSeed)
      : seed(mixSeed(rawSeed)),
        jitter(static_cast<T>(params.jitter)),
        halfJitter(static_cast<T>(params.jitter) * T(0.5)),
        period{params.period[0], params.period[1], params.period[2]} {}
};

/// Exact search for one point: shells of growing Chebyshev radius around its cell, each cell
/// skipped when the nearest point of its jitter box cannot beat the current K-th measure, stopped
/// as soon as the next shell provably cannot (worley.h derives the bound).
template <typename T, WorleyMetric M, int K>
class ShellSearch {
 public:
  ShellSearch(const MetricOps<M, T>& ops, const SearchSetup<T>& setup, const PointSplit& split)
      : mOps(ops), mSetup(setup), mSplit(split) {
    for (int a = 0; a < 3; ++a) {
      mFrac[a] = static_cast<T>(split.frac[a]);
      mOffset[a] = mOffsetStore[a] + kMaxRadius;
      mBound[a] = mBoundStore[a] + kMaxRadius;
      mKey[a] = mKeyStore[a] + kMaxRadius;
    }
  }

  void run(Nearest<T>& best) {
    mBest = &best;
    for (T& m : best.m) m = std::numeric_limits<T>::infinity();
    fillAxes(0);
    visitShell(0);
    fillAxes(1);
    visitShell(1);
    for (int r = 2; r <= kMaxRadius; ++r) {
      fillAxes(r);
      // Every cell beyond radius r - 1 is at least this far on one axis, so at least this far.
      T reach = mBound[0][r];
      for (int a = 0; a < 3; ++a) reach = std::min(reach, std::min(mBound[a][r], mBound[a][-r]));
      if (!(reach < best.m[K - 1])) return;
      visitShell(r);
    }
  }

 private:
  /// Tables for offsets +-d on every axis: offset of the cell centre from the point, the axis
  /// share of the jitter box's nearest point, and the cell's hash key (wrapped if periodic).
  void fillAxes(int d) {
    for (int a = 0; a < 3; ++a)
      for (int s : {-d, d}) {
        const T centre = (static_cast<T>(s) + T(0.5)) - mFrac[a];
        mOffset[a][s] = centre;
        mBound[a][s] = mOps.axis(std::max(T(0), std::fabs(centre) - mSetup.halfJitter));
        mKey[a][s] = axisKey(a, latticeIndexOf(wrapCell(mSplit.cell[a] + s, mSetup.period[a])));
      }
  }

  void visitShell(int r) {
    for (int dz = -r; dz <= r; ++dz) {
      const T mz = mBound[2][dz];
      if (!(mz < mBest->m[K - 1])) continue;
      for (int dy = -r; dy <= r; ++dy) {
        const T myz = MetricOps<M, T>::combine(mz, mBound[1][dy]);
        if (!(myz < mBest->m[K - 1])) continue;
        // Inside the shell's z and y faces only the two x faces belong to the shell.
        const bool face = dz == -r || dz == r || dy == -r || dy == r;
        const int stride = face || r == 0 ? 1 : 2 * r;
        for (int dx = -r; dx <= r; dx += stride) {
          if (!(MetricOps<M, T>::combine(myz, mBound[0][dx]) < mBest->m[K - 1])) continue;
          visitCell(dx, dy, dz);
        }
      }
    }
  }

  void visitCell(int dx, int dy, int dz) {
    const uint32_t h = mix32(mSetup.seed ^ mKey[0][dx] ^ mKey[1][dy] ^ mKey[2][dz]);
    const uint32_t h2 = mix32(h ^ kWorleyJitterSalt);
    const T scale = T(0x1p-21);
    const T rx = static_cast<T>(h >> 11) * scale;
    const T ry = static_cast<T>(h2 >> 11) * scale;
    const T rz = static_cast<T>(((h & 0x7ffu) << 10) | (h2 & 0x3ffu)) * scale;
    const T ox = mOffset[0][dx] + mSetup.jitter * (rx - T(0.5));
    const T oy = mOffset[1][dy] + mSetup.jitter * (ry - T(0.5));
    const T oz = mOffset[2][dz] + mSetup.jitter * (rz - T(0.5));
    // Same association as the pruning bound: combine(combine(z, y), x).
    const T m = MetricOps<M, T>::combine(MetricOps<M, T>::combine(mOps.axis(oz), mOps.axis(oy)),
                                         mOps.axis(ox));
    Nearest<T>& b = *mBest;
    b.hash = m < b.m[0] ? h : b.hash;
    T v = m;
    for (int i = 0; i < K; ++i) {  // insertion into the sorted K, branch-free
      const T lo = std::min(b.m[i], v);
      v = std::max(b.m[i], v);
      b.m[i] = lo;
    }
  }

  const MetricOps<M, T>& mOps;
  const SearchSetup<T>& mSetup;
  const PointSplit& mSplit;
  Nearest<T>* mBest = nullptr;
  T mFrac[3];
  T* mOffset[3];
  T* mBound[3];
  uint32_t* mKey[3];
  T mOffsetStore[3][kTableSize];
  T mBoundStore[3][kTableSize];
  uint32_t mKeyStore[3][kTableSize];
};

/// Distances from measures, then the requested output and the optional step. In float this is
/// operation for operation what the SIMD stage does.
template <typename T, WorleyMetric M>
T finishOutput(const WorleyParams& params, const MetricOps<M, T>& ops, const Nearest<T>& best, int k) {
  T d[4] = {0, 0, 0, 0};
  for (int i = 0; i < k; ++i) d[i] = params.squared ? ops.squaredDistance(best.m[i]) : ops.distance(best.m[i]);
  T v = 0;
  switch (params.output) {
    case WorleyOutput::kF1: v = d[0]; break;
    case WorleyOutput::kF2: v = d[1]; break;
    case WorleyOutput::kF3: v = d[2]; break;
    case WorleyOutput::kF4: v = d[3]; break;
    case WorleyOutput::kF2MinusF1: v = d[1] - d[0]; break;
    case WorleyOutput::kCombination:
      v = static_cast<T>(params.bias);
      for (int i = 0; i < k; ++i) v = v + static_cast<T>(params.weights[i]) * d[i];
      break;
    case WorleyOutput::kCellId:
      v = static_cast<T>(mix32(best.hash ^ kWorleyIdSalt) >> 8) * T(0x1p-24);
      break;
    case WorleyOutput::kCellValue: v = static_cast<T>(hashToValue(mix32(best.hash ^ kWorleyValueSalt))); break;
  }
  if (!params.step) return v;
  if (!(params.stepWidth > 0.0)) return v >= static_cast<T>(params.stepAt) ? T(1) : T(0);
  const T lo = static_cast<T>(params.stepAt - 0.5 * params.stepWidth);
  const T inv = static_cast<T>(1.0 / params.stepWidth);
  const T t = std::clamp((v - lo) * inv, T(0), T(1));
  return t * t * (T(3) - T(2) * t);
}

template <typename T, WorleyMetric M, int K>
T searchPoint(const WorleyParams& params, const SearchSetup<T>& setup, const double pos[3],
              const NoiseTransform& xf) {
  MetricOps<M, T> ops;
  ops.p = static_cast<T>(params.minkowskiP);
  ops.invP = static_cast<T>(1.0 / params.minkowskiP);
  PointSplit split;
  splitPoint(pos, xf, split);
  Nearest<T> best;
  ShellSearch<T, M, K>(ops, setup, split).run(best);
  return finishOutput(params, ops, best, K);
}

template <typename T, WorleyMetric M>
T searchPointK(const WorleyParams& params, const SearchSetup<T>& setup, const double pos[3],
               const NoiseTransform& xf, int k) {
  switch (k) {
    case 1: return searchPoint<T, M, 1>(params, setup, pos, xf);
    case 2: return searchPoint<T, M, 2>(params, setup, pos, xf);
    case 3: return searchPoint<T, M, 3>(params, setup, pos, xf);
    default: return searchPoint<T, M, 4>(params, setup, pos, xf);
  }
}

/// The exact scalar search of one point in precision T.
template <typename T>
T exactPoint(const WorleyParams& params, const SearchSetup<T>& setup, const double pos[3],
             const NoiseTransform& xf) {
  const int k = worleyNeededK(params);
  switch (params.metric) {
    case WorleyMetric::kEuclidean: return searchPointK<T, WorleyMetric::kEuclidean>(params, setup, pos, xf, k);
    case WorleyMetric::kManhattan: return searchPointK<T, WorleyMetric::kManhattan>(params, setup, pos, xf, k);
    case WorleyMetric::kChebyshev: return searchPointK<T, WorleyMetric::kChebyshev>(params, setup, pos, xf, k);
    case WorleyMetric::kMinkowski: return searchPointK<T, WorleyMetric::kMinkowski>(params, setup, pos, xf, k);
  }
  return 0;
}

}  // namespace

int worleyNeededK(const WorleyParams& params) {
  switch (params.output) {
    case WorleyOutput::kF2:
    case WorleyOutput::kF2MinusF1: return 2;
    case WorleyOutput::kF3: return 3;
    case WorleyOutput::kF4: return 4;
    case WorleyOutput::kCombination: {
      int k = 1;
      for (int i = 0; i < 4; ++i)
        if (params.weights[i] != 0.0) k = i + 1;
      return k;
    }
    default: return 1;
  }
}

double worleyDistanceBound(WorleyMetric metric, double p, double jitter, int k) {
  const double a = 0.5 * (1.0 + jitter), b = 0.5 * jitter, c = 1.0 + 0.5 * jitter;
  auto norm = [metric, p](double x, double y, double z) {
    switch (metric) {
      case WorleyMetric::kEuclidean: return std::sqrt(x * x + y * y + z * z);
      case WorleyMetric::kManhattan: return x + y + z;
      case WorleyMetric::kChebyshev: return std::max({x, y, z});
      case WorleyMetric::kMinkowski: return std::pow(std::pow(x, p) + std::pow(y, p) + std::pow(z, p), 1.0 / p);
    }
    return 0.0;
  };
  const double b1 = norm(a, a, a);
  if (k <= 1) return b1;
  if (k == 2) return std::max(b1, norm(c, b, b));
  return std::max(b1, norm(c, a, b));
}

WorleyRange worleyOutputRange(const WorleyParams& params) {
  if (params.step) return {0.0, 1.0};
  // Float rounding can put a distance an ulp above its supremum: widen by far more than that.
  constexpr double kSlack = 1.0 + 1e-6;
  double bound[4];
  for (int k = 0; k < 4; ++k) {
    const double b = worleyDistanceBound(params.metric, params.minkowskiP, params.jitter, k + 1);
    bound[k] = (params.squared ? b * b : b) * kSlack;
  }
  switch (params.output) {
    case WorleyOutput::kF1: return {0.0, bound[0]};
    case WorleyOutput::kF2:
    case WorleyOutput::kF2MinusF1: return {0.0, bound[1]};
    case WorleyOutput::kF3: return {0.0, bound[2]};
    case WorleyOutput::kF4: return {0.0, bound[3]};
    case WorleyOutput::kCellId: return {0.0, 1.0};
    case WorleyOutput::kCellValue: return {-1.0, 1.0};
    case WorleyOutput::kCombination: {
      WorleyRange r{params.bias, params.bias};
      for (int k = 0; k < 4; ++k) {
        const double w = params.weights[k] * bound[k];
        r.lo += std::min(0.0, w);
        r.hi += std::max(0.0, w);
      }
      return r;
    }
  }
  return {0.0, 1.0};
}

void evaluateWorley(const WorleyParams& params, const double* x, const double* y, const double* z,
                    size_t n, const NoiseTransform& xf, float* out) {
  if (params.metric == WorleyMetric::kMinkowski) {
    const SearchSetup<double> setup(params, xf.seed);
    for (size_t i = 0; i < n; ++i) {
      const double pos[3] = {x[i], y[i], z[i]};
      out[i] = static_cast<float>(exactPoint(params, setup, pos, xf));
    }
    return;
  }
  const SearchSetup<float> setup(params, xf.seed);
  constexpr size_t kPad = 16;  // widest float vector: every target's lanes divide it
  alignas(64) double px[kWorleyChunk], py[kWorleyChunk], pz[kWorleyChunk];
  alignas(64) float po[kWorleyChunk];
  alignas(64) uint8_t wide[kWorleyChunk];
  // Whole leaves sampled on a grid (how a bake calls) take the per-leaf plan where it is proven.
  const bool leafPath = params.output != WorleyOutput::kCellId && params.output != WorleyOutput::kCellValue;
  detail::WorleyLeafPlan plan;
  for (size_t i = 0; i < n; i += kWorleyChunk) {
    const size_t count = std::min(kWorleyChunk, n - i);
    LeafGrid grid;
    if (leafPath && count == kWorleyChunk && findLeafGrid(x + i, y + i, z + i, &grid) &&
        detail::planWorleyLeaf(params, grid, xf, &plan)) {
      detail::worleyLeafChunk(params, plan, xf.seed, out + i);
      continue;
    }
    const size_t padded = (count + kPad - 1) / kPad * kPad;
    const double* pos[3] = {x + i, y + i, z + i};
    float* dst = out + i;
    if (padded != count) {  // tail: pad to whole vectors through scratch arrays
      std::fill_n(px, padded, 0.0);
      std::fill_n(py, padded, 0.0);
      std::fill_n(pz, padded, 0.0);
      std::copy_n(x + i, count, px);
      std::copy_n(y + i, count, py);
      std::copy_n(z + i, count, pz);
      pos[0] = px;
      pos[1] = py;
      pos[2] = pz;
      dst = po;
    }
    detail::worleySimdChunk(params, pos, padded, xf, dst, wide);
    for (size_t j = 0; j < count; ++j) {
      if (!wide[j]) continue;
      const double p[3] = {pos[0][j], pos[1][j], pos[2][j]};
      dst[j] = exactPoint(params, setup, p, xf);
    }
    if (dst == po) std::copy_n(po, count, out + i);
  }
}

namespace detail {
void worleyScalar(const WorleyParams& params, const double* x, const double* y, const double* z, size_t n,
                  const NoiseTransform& xf, float* out) {
  const SearchSetup<float> fsetup(params, xf.seed);
  const SearchSetup<double> dsetup(params, xf.seed);
  for (size_t i = 0; i < n; ++i) {
    const double pos[3] = {x[i], y[i], z[i]};
    out[i] = params.metric == WorleyMetric::kMinkowski
                 ? static_cast<float>(exactPoint(params, dsetup, pos, xf))
                 : exactPoint(params, fsetup, pos, xf);
  }
}
}  // namespace detail

double evaluateWorleyReference(const WorleyParams& params, double x, double y, double z,
                               const NoiseTransform& xf) {
  const SearchSetup<double> setup(params, xf.seed);
  const double pos[3] = {x, y, z};
  return exactPoint(params, setup, pos, xf);
}

std::string_view worleyMetricName(WorleyMetric metric) {
  switch (metric) {
    case WorleyMetric::kEuclidean: return "euclidean";
    case WorleyMetric::kManhattan: return "manhattan";
    case WorleyMetric::kChebyshev: return "chebyshev";
    case WorleyMetric::kMinkowski: return "minkowski";
  }
  return "?";
}

bool parseWorleyMetric(std::string_view name, WorleyMetric* metric) {
  for (WorleyMetric m : {WorleyMetric::kEuclidean, WorleyMetric::kManhattan, WorleyMetric::kChebyshev,
                         WorleyMetric::kMinkowski}) {
    if (worleyMetricName(m) == name) {
      *metric = m;
      return true;
    }
  }
  return false;
}

std::string_view worleyOutputName(WorleyOutput output) {
  switch (output) {
    case WorleyOutput::kF1: return "f1";
    case WorleyOutput::kF2: return "f2";
    case WorleyOutput::kF3: return "f3";
    case WorleyOutput::kF4: return "f4";
    case WorleyOutput::kF2MinusF1: return "f2_minus_f1";
    case WorleyOutput::kCombination: return "combination";
    case WorleyOutput::kCellId: return "cell_id";
    case WorleyOutput::kCellValue: return "cell_value";
  }
  return "?";
}

bool parseWorleyOutput(std::string_view name, WorleyOutput* output) {
  for (int i = 0; i <= static_cast<int>(WorleyOutput::kCellValue); ++i) {
    const auto o = static_cast<WorleyOutput>(i);
    if (worleyOutputName(o) == name) {
      *output = o;
      return true;
    }
  }
  return false;
}

}  // namespace vdbake::noise
