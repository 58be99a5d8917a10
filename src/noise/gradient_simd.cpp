// SIMD analytic gradients of the 3D lattice bases (Perlin, value linear, value cubic), per
// Highway target: the value exactly as noise_simd.cpp computes it, and the derivatives of the
// same interpolant with respect to noise-space u. (Value cell's gradient is 0; simplex's lives in
// simplex_simd.cpp.)
//
// For a trilinear blend n = sum_c W_c(w(f)) v_c of corner values v_c, with weights w = fade(f):
//   dn/dx = w'(fx) * bilerp_yz(v[x=1] - v[x=0]) + sum_c W_c dv_c/dx,
// where dv_c/dx = g_c.x for Perlin (v_c = g_c . d_c) and 0 for value noise (w = f, w' = 1).

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "noise/gradient_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>

#include "noise/lattice_simd-inl.h"

HWY_BEFORE_NAMESPACE();
namespace vdbake::noise {
namespace HWY_NAMESPACE {

using Batch3 = LatticeBatch<3>;

/// value = Trilinear(c, w); d[a] = dw[a] * (blend of the differences along a over the two
/// other axes).
HWY_INLINE void TrilinearWithGradient(const VF c[8], const VF w[3], const VF dw[3], VF* value,
                                      VF d[3]) {
  *value = Trilinear(c, w);
  for (int a = 0; a < 3; ++a) {
    const int bit = 1 << a;
    const int b0 = a == 0 ? 1 : 0, b1 = a == 2 ? 1 : 2;  // the other two axes, lower first
    VF e[4];  // e[i + 2j]: difference along a at (axis b0 = i, axis b1 = j)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) {
        const int m = (i << b0) | (j << b1);
        e[i + 2 * j] = hn::Sub(c[m | bit], c[m]);
      }
    d[a] = hn::Mul(dw[a], Lerp(Lerp(e[0], e[1], w[b0]), Lerp(e[2], e[3], w[b0]), w[b1]));
  }
}

void PerlinGradientStage(const Batch3& b, const AxisWrap wrap[3], size_t n, uint32_t seed,
                         float* const out[4]) {
  const DF df;
  const VU s = hn::Set(DU(), seed);
  for (size_t i = 0; i < n; i += hn::Lanes(df)) {
    const CellKeys<3, 2> cell = LoadCellKeys<3, 2>(b, wrap, i, 0);
    VF w[3], dw[3];
    for (int a = 0; a < 3; ++a) {
      w[a] = Quintic(cell.f[a]);
      dw[a] = QuinticDerivative(cell.f[a]);
    }
    VF c[8], g[3][8];
    for (int m = 0; m < 8; ++m) {
      const VU h = CornerHash(s, cell, m);
      c[m] = GradientDot(h, CornerOffset(cell.f[0], m & 1), CornerOffset(cell.f[1], (m >> 1) & 1),
                         CornerOffset(cell.f[2], m >> 2));
      VF gm[3];
      GradientVector(h, gm);
      for (int a = 0; a < 3; ++a) g[a][m] = gm[a];
    }
    VF value, d[3];
    TrilinearWithGradient(c, w, dw, &value, d);
    hn::StoreU(value, df, out[0] + i);
    for (int a = 0; a < 3; ++a) hn::StoreU(hn::Add(d[a], Trilinear(g[a], w)), df, out[1 + a] + i);
  }
}

void ValueLinearGradientStage(const Batch3& b, const AxisWrap wrap[3], size_t n, uint32_t seed,
                              float* const out[4]) {
  const DF df;
  const VU s = hn::Set(DU(), seed);
  const VF one = hn::Set(df, 1.0f);
  const VF dw[3] = {one, one, one};
  for (size_t i = 0; i < n; i += hn::Lanes(df)) {
    const CellKeys<3, 2> cell = LoadCellKeys<3, 2>(b, wrap, i, 0);
    VF c[8];
    for (int m = 0; m < 8; ++m) c[m] = HashToValue(CornerHash(s, cell, m));
    VF value, d[3];
    TrilinearWithGradient(c, cell.f, dw, &value, d);
    hn::StoreU(value, df, out[0] + i);
    for (int a = 0; a < 3; ++a) hn::StoreU(d[a], df, out[1 + a] + i);
  }
}

/// Tricubic Catmull-Rom with the loop order of ValueCubicStage; each level also carries the
/// sums with one derivative weight in place of a weight.
void ValueCubicGradientStage(const Batch3& b, const AxisWrap wrap[3], size_t n, uint32_t seed,
                             float* const out[4]) {
  const DF df;
  const VU s = hn::Set(DU(), seed);
  for (size_t i = 0; i < n; i += hn::Lanes(df)) {
    const CellKeys<3, 4> cell = LoadCellKeys<3, 4>(b, wrap, i, -1);
    const auto& k = cell.k;
    VF w[3][4], dw[3][4];
    for (int a = 0; a < 3; ++a) {
      CatmullRom(cell.f[a], w[a]);
      CatmullRomDerivative(cell.f[a], dw[a]);
    }
    const VF zero = hn::Zero(df);
    VF vz = zero, dxz = zero, dyz = zero, dzz = zero;
    for (int cz = 0; cz < 4; ++cz) {
      VF vy = zero, dxy = zero, dyy = zero;
      for (int cy = 0; cy < 4; ++cy) {
        const VU kyz = hn::Xor(s, hn::Xor(k[1][cy], k[2][cz]));
        VF vx = zero, dxx = zero;
        for (int cx = 0; cx < 4; ++cx) {
          const VF v = HashToValue(Mix32(hn::Xor(kyz, k[0][cx])));
          vx = hn::Add(vx, hn::Mul(w[0][cx], v));
          dxx = hn::Add(dxx, hn::Mul(dw[0][cx], v));
        }
        vy = hn::Add(vy, hn::Mul(w[1][cy], vx));
        dxy = hn::Add(dxy, hn::Mul(w[1][cy], dxx));
        dyy = hn::Add(dyy, hn::Mul(dw[1][cy], vx));
      }
      vz = hn::Add(vz, hn::Mul(w[2][cz], vy));
      dxz = hn::Add(dxz, hn::Mul(w[2][cz], dxy));
      dyz = hn::Add(dyz, hn::Mul(w[2][cz], dyy));
      dzz = hn::Add(dzz, hn::Mul(dw[2][cz], vy));
    }
    hn::StoreU(vz, df, out[0] + i);
    hn::StoreU(dxz, df, out[1] + i);
    hn::StoreU(dyz, df, out[2] + i);
    hn::StoreU(dzz, df, out[3] + i);
  }
}

/// Perlin, value linear or value cubic (the others are routed elsewhere by the caller).
void LatticeGradientChunk(Basis basis, const double* const pos[3], size_t n,
                          const NoiseTransform& xf, float* const out[4]) {
  Batch3 batch;
  SplitLattice<3>(pos, n, xf.scale, xf.offset, xf.period, batch);
  const AxisWrap wrap[3] = {MakeWrap(xf.period[0]), MakeWrap(xf.period[1]), MakeWrap(xf.period[2])};
  const uint32_t seed = mixSeed(xf.seed);
  switch (basis) {
    case Basis::kPerlin: PerlinGradientStage(batch, wrap, n, seed, out); break;
    case Basis::kValueLinear: ValueLinearGradientStage(batch, wrap, n, seed, out); break;
    case Basis::kValueCubic: ValueCubicGradientStage(batch, wrap, n, seed, out); break;
    case Basis::kValueCell:
    case Basis::kSimplex: break;
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace vdbake::noise
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vdbake::noise::detail {

HWY_EXPORT(LatticeGradientChunk);

void latticeGradientChunk(Basis basis, const double* const pos[3], size_t n,
                          const NoiseTransform& xf, float* const out[4]) {
  if (basis == Basis::kValueCell) {  // piecewise constant: the value, and a zero gradient
    latticeChunk(basis, pos, n, xf, out[0]);
    for (int a = 1; a < 4; ++a) std::fill_n(out[a], n, 0.0f);
    return;
  }
  HWY_DYNAMIC_DISPATCH(LatticeGradientChunk)(basis, pos, n, xf, out);
}

}  // namespace vdbake::noise::detail
#endif  // HWY_ONCE
