// Highway building blocks of simplex noise in 3D and 4D (simplex_simd.cpp, noise4_simd.cpp):
// the sum over a simplex's D + 1 corners of t^4 (g . d), t = 0.5 - |d|^2 clamped at 0, and its
// analytic gradient. Each dimension finds its own corners (FindSimplexCorners, overloaded on the
// batch); the sums are one template so the two cannot drift apart.
//
// Per-target header, like lattice_simd-inl.h (Highway's toggle guard).

#if defined(VDBAKE_NOISE_SIMPLEX_SUM_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef VDBAKE_NOISE_SIMPLEX_SUM_INL_H_
#undef VDBAKE_NOISE_SIMPLEX_SUM_INL_H_
#else
#define VDBAKE_NOISE_SIMPLEX_SUM_INL_H_
#endif

#include <hwy/highway.h>

#include "noise/lattice_simd-inl.h"
#include "noise/simplex_lattice.h"

HWY_BEFORE_NAMESPACE();
namespace vdbake::noise {
namespace HWY_NAMESPACE {

/// The D + 1 corners of the simplex around each lane: offsets d[corner][axis] and hashes.
template <int D>
struct SimplexCorners {
  VF d[D + 1][D];
  VU h[D + 1];
};

/// 0.5 - |d|^2 clamped at 0: the kernel's base; zero outside the corner's radius.
template <int D>
HWY_INLINE VF Falloff(const VF (&d)[D]) {
  const DF df;
  VF r2 = hn::Mul(d[0], d[0]);
  for (int a = 1; a < D; ++a) r2 = hn::Add(r2, hn::Mul(d[a], d[a]));
  return hn::Max(hn::Sub(hn::Set(df, static_cast<float>(kSimplexRadius2)), r2), hn::Zero(df));
}

HWY_INLINE VF CornerDot(VU h, const VF (&d)[3]) { return GradientDot(h, d[0], d[1], d[2]); }
HWY_INLINE VF CornerDot(VU h, const VF (&d)[4]) { return GradientDot4(h, d[0], d[1], d[2], d[3]); }
HWY_INLINE void CornerGradient(VU h, VF (&g)[3]) { GradientVector(h, g); }
HWY_INLINE void CornerGradient(VU h, VF (&g)[4]) { GradientVector4(h, g); }

/// The sum over the corners of t^4 (g . d), unscaled.
template <int D>
HWY_INLINE VF SimplexSum(const SimplexCorners<D>& c) {
  VF sum = hn::Zero(DF());
  for (int j = 0; j <= D; ++j) {
    const VF t = Falloff(c.d[j]);
    const VF t2 = hn::Mul(t, t);
    sum = hn::Add(sum, hn::Mul(hn::Mul(t2, t2), CornerDot(c.h[j], c.d[j])));
  }
  return sum;
}

/// scale * sum over the corners of t^4 (g . d).
template <int D>
void SimplexStage(const LatticeBatch<D>& b, size_t n, uint32_t seed, float scale, float* out) {
  const DF df;
  const VU s = hn::Set(DU(), seed);
  const VF k = hn::Set(df, scale);
  for (size_t i = 0; i < n; i += hn::Lanes(df)) {
    SimplexCorners<D> c;
    FindSimplexCorners(b, i, s, c);
    hn::StoreU(hn::Mul(SimplexSum(c), k), df, out + i);
  }
}

/// Value as SimplexStage (out[0]), and d/du (out[1..D]) of each corner term t^4 (g . d):
/// t^4 g - 8 t^3 (g . d) d (the corners are fixed inside a simplex, so dd/du = identity).
template <int D>
void SimplexGradientStage(const LatticeBatch<D>& b, size_t n, uint32_t seed, float scale,
                          float* const out[D + 1]) {
  const DF df;
  const VU s = hn::Set(DU(), seed);
  const VF k = hn::Set(df, scale);
  const VF eight = hn::Set(df, 8.0f);
  for (size_t i = 0; i < n; i += hn::Lanes(df)) {
    SimplexCorners<D> c;
    FindSimplexCorners(b, i, s, c);
    VF sum = hn::Zero(df);
    VF grad[D];
    for (int a = 0; a < D; ++a) grad[a] = sum;
    for (int j = 0; j <= D; ++j) {
      const VF t = Falloff(c.d[j]);
      const VF t2 = hn::Mul(t, t);
      const VF t4 = hn::Mul(t2, t2);
      const VF gd = CornerDot(c.h[j], c.d[j]);
      sum = hn::Add(sum, hn::Mul(t4, gd));
      VF g[D];
      CornerGradient(c.h[j], g);
      const VF radial = hn::Mul(hn::Mul(eight, hn::Mul(t2, t)), gd);
      for (int a = 0; a < D; ++a)
        grad[a] = hn::Add(grad[a], hn::Sub(hn::Mul(t4, g[a]), hn::Mul(radial, c.d[j][a])));
    }
    hn::StoreU(hn::Mul(sum, k), df, out[0] + i);
    for (int a = 0; a < D; ++a) hn::StoreU(hn::Mul(grad[a], k), df, out[1 + a] + i);
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace vdbake::noise
HWY_AFTER_NAMESPACE();

#endif  // VDBAKE_NOISE_SIMPLEX_SUM_INL_H_
