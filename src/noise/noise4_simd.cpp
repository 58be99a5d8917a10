// SIMD 4D noise: Perlin gradient noise over the 4D hypercube (16 corners, 32 edge gradients,
// quintic fade, optional periods) and 4D simplex noise (5 corners), per Highway target; each as
// a value and as a value with its analytic gradient.
// The fourth axis is w: time for noise evolving in place, or the second coordinate of a loop.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "noise/noise4_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "noise/simplex_sum-inl.h"

HWY_BEFORE_NAMESPACE();
namespace vdbake::noise {
namespace HWY_NAMESPACE {

using Batch4 = LatticeBatch<4>;

/// Multilinear blend of c[m] (axis a at offset (m >> a) & 1 for the `dims` axes in `axes`),
/// interpolating along axes[0] first. Destroys c.
HWY_INLINE VF Blend(VF* c, int dims, const VF* w, const int* axes) {
  for (int k = 0, stride = 1; k < dims; ++k, stride *= 2)
    for (int m = 0; m < (1 << dims); m += 2 * stride) c[m] = Lerp(c[m], c[m + stride], w[axes[k]]);
  return c[0];
}

constexpr int kAxes4[4] = {0, 1, 2, 3};

/// The 16 hypercube corner values g . d of each lane, corner m at offset bit a of m along a.
HWY_INLINE void CornerDots4(const CellKeys<4, 2>& cell, VU seed, VF c[16], VU h[16]) {
  VF d[4][2];
  for (int a = 0; a < 4; ++a) d[a][0] = cell.f[a], d[a][1] = CornerOffset(cell.f[a], 1);
  for (int m = 0; m < 16; ++m) {
    h[m] = CornerHash(seed, cell, m);
    c[m] = GradientDot4(h[m], d[0][m & 1], d[1][(m >> 1) & 1], d[2][(m >> 2) & 1], d[3][m >> 3]);
  }
}

void Perlin4Stage(const Batch4& b, const AxisWrap wrap[4], size_t n, uint32_t seed, float* out) {
  const DF df;
  const VU s = hn::Set(DU(), seed);
  for (size_t i = 0; i < n; i += hn::Lanes(df)) {
    const CellKeys<4, 2> cell = LoadCellKeys<4, 2>(b, wrap, i, 0);
    VF c[16], w[4];
    VU h[16];
    CornerDots4(cell, s, c, h);
    for (int a = 0; a < 4; ++a) w[a] = Quintic(cell.f[a]);
    hn::StoreU(Blend(c, 4, w, kAxes4), df, out + i);
  }
}

/// Value as Perlin4Stage; d/du_a = fade'(f_a) * (blend of the differences along a over the other
/// three axes) + (blend of the corner gradients' component a).
void Perlin4GradientStage(const Batch4& b, const AxisWrap wrap[4], size_t n, uint32_t seed,
                          float* const out[5]) {
  const DF df;
  const VU s = hn::Set(DU(), seed);
  for (size_t i = 0; i < n; i += hn::Lanes(df)) {
    const CellKeys<4, 2> cell = LoadCellKeys<4, 2>(b, wrap, i, 0);
    VF c[16], g[4][16], w[4], dw[4];
    VU h[16];
    CornerDots4(cell, s, c, h);
    for (int m = 0; m < 16; ++m) {
      VF gm[4];
      GradientVector4(h[m], gm);
      for (int a = 0; a < 4; ++a) g[a][m] = gm[a];
    }
    for (int a = 0; a < 4; ++a) {
      w[a] = Quintic(cell.f[a]);
      dw[a] = QuinticDerivative(cell.f[a]);
    }
    for (int a = 0; a < 4; ++a) {
      int others[3], o = 0;
      for (int q = 0; q < 4; ++q)
        if (q != a) others[o++] = q;
      VF e[8];  // e[j]: difference along a, the other axes at bits of j
      for (int j = 0; j < 8; ++j) {
        int m = 0;
        for (int q = 0; q < 3; ++q) m |= ((j >> q) & 1) << others[q];
        e[j] = hn::Sub(c[m | (1 << a)], c[m]);
      }
      const VF along = hn::Mul(dw[a], Blend(e, 3, w, others));
      hn::StoreU(hn::Add(along, Blend(g[a], 4, w, kAxes4)), df, out[1 + a] + i);
    }
    hn::StoreU(Blend(c, 4, w, kAxes4), df, out[0] + i);
  }
}

/// The 5 corners of the one of the hypercube's 24 simplices that holds each lane.
HWY_INLINE void FindSimplexCorners(const Batch4& b, size_t i, VU seed, SimplexCorners<4>& c) {
  const DF df;
  const DI di;
  const DU du;
  const VF one = hn::Set(df, 1.0f);
  const VI ione = hn::Set(di, 1);
  const CellKeys<4, 2> cell = LoadCellKeys<4, 2>(b, nullptr, i, 0);
  const VF* fs = cell.f;
  // rank[a] = how many axes come after a in the order of skewed fractions (ties: lower axis
  // first). Corner k (1..3) steps the axes with rank >= 4 - k; corner 4 steps all.
  VI rank[4] = {hn::Zero(di), hn::Zero(di), hn::Zero(di), hn::Zero(di)};
  for (int a = 0; a < 4; ++a)
    for (int q = a + 1; q < 4; ++q) {
      const auto before = hn::RebindMask(di, hn::Ge(fs[a], fs[q]));
      rank[a] = hn::Add(rank[a], hn::IfThenElseZero(before, ione));
      rank[q] = hn::Add(rank[q], hn::IfThenZeroElse(before, ione));
    }
  const VF t0 = hn::Mul(hn::Add(hn::Add(hn::Add(fs[0], fs[1]), fs[2]), fs[3]),
                        hn::Set(df, static_cast<float>(kUnskew4)));
  VU key[5] = {seed, seed, seed, seed, seed};
  for (int a = 0; a < 4; ++a) {
    const VF x0 = hn::Sub(fs[a], t0);
    c.d[0][a] = x0;
    key[0] = hn::Xor(key[0], cell.k[a][0]);
    for (int k = 1; k <= 4; ++k) {
      const auto step = hn::Gt(rank[a], hn::Set(di, 3 - k));  // rank >= 4 - k (no int Ge on x86)
      const VF g = hn::Set(df, static_cast<float>(k * kUnskew4));
      c.d[k][a] = hn::Add(hn::Sub(x0, hn::IfThenElseZero(hn::RebindMask(df, step), one)), g);
      key[k] = hn::Xor(key[k], hn::IfThenElse(hn::RebindMask(du, step), cell.k[a][1], cell.k[a][0]));
    }
  }
  for (int k = 0; k < 5; ++k) c.h[k] = Mix32(key[k]);
}

/// Value (gradient == false: out[0] only) or value and gradient (out[0..4]) of one chunk.
void Noise4Chunk(Basis4 basis, bool gradient, const double* const pos[4], size_t n,
                 const NoiseTransform4& xf, float* const out[5]) {
  Batch4 batch;
  const uint32_t seed = mixSeed(xf.seed);
  switch (basis) {
    case Basis4::kPerlin: {
      SplitLattice<4>(pos, n, xf.scale, xf.offset, xf.period, batch);
      const AxisWrap wrap[4] = {MakeWrap(xf.period[0]), MakeWrap(xf.period[1]),
                                MakeWrap(xf.period[2]), MakeWrap(xf.period[3])};
      if (gradient)
        Perlin4GradientStage(batch, wrap, n, seed, out);
      else
        Perlin4Stage(batch, wrap, n, seed, out[0]);
      break;
    }
    case Basis4::kSimplex:
      SplitSkewed<4>(pos, n, xf.scale, xf.offset, kSkew4, batch);
      if (gradient)
        SimplexGradientStage<4>(batch, n, seed, static_cast<float>(kSimplex4Scale), out);
      else
        SimplexStage<4>(batch, n, seed, static_cast<float>(kSimplex4Scale), out[0]);
      break;
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace vdbake::noise
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vdbake::noise::detail {

HWY_EXPORT(Noise4Chunk);

void noise4Chunk(Basis4 basis, const double* const pos[4], size_t n, const NoiseTransform4& xf,
                 float* out) {
  float* const outs[5] = {out, nullptr, nullptr, nullptr, nullptr};
  HWY_DYNAMIC_DISPATCH(Noise4Chunk)(basis, false, pos, n, xf, outs);
}

void noise4GradientChunk(Basis4 basis, const double* const pos[4], size_t n,
                         const NoiseTransform4& xf, float* const out[5]) {
  HWY_DYNAMIC_DISPATCH(Noise4Chunk)(basis, true, pos, n, xf, out);
}

}  // namespace vdbake::noise::detail
#endif  // HWY_ONCE
