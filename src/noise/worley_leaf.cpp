// The per-leaf plan of Worley noise (worley_leaf.h): the leaf's cells and fractions per axis, the
// feature points of the cells around it, their exact measure bounds over the leaf, and the axis
// shares of the ones that can be a voxel's K nearest. Scalar float, the operations of
// worley_simd.cpp's per-voxel search (the library builds with -ffp-contract=off).

#include "noise/worley_leaf.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "noise/hash.h"

namespace vdbake::noise::detail {
namespace {

/// Widest ring of cells searched around the leaf's own cells.
constexpr int64_t kMaxRing = 2;
/// Cells per axis in the widest search: the leaf's cells and a ring on each side.
constexpr int kMaxSpan = static_cast<int>(kMaxLeafCells + 2 * kMaxRing);
constexpr int kMaxFeatures = kMaxSpan * kMaxSpan * kMaxSpan;

/// The cell's index modulo the period (0: not periodic), as worley.cpp hashes it.
int64_t wrapCell(int64_t c, int64_t period) {
  if (period <= 0) return c;
  const int64_t m = c % period;
  return m < 0 ? m + period : m;
}

template <WorleyMetric M>
float axisShare(float o) {
  if constexpr (M == WorleyMetric::kEuclidean) return o * o;
  else return std::fabs(o);
}

template <WorleyMetric M>
float combine(float a, float b) {
  if constexpr (M == WorleyMetric::kChebyshev) return std::max(a, b);
  else return a + b;
}

/// One axis of the leaf: each index's cell and float fraction, split as worley_simd.cpp's
/// SplitStage does, and the indices of the smallest and largest coordinate.
struct AxisSplit {
  int64_t cell[8];
  float frac[8];
  int lowest = 0, highest = 0;
  int64_t lo() const { return cell[lowest]; }
  int64_t hi() const { return cell[highest]; }
};

/// False when a coordinate is NaN (mapped to 0 by the kernels: the monotone order below breaks)
/// or the leaf touches more than kMaxLeafCells cells.
bool splitAxis(const double* v, double scale, double offset, AxisSplit& s) {
  double u[8];
  for (int i = 0; i < 8; ++i) {
    u[i] = v[i] * scale + offset;
    if (std::isnan(u[i])) return false;
    u[i] = std::clamp(u[i], -kMaxLatticeCoord, kMaxLatticeCoord);
    const double f = std::floor(u[i]);
    s.frac[i] = static_cast<float>(u[i] - f);
    s.cell[i] = static_cast<int64_t>(f);
    if (u[i] < u[s.lowest]) s.lowest = i;
    if (u[i] > u[s.highest]) s.highest = i;
  }
  return s.hi() - s.lo() < kMaxLeafCells;
}

/// The centres' offsets of the cells first .. first + span - 1 from each voxel index along one
/// axis: (d + 0.5) - f, d the cell minus the voxel's, as the per-voxel search computes them.
/// A feature's offset adds its jitter term. As a function of the voxel's coordinate the offset
/// is non-increasing (within a cell f grows; at a cell border d drops by one while f restarts
/// from 0, having reached at most 1), so its extremes over the leaf are at the lowest and the
/// highest coordinate.
struct AxisCentres {
  float c[kMaxSpan][8];
};

void axisCentres(const AxisSplit& s, int64_t first, int span, AxisCentres& out) {
  for (int c = 0; c < span; ++c)
    for (int i = 0; i < 8; ++i) out.c[c][i] = (static_cast<float>(first + c - s.cell[i]) + 0.5f) - s.frac[i];
}

struct ShareRange {
  float lo, hi;
};

/// Exact maximum and a lower bound (exact unless the offset changes sign inside the leaf, then 0)
/// of a feature's axis share over the leaf's 8 indices; `centre` its cell's row of AxisCentres.
template <WorleyMetric M>
ShareRange shareRange(const AxisSplit& s, const float* centre, float jitterTerm) {
  const float first = centre[s.lowest] + jitterTerm;  // the largest offset
  const float last = centre[s.highest] + jitterTerm;  // the smallest
  const float a = axisShare<M>(first), b = axisShare<M>(last);
  const bool oneSign = last >= 0.0f || first <= 0.0f;
  return {oneSign ? std::min(a, b) : 0.0f, std::max(a, b)};
}

template <WorleyMetric M, int K>
bool plan(const WorleyParams& params, const AxisSplit (&axes)[3], uint32_t seed, WorleyLeafPlan* out) {
  const float jitter = static_cast<float>(params.jitter);
  const float halfJitter = jitter * 0.5f;
  const float scale = 0x1p-21f;
  for (int64_t ring = 1; ring <= kMaxRing; ++ring) {
    // Nearest any feature beyond the ring can be (worley.h's reach, per voxel index, taken at
    // offset ring + 1 on each side: farther cells are farther still).
    float reach = std::numeric_limits<float>::infinity();
    for (int a = 0; a < 3; ++a)
      for (int i = 0; i < 8; ++i)
        for (float side : {-1.0f, 1.0f}) {
          const float centre = (side * static_cast<float>(ring + 1) + 0.5f) - axes[a].frac[i];
          reach = std::min(reach, axisShare<M>(std::max(0.0f, std::fabs(centre) - halfJitter)));
        }
    int span[3];
    uint32_t key[3][kMaxSpan];
    AxisCentres centres[3];
    for (int a = 0; a < 3; ++a) {
      const int64_t first = axes[a].lo() - ring;
      span[a] = static_cast<int>(axes[a].hi() + ring - first + 1);
      for (int c = 0; c < span[a]; ++c)
        key[a][c] = axisKey(a, latticeIndexOf(wrapCell(first + c, params.period[a])));
      axisCentres(axes[a], first, span[a], centres[a]);
    }
    // Every feature's jitter terms and measure bounds; the K smallest upper bounds.
    float term[kMaxFeatures][3];
    float lower[kMaxFeatures];
    int cellOf[kMaxFeatures][3];  // index into span
    float kth[K];
    std::fill(kth, kth + K, std::numeric_limits<float>::infinity());
    int n = 0;
    for (int cz = 0; cz < span[2]; ++cz)
      for (int cy = 0; cy < span[1]; ++cy)
        for (int cx = 0; cx < span[0]; ++cx, ++n) {
          const uint32_t h = mix32(seed ^ key[0][cx] ^ key[1][cy] ^ key[2][cz]);
          const uint32_t h2 = mix32(h ^ kWorleyJitterSalt);
          const float r[3] = {static_cast<float>(h >> 11) * scale, static_cast<float>(h2 >> 11) * scale,
                              static_cast<float>(((h & 0x7ffu) << 10) | (h2 & 0x3ffu)) * scale};
          const int cell[3] = {cx, cy, cz};
          ShareRange range[3];
          for (int a = 0; a < 3; ++a) {
            term[n][a] = jitter * (r[a] - 0.5f);
            cellOf[n][a] = cell[a];
            range[a] = shareRange<M>(axes[a], centres[a].c[cell[a]], term[n][a]);
          }
          lower[n] = combine<M>(combine<M>(range[2].lo, range[1].lo), range[0].lo);
          float v = combine<M>(combine<M>(range[2].hi, range[1].hi), range[0].hi);
          for (int k = 0; k < K; ++k) {
            const float lo = std::min(kth[k], v);
            v = std::max(kth[k], v);
            kth[k] = lo;
          }
        }
    const float bound = kth[K - 1];
    if (!(reach >= bound)) continue;  // a feature beyond the ring might be nearer: widen
    int count = 0;
    for (int f = 0; f < n; ++f) {
      if (!(lower[f] <= bound)) continue;
      if (count == kMaxCandidates) return false;
      float share[3][8];
      for (int a = 0; a < 3; ++a)
        for (int i = 0; i < 8; ++i) share[a][i] = axisShare<M>(centres[a].c[cellOf[f][a]][i] + term[f][a]);
      for (int j = 0; j < 8; ++j)
        for (int k = 0; k < 8; ++k) out->zy[count][j * 8 + k] = combine<M>(share[2][k], share[1][j]);
      std::copy_n(share[0], 8, out->x[count]);
      ++count;
    }
    out->count = count;
    return true;
  }
  return false;
}

template <WorleyMetric M>
bool planK(const WorleyParams& params, const AxisSplit (&axes)[3], uint32_t seed, WorleyLeafPlan* out) {
  switch (worleyNeededK(params)) {
    case 1: return plan<M, 1>(params, axes, seed, out);
    case 2: return plan<M, 2>(params, axes, seed, out);
    case 3: return plan<M, 3>(params, axes, seed, out);
    default: return plan<M, 4>(params, axes, seed, out);
  }
}

}  // namespace

bool planWorleyLeaf(const WorleyParams& params, const LeafGrid& grid, const NoiseTransform& xf,
                    WorleyLeafPlan* plan) {
  if (params.metric == WorleyMetric::kMinkowski || params.output == WorleyOutput::kCellId ||
      params.output == WorleyOutput::kCellValue)
    return false;
  AxisSplit axes[3];
  for (int a = 0; a < 3; ++a)
    if (!splitAxis(grid.axis[a], xf.scale[a], xf.offset[a], axes[a])) return false;
  const uint32_t seed = mixSeed(xf.seed);
  switch (params.metric) {
    case WorleyMetric::kManhattan: return planK<WorleyMetric::kManhattan>(params, axes, seed, plan);
    case WorleyMetric::kChebyshev: return planK<WorleyMetric::kChebyshev>(params, axes, seed, plan);
    default: return planK<WorleyMetric::kEuclidean>(params, axes, seed, plan);
  }
}

}  // namespace vdbake::noise::detail
