// SIMD 3D simplex noise (value, and value with its analytic gradient), per Highway target.
//
// Stage 1 (double) skews u and splits the skewed coordinate (SplitSkewed). Stage 2 (float) ranks
// the three skewed fractions to pick one of the cube's six simplices without branches, forms the
// offsets from its 4 corners, hashes them like the lattice noises and sums
// (0.5 - |d|^2)^4 * (g . d) with Perlin's 12 edge gradients. Periods are not supported (see
// basisSupportsPeriod).

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "noise/simplex_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <cmath>
#include <cstdint>

#include "noise/simplex_sum-inl.h"

HWY_BEFORE_NAMESPACE();
namespace vdbake::noise {
namespace HWY_NAMESPACE {

/// The corners of the one of the cube's six simplices that holds each lane, from the lanes'
/// skewed fractions and the keys of their cells and the next cells.
HWY_INLINE void CornersOfCell(const CellKeys<3, 2>& cell, VU seed, SimplexCorners<3>& c) {
  const DF df;
  const DU du;
  const VF* fs = cell.f;
  // Axis order by skewed fraction, ties to the lower axis: "a before b" is fs[a] >= fs[b].
  const MF xy = hn::Ge(fs[0], fs[1]), xz = hn::Ge(fs[0], fs[2]), yz = hn::Ge(fs[1], fs[2]);
  // Corner 1 steps the first axis in that order; corner 2 the first two; corner 3 all three.
  const MF first[3] = {hn::And(xy, xz), hn::And(hn::Not(xy), yz),
                       hn::And(hn::Not(xz), hn::Not(yz))};
  const MF firstTwo[3] = {hn::Or(xy, xz), hn::Or(hn::Not(xy), yz),
                          hn::Or(hn::Not(xz), hn::Not(yz))};
  const VF g = hn::Set(df, static_cast<float>(kUnskew3));
  const VF g2 = hn::Set(df, static_cast<float>(2.0 * kUnskew3));
  const VF g3 = hn::Set(df, static_cast<float>(3.0 * kUnskew3));
  const VF one = hn::Set(df, 1.0f);
  const VF t = hn::Mul(hn::Add(hn::Add(fs[0], fs[1]), fs[2]), g);
  VU key[4] = {seed, seed, seed, seed};
  for (int a = 0; a < 3; ++a) {
    const VF x0 = hn::Sub(fs[a], t);  // offset from corner 0, unskewed
    c.d[0][a] = x0;
    c.d[1][a] = hn::Add(hn::Sub(x0, hn::IfThenElseZero(first[a], one)), g);
    c.d[2][a] = hn::Add(hn::Sub(x0, hn::IfThenElseZero(firstTwo[a], one)), g2);
    c.d[3][a] = hn::Add(hn::Sub(x0, one), g3);
    const VU k0 = cell.k[a][0], k1 = cell.k[a][1];
    key[0] = hn::Xor(key[0], k0);
    key[1] = hn::Xor(key[1], hn::IfThenElse(hn::RebindMask(du, first[a]), k1, k0));
    key[2] = hn::Xor(key[2], hn::IfThenElse(hn::RebindMask(du, firstTwo[a]), k1, k0));
    key[3] = hn::Xor(key[3], k1);
  }
  for (int k = 0; k < 4; ++k) c.h[k] = Mix32(key[k]);
}

HWY_INLINE void FindSimplexCorners(const LatticeBatch<3>& b, size_t i, VU seed,
                                   SimplexCorners<3>& c) {
  CornersOfCell(LoadCellKeys<3, 2>(b, nullptr, i, 0), seed, c);
}

void SimplexChunk(const double* const pos[3], size_t n, const NoiseTransform& xf, float* out) {
  LatticeBatch<3> batch;
  SplitSkewed<3>(pos, n, xf.scale, xf.offset, kSkew3, batch);
  SimplexStage<3>(batch, n, mixSeed(xf.seed), static_cast<float>(kSimplexScale), out);
}

void SimplexGradientChunk(const double* const pos[3], size_t n, const NoiseTransform& xf,
                          float* const out[4]) {
  LatticeBatch<3> batch;
  SplitSkewed<3>(pos, n, xf.scale, xf.offset, kSkew3, batch);
  SimplexGradientStage<3>(batch, n, mixSeed(xf.seed), static_cast<float>(kSimplexScale), out);
}

/// The leaf grid's skewed coordinates, per axis a, relative to the cell C_a of the leaf's first
/// point: u + skew * sum(u) - C_a = slab[a][x slab] + entry[a][(y, z) entry e], e = i & 63.
struct SkewTable {
  alignas(64) double slab[3][8];
  alignas(64) double entry[3][64];
  int32_t cell[3];  ///< C_a
};

/// Beyond this |u| the per-leaf origin is not used: there the double reference's own rounding
/// of the skewed coordinate (a few ulps of |u|, 2^-28 at 2^24) is no longer far below float
/// rounding, and the point-by-point split (the reference's operations) keeps the kernels as
/// close to it as they are today. Also keeps every cell index well inside int32.
constexpr double kGridSimplexLimit = 16777216.0;  // 2^24

/// Fills t; false when a coordinate is beyond kGridSimplexLimit (or NaN).
HWY_INLINE bool BuildSkewTable(const double* const axes[3], const NoiseTransform& xf, SkewTable& t) {
  alignas(64) double u[3][8], du[3][8], sdu[3][8];
  for (int a = 0; a < 3; ++a)
    for (int j = 0; j < 8; ++j) {
      u[a][j] = axes[a][j] * xf.scale[a] + xf.offset[a];  // as SplitSkewed (no FMA: -ffp-contract=off)
      if (!(std::fabs(u[a][j]) <= kGridSimplexLimit)) return false;
    }
  // The first point's skewed coordinate and cell; every other point's offset from it is
  // du + skew * sum(du), du exact differences of doubles below 2^24.
  const double s0 = ((u[0][0] + u[1][0]) + u[2][0]) * kSkew3;
  double r[3];
  for (int a = 0; a < 3; ++a) {
    const double xs = u[a][0] + s0;
    const double c = std::floor(xs);
    t.cell[a] = static_cast<int32_t>(c);
    r[a] = xs - c;
    for (int j = 0; j < 8; ++j) {
      du[a][j] = u[a][j] - u[a][0];
      sdu[a][j] = du[a][j] * kSkew3;
    }
  }
  for (int i = 0; i < 8; ++i) {
    t.slab[0][i] = (r[0] + du[0][i]) + sdu[0][i];
    t.slab[1][i] = t.slab[2][i] = sdu[0][i];
  }
  // entry e = 8 j + k: the y and z parts, k fastest (vectors of at most 8 doubles: one row).
  const hn::ScalableTag<double> dd;
  for (int j = 0; j < 8; ++j)
    for (int k = 0; k < 8; k += static_cast<int>(hn::Lanes(dd))) {
      const auto yz = hn::Add(hn::Set(dd, sdu[1][j]), hn::LoadU(dd, sdu[2] + k));
      hn::StoreU(yz, dd, t.entry[0] + 8 * j + k);
      hn::StoreU(hn::Add(hn::Set(dd, r[1] + du[1][j]), yz), dd, t.entry[1] + 8 * j + k);
      hn::StoreU(hn::Add(hn::Add(hn::Set(dd, r[2]), hn::LoadU(dd, du[2] + k)), yz), dd, t.entry[2] + 8 * j + k);
    }
  return true;
}

/// AxisKeys(axis, c ^ 2^31, c >> 31, no wrap, 0, 2) less the 2^31 term, with one multiply, for
/// cell indices |c| < 2^31: modulo 2^32, (c ^ 2^31) * P = c * P + 2^31 (P odd), (c + 1)'s term is
/// c * P + P, and (c >> 31) * Q = (c >> 31) & -Q (c >> 31 is 0 or -1). Same bits.
HWY_INLINE void SmallCellKeys(int axis, VI c, VU keys[2]) {
  const DU du;
  const DI di;
  const VU p = hn::Set(du, kPrimeLo[axis]);
  const VU negQ = hn::Set(du, 0u - kPrimeHi[axis]);
  const VU m = hn::Mul(hn::BitCast(du, c), p);
  const VU hi0 = hn::BitCast(du, hn::ShiftRight<31>(c));
  const VU hi1 = hn::BitCast(du, hn::ShiftRight<31>(hn::Add(c, hn::Set(di, 1))));
  keys[0] = hn::Xor(m, hn::And(hi0, negQ));
  keys[1] = hn::Xor(hn::Add(m, p), hn::And(hi1, negQ));
}

/// Simplex at the 512 points of a leaf grid with the skew done once per leaf: per voxel and
/// axis one double addition of two tabulated parts gives the skewed coordinate relative to the
/// leaf's cell, split into cell and fraction as SplitSkewed splits u + s. Both are rounded
/// doubles of the same value, so the float fraction almost always has today's bits (and the
/// same error against the double reference: tests/leaf_grid_test.cpp). The keys of a cell index
/// c are those of StoreCellIndex's halves (c ^ 2^31, c >> 31), |c| < 2^31 (SmallCellKeys).
/// False, nothing written, beyond kGridSimplexLimit.
bool SimplexGrid(const double* const axes[3], const NoiseTransform& xf, float* out) {
  SkewTable t;
  if (!BuildSkewTable(axes, xf, t)) return false;
  // Per axis the skewed coordinate's fraction and its cell relative to C_a (a small integer,
  // exact as a float) at each voxel.
  alignas(64) float frac[3][detail::kChunk];
  alignas(64) float cell[3][detail::kChunk];
  {
    const hn::ScalableTag<double> dd;
    const hn::Rebind<float, decltype(dd)> dh;
    for (int a = 0; a < 3; ++a)
      for (size_t ix = 0; ix < 8; ++ix) {
        const auto slab = hn::Set(dd, t.slab[a][ix]);
        for (size_t e = 0; e < 64; e += hn::Lanes(dd)) {
          const auto v = hn::Add(slab, hn::Load(dd, t.entry[a] + e));
          const auto f = hn::Floor(v);
          hn::Store(hn::DemoteTo(dh, hn::Sub(v, f)), dh, frac[a] + 64 * ix + e);
          hn::Store(hn::DemoteTo(dh, f), dh, cell[a] + 64 * ix + e);
        }
      }
  }
  const DF df;
  const DI di;
  // Each corner's hash input is the seed xor three axis keys: the three 2^31 terms
  // SmallCellKeys leaves out are one 2^31, xor-ed into the seed.
  const VU seed = hn::Set(DU(), mixSeed(xf.seed) ^ 0x80000000u);
  const VF k = hn::Set(df, static_cast<float>(kSimplexScale));
  for (size_t i = 0; i < detail::kChunk; i += hn::Lanes(df)) {
    CellKeys<3, 2> c3;
    for (int a = 0; a < 3; ++a) {
      c3.f[a] = hn::Load(df, frac[a] + i);
      const VI c = hn::Add(hn::ConvertTo(di, hn::Load(df, cell[a] + i)), hn::Set(di, t.cell[a]));
      SmallCellKeys(a, c, c3.k[a]);
    }
    SimplexCorners<3> c;
    CornersOfCell(c3, seed, c);
    hn::StoreU(hn::Mul(SimplexSum(c), k), df, out + i);
  }
  return true;
}

}  // namespace HWY_NAMESPACE
}  // namespace vdbake::noise
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vdbake::noise::detail {

HWY_EXPORT(SimplexChunk);
HWY_EXPORT(SimplexGradientChunk);
HWY_EXPORT(SimplexGrid);

void simplexChunk(const double* const pos[3], size_t n, const NoiseTransform& xf, float* out) {
  HWY_DYNAMIC_DISPATCH(SimplexChunk)(pos, n, xf, out);
}

void simplexGradientChunk(const double* const pos[3], size_t n, const NoiseTransform& xf,
                          float* const out[4]) {
  HWY_DYNAMIC_DISPATCH(SimplexGradientChunk)(pos, n, xf, out);
}

bool simplexGridChunk(const double* const axes[3], const NoiseTransform& xf, float* out) {
  return HWY_DYNAMIC_DISPATCH(SimplexGrid)(axes, xf, out);
}

}  // namespace vdbake::noise::detail
#endif  // HWY_ONCE
