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

#include "noise/batch_internal.h"
#include "noise/hash.h"
#include "noise/lattice_simd-inl.h"
#include "noise/noise.h"
#include "noise/simplex_lattice.h"

HWY_BEFORE_NAMESPACE();
namespace vdbake::noise {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

/// The 4 corners of the simplex around each lane: offsets d[corner][axis] and hashes.
struct SimplexCorners3 {
  VF d[4][3];
  VU h[4];
};

HWY_INLINE void FindCorners(const LatticeBatch<3>& b, size_t i, VU seed, SimplexCorners3& c) {
  const DF df;
  const DI di;
  const DU du;
  VF fs[3];
  VU k0[3], k1[3];
  for (int a = 0; a < 3; ++a) {
    const VI lo = hn::LoadU(di, b.lo[a] + i);
    const VI hi = hn::LoadU(di, b.hi[a] + i);
    k0[a] = AxisKey(a, lo, hi, 0);
    k1[a] = AxisKey(a, lo, hi, 1);
    fs[a] = hn::LoadU(df, b.frac[a] + i);
  }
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
    key[0] = hn::Xor(key[0], k0[a]);
    key[1] = hn::Xor(key[1], hn::IfThenElse(hn::RebindMask(du, first[a]), k1[a], k0[a]));
    key[2] = hn::Xor(key[2], hn::IfThenElse(hn::RebindMask(du, firstTwo[a]), k1[a], k0[a]));
    key[3] = hn::Xor(key[3], k1[a]);
  }
  for (int k = 0; k < 4; ++k) c.h[k] = Mix32(key[k]);
}

/// 0.5 - |d|^2 clamped at 0: the kernel's base; zero outside the corner's radius.
HWY_INLINE VF Falloff(const VF d[3]) {
  const DF df;
  const VF r2 = hn::Add(hn::Add(hn::Mul(d[0], d[0]), hn::Mul(d[1], d[1])), hn::Mul(d[2], d[2]));
  return hn::Max(hn::Sub(hn::Set(df, static_cast<float>(kSimplexRadius2)), r2), hn::Zero(df));
}

void SimplexStage(const LatticeBatch<3>& b, size_t n, uint32_t seed, float* out) {
  const DF df;
  const DU du;
  const VU s = hn::Set(du, seed);
  const VF scale = hn::Set(df, static_cast<float>(kSimplexScale));
  for (size_t i = 0; i < n; i += hn::Lanes(df)) {
    SimplexCorners3 c;
    FindCorners(b, i, s, c);
    VF sum = hn::Zero(df);
    for (int k = 0; k < 4; ++k) {
      const VF t = Falloff(c.d[k]);
      const VF t2 = hn::Mul(t, t);
      sum = hn::Add(sum, hn::Mul(hn::Mul(t2, t2), GradientDot(c.h[k], c.d[k][0], c.d[k][1], c.d[k][2])));
    }
    hn::StoreU(hn::Mul(sum, scale), df, out + i);
  }
}

/// Value as SimplexStage, plus d/du of each corner term t^4 (g . d), t = 0.5 - |d|^2:
/// t^4 g - 8 t^3 (g . d) d (the corners are fixed inside a simplex, so dd/du = identity).
void SimplexGradientStage(const LatticeBatch<3>& b, size_t n, uint32_t seed, float* const out[4]) {
  const DF df;
  const DU du;
  const VU s = hn::Set(du, seed);
  const VF scale = hn::Set(df, static_cast<float>(kSimplexScale));
  const VF eight = hn::Set(df, 8.0f);
  for (size_t i = 0; i < n; i += hn::Lanes(df)) {
    SimplexCorners3 c;
    FindCorners(b, i, s, c);
    VF sum = hn::Zero(df);
    VF grad[3] = {sum, sum, sum};
    for (int k = 0; k < 4; ++k) {
      const VF t = Falloff(c.d[k]);
      const VF t2 = hn::Mul(t, t);
      const VF t4 = hn::Mul(t2, t2);
      const VF gd = GradientDot(c.h[k], c.d[k][0], c.d[k][1], c.d[k][2]);
      sum = hn::Add(sum, hn::Mul(t4, gd));
      VF g[3];
      GradientVector(c.h[k], g);
      const VF radial = hn::Mul(hn::Mul(eight, hn::Mul(t2, t)), gd);
      for (int a = 0; a < 3; ++a)
        grad[a] = hn::Add(grad[a], hn::Sub(hn::Mul(t4, g[a]), hn::Mul(radial, c.d[k][a])));
    }
    hn::StoreU(hn::Mul(sum, scale), df, out[0] + i);
    for (int a = 0; a < 3; ++a) hn::StoreU(hn::Mul(grad[a], scale), df, out[1 + a] + i);
  }
}

void SimplexChunk(const double* const pos[3], size_t n, const NoiseTransform& xf, float* out) {
  LatticeBatch<3> batch;
  SplitSkewed<3>(pos, n, xf.scale, xf.offset, kSkew3, batch);
  SimplexStage(batch, n, mixSeed(xf.seed), out);
}

void SimplexGradientChunk(const double* const pos[3], size_t n, const NoiseTransform& xf,
                          float* const out[4]) {
  LatticeBatch<3> batch;
  SplitSkewed<3>(pos, n, xf.scale, xf.offset, kSkew3, batch);
  SimplexGradientStage(batch, n, mixSeed(xf.seed), out);
}

}  // namespace HWY_NAMESPACE
}  // namespace vdbake::noise
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vdbake::noise::detail {

HWY_EXPORT(SimplexChunk);
HWY_EXPORT(SimplexGradientChunk);

void simplexChunk(const double* const pos[3], size_t n, const NoiseTransform& xf, float* out) {
  HWY_DYNAMIC_DISPATCH(SimplexChunk)(pos, n, xf, out);
}

void simplexGradientChunk(const double* const pos[3], size_t n, const NoiseTransform& xf,
                          float* const out[4]) {
  HWY_DYNAMIC_DISPATCH(SimplexGradientChunk)(pos, n, xf, out);
}

}  // namespace vdbake::noise::detail
#endif  // HWY_ONCE
