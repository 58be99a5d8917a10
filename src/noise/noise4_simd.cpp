// SIMD 4D noise: Perlin gradient noise over the 4D hypercube (16 corners, 32 edge gradients,
// quintic fade, optional periods) and 4D simplex noise (5 corners), per Highway target; each as
// a value and as a value with its analytic gradient.
// The fourth axis is w: time for noise evolving in place, or the second coordinate of a loop.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "noise/noise4_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "noise/batch_internal.h"
#include "noise/hash.h"
#include "noise/lattice_simd-inl.h"
#include "noise/noise.h"
#include "noise/simplex_lattice.h"

HWY_BEFORE_NAMESPACE();
namespace vdbake::noise {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using Batch4 = LatticeBatch<4>;

/// The gradient GradientDot4() uses, as a vector (gradientVector4() in hash.h).
HWY_INLINE void GradientVector4(VU h, VF g[4]) {
  const DF df;
  const DI di;
  const DU du;
  const VI zero = hn::BitCast(di, hn::ShiftRight<30>(h));
  const VU top = hn::Set(du, 0x80000000u);
  const VF one = hn::Set(df, 1.0f);
  const VU sign[4] = {hn::ShiftLeft<5>(h), hn::ShiftLeft<4>(h), hn::ShiftLeft<3>(h),
                      hn::ShiftLeft<2>(h)};
  for (int a = 0; a < 4; ++a)
    g[a] = hn::IfThenZeroElse(hn::RebindMask(df, hn::Eq(zero, hn::Set(di, a))),
                              FlipSign(one, hn::And(sign[a], top)));
}

/// Multilinear blend of c[m] (axis a at offset (m >> a) & 1 for the `dims` axes in `axes`),
/// interpolating along axes[0] first. Destroys c.
HWY_INLINE VF Blend(VF* c, int dims, const VF* w, const int* axes) {
  for (int k = 0, stride = 1; k < dims; ++k, stride *= 2)
    for (int m = 0; m < (1 << dims); m += 2 * stride) c[m] = Lerp(c[m], c[m + stride], w[axes[k]]);
  return c[0];
}

/// The 16 hypercube corners around each lane: offsets f[a][0/1] and corner hashes h[m].
struct PerlinCorners4 {
  VF f[4][2];
  VU h[16];
};

HWY_INLINE void FindCorners(const Batch4& b, const AxisWrap wrap[4], size_t i, VU seed,
                            PerlinCorners4& c) {
  const DF df;
  const DI di;
  VU k[4][2];
  for (int a = 0; a < 4; ++a) {
    AxisKeys(a, hn::LoadU(di, b.lo[a] + i), hn::LoadU(di, b.hi[a] + i), wrap[a], 0, 2, k[a]);
    c.f[a][0] = hn::LoadU(df, b.frac[a] + i);
    c.f[a][1] = hn::Sub(c.f[a][0], hn::Set(df, 1.0f));
  }
  for (int m = 0; m < 16; ++m)
    c.h[m] = Mix32(hn::Xor(hn::Xor(hn::Xor(seed, k[0][m & 1]), hn::Xor(k[1][(m >> 1) & 1], k[2][(m >> 2) & 1])),
                           k[3][m >> 3]));
}

constexpr int kAxes4[4] = {0, 1, 2, 3};

void Perlin4Stage(const Batch4& b, const AxisWrap wrap[4], size_t n, uint32_t seed, float* out) {
  const DF df;
  const DU du;
  const VU s = hn::Set(du, seed);
  for (size_t i = 0; i < n; i += hn::Lanes(df)) {
    PerlinCorners4 pc;
    FindCorners(b, wrap, i, s, pc);
    VF c[16], w[4];
    for (int m = 0; m < 16; ++m)
      c[m] = GradientDot4(pc.h[m], pc.f[0][m & 1], pc.f[1][(m >> 1) & 1], pc.f[2][(m >> 2) & 1],
                          pc.f[3][m >> 3]);
    for (int a = 0; a < 4; ++a) w[a] = Quintic(pc.f[a][0]);
    hn::StoreU(Blend(c, 4, w, kAxes4), df, out + i);
  }
}

/// Value as Perlin4Stage; d/du_a = fade'(f_a) * (blend of the differences along a over the other
/// three axes) + (blend of the corner gradients' component a).
void Perlin4GradientStage(const Batch4& b, const AxisWrap wrap[4], size_t n, uint32_t seed,
                          float* const out[5]) {
  const DF df;
  const DU du;
  const VU s = hn::Set(du, seed);
  for (size_t i = 0; i < n; i += hn::Lanes(df)) {
    PerlinCorners4 pc;
    FindCorners(b, wrap, i, s, pc);
    VF c[16], g[4][16], w[4], dw[4];
    for (int m = 0; m < 16; ++m) {
      c[m] = GradientDot4(pc.h[m], pc.f[0][m & 1], pc.f[1][(m >> 1) & 1], pc.f[2][(m >> 2) & 1],
                          pc.f[3][m >> 3]);
      VF gm[4];
      GradientVector4(pc.h[m], gm);
      for (int a = 0; a < 4; ++a) g[a][m] = gm[a];
    }
    for (int a = 0; a < 4; ++a) {
      w[a] = Quintic(pc.f[a][0]);
      dw[a] = QuinticDerivative(pc.f[a][0]);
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

/// The 5 corners of the 4D simplex around each lane: offsets d[corner][axis] and hashes.
struct SimplexCorners4 {
  VF d[5][4];
  VU h[5];
};

HWY_INLINE void FindSimplexCorners(const Batch4& b, size_t i, VU seed, SimplexCorners4& c) {
  const DF df;
  const DI di;
  const DU du;
  const VF one = hn::Set(df, 1.0f);
  const VI ione = hn::Set(di, 1);
  VF fs[4];
  VU k0[4], k1[4];
  for (int a = 0; a < 4; ++a) {
    const VI lo = hn::LoadU(di, b.lo[a] + i);
    const VI hi = hn::LoadU(di, b.hi[a] + i);
    k0[a] = AxisKey(a, lo, hi, 0);
    k1[a] = AxisKey(a, lo, hi, 1);
    fs[a] = hn::LoadU(df, b.frac[a] + i);
  }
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
    key[0] = hn::Xor(key[0], k0[a]);
    for (int k = 1; k <= 4; ++k) {
      const auto step = hn::Gt(rank[a], hn::Set(di, 3 - k));  // rank >= 4 - k (no int Ge on x86)
      const VF g = hn::Set(df, static_cast<float>(k * kUnskew4));
      c.d[k][a] = hn::Add(hn::Sub(x0, hn::IfThenElseZero(hn::RebindMask(df, step), one)), g);
      key[k] = hn::Xor(key[k], hn::IfThenElse(hn::RebindMask(du, step), k1[a], k0[a]));
    }
  }
  for (int k = 0; k < 5; ++k) c.h[k] = Mix32(key[k]);
}

/// 0.5 - |d|^2 clamped at 0.
HWY_INLINE VF Falloff4(const VF d[4]) {
  const DF df;
  const VF len2 = hn::Add(hn::Add(hn::Add(hn::Mul(d[0], d[0]), hn::Mul(d[1], d[1])), hn::Mul(d[2], d[2])),
                          hn::Mul(d[3], d[3]));
  return hn::Max(hn::Sub(hn::Set(df, static_cast<float>(kSimplexRadius2)), len2), hn::Zero(df));
}

void Simplex4Stage(const Batch4& b, size_t n, uint32_t seed, float* out) {
  const DF df;
  const DU du;
  const VU s = hn::Set(du, seed);
  const VF scale = hn::Set(df, static_cast<float>(kSimplex4Scale));
  for (size_t i = 0; i < n; i += hn::Lanes(df)) {
    SimplexCorners4 c;
    FindSimplexCorners(b, i, s, c);
    VF sum = hn::Zero(df);
    for (int k = 0; k < 5; ++k) {
      const VF t = Falloff4(c.d[k]);
      const VF t2 = hn::Mul(t, t);
      sum = hn::Add(sum, hn::Mul(hn::Mul(t2, t2),
                                 GradientDot4(c.h[k], c.d[k][0], c.d[k][1], c.d[k][2], c.d[k][3])));
    }
    hn::StoreU(hn::Mul(sum, scale), df, out + i);
  }
}

/// Value as Simplex4Stage; per corner d/du of t^4 (g . d) is t^4 g - 8 t^3 (g . d) d.
void Simplex4GradientStage(const Batch4& b, size_t n, uint32_t seed, float* const out[5]) {
  const DF df;
  const DU du;
  const VU s = hn::Set(du, seed);
  const VF scale = hn::Set(df, static_cast<float>(kSimplex4Scale));
  const VF eight = hn::Set(df, 8.0f);
  for (size_t i = 0; i < n; i += hn::Lanes(df)) {
    SimplexCorners4 c;
    FindSimplexCorners(b, i, s, c);
    VF sum = hn::Zero(df);
    VF grad[4] = {sum, sum, sum, sum};
    for (int k = 0; k < 5; ++k) {
      const VF t = Falloff4(c.d[k]);
      const VF t2 = hn::Mul(t, t);
      const VF t4 = hn::Mul(t2, t2);
      const VF gd = GradientDot4(c.h[k], c.d[k][0], c.d[k][1], c.d[k][2], c.d[k][3]);
      sum = hn::Add(sum, hn::Mul(t4, gd));
      VF g[4];
      GradientVector4(c.h[k], g);
      const VF radial = hn::Mul(hn::Mul(eight, hn::Mul(t2, t)), gd);
      for (int a = 0; a < 4; ++a)
        grad[a] = hn::Add(grad[a], hn::Sub(hn::Mul(t4, g[a]), hn::Mul(radial, c.d[k][a])));
    }
    hn::StoreU(hn::Mul(sum, scale), df, out[0] + i);
    for (int a = 0; a < 4; ++a) hn::StoreU(hn::Mul(grad[a], scale), df, out[1 + a] + i);
  }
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
        Simplex4GradientStage(batch, n, seed, out);
      else
        Simplex4Stage(batch, n, seed, out[0]);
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
