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

#include "noise/simplex_sum-inl.h"

HWY_BEFORE_NAMESPACE();
namespace vdbake::noise {
namespace HWY_NAMESPACE {

/// The corners of the one of the cube's six simplices that holds each lane.
HWY_INLINE void FindSimplexCorners(const LatticeBatch<3>& b, size_t i, VU seed,
                                   SimplexCorners<3>& c) {
  const DF df;
  const DU du;
  const CellKeys<3, 2> cell = LoadCellKeys<3, 2>(b, nullptr, i, 0);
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
