// SIMD implementation of the 3D lattice bases of noise.h (value cell / linear / cubic, Perlin),
// compiled once per Highway target and dispatched at run time.
//
// Two stages per batch. Stage 1 (double lanes) maps positions into noise space and splits each
// coordinate into a lattice index (low/high 32-bit halves) and a float fraction. Stage 2 (float
// lanes, 16 wide on AVX-512) hashes the lattice corners and interpolates. Keeping the split in
// double is what makes far-from-origin textures exact; keeping the corner work in float is what
// makes it fast. All arithmetic avoids FMA contraction so every target gives the same bits up to
// the float rounding of the interpolation, which tests bound. The shared pieces (split, hashing,
// gradients, periods) live in lattice_simd-inl.h.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "noise/noise_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "noise/batch_internal.h"
#include "noise/hash.h"
#include "noise/lattice_simd-inl.h"
#include "noise/noise.h"

HWY_BEFORE_NAMESPACE();
namespace vdbake::noise {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using Batch3 = LatticeBatch<3>;

void PerlinStage(const Batch3& b, const AxisWrap wrap[3], size_t n, uint32_t seed, float* out) {
  const DF df;
  const DI di;
  const DU du;
  const VU s = hn::Set(du, seed);
  const VF one = hn::Set(df, 1.0f);
  for (size_t i = 0; i < n; i += hn::Lanes(df)) {
    VU k[3][2];
    VF f[3];
    for (int a = 0; a < 3; ++a) {
      const VI lo = hn::LoadU(di, b.lo[a] + i);
      const VI hi = hn::LoadU(di, b.hi[a] + i);
      AxisKeys(a, lo, hi, wrap[a], 0, 2, k[a]);
      f[a] = hn::LoadU(df, b.frac[a] + i);
    }
    VF c[2][2][2];
    for (int cz = 0; cz < 2; ++cz)
      for (int cy = 0; cy < 2; ++cy)
        for (int cx = 0; cx < 2; ++cx) {
          const VU h = Mix32(hn::Xor(hn::Xor(s, k[0][cx]), hn::Xor(k[1][cy], k[2][cz])));
          c[cz][cy][cx] = GradientDot(h, cx ? hn::Sub(f[0], one) : f[0],
                                      cy ? hn::Sub(f[1], one) : f[1],
                                      cz ? hn::Sub(f[2], one) : f[2]);
        }
    const VF wx = Quintic(f[0]), wy = Quintic(f[1]), wz = Quintic(f[2]);
    const VF y0 = Lerp(Lerp(c[0][0][0], c[0][0][1], wx), Lerp(c[0][1][0], c[0][1][1], wx), wy);
    const VF y1 = Lerp(Lerp(c[1][0][0], c[1][0][1], wx), Lerp(c[1][1][0], c[1][1][1], wx), wy);
    hn::StoreU(Lerp(y0, y1, wz), df, out + i);
  }
}

void ValueLinearStage(const Batch3& b, const AxisWrap wrap[3], size_t n, uint32_t seed,
                      float* out) {
  const DF df;
  const DI di;
  const DU du;
  const VU s = hn::Set(du, seed);
  for (size_t i = 0; i < n; i += hn::Lanes(df)) {
    VU k[3][2];
    VF f[3];
    for (int a = 0; a < 3; ++a) {
      const VI lo = hn::LoadU(di, b.lo[a] + i);
      const VI hi = hn::LoadU(di, b.hi[a] + i);
      AxisKeys(a, lo, hi, wrap[a], 0, 2, k[a]);
      f[a] = hn::LoadU(df, b.frac[a] + i);
    }
    VF c[2][2][2];
    for (int cz = 0; cz < 2; ++cz)
      for (int cy = 0; cy < 2; ++cy)
        for (int cx = 0; cx < 2; ++cx)
          c[cz][cy][cx] =
              HashToValue(Mix32(hn::Xor(hn::Xor(s, k[0][cx]), hn::Xor(k[1][cy], k[2][cz]))));
    const VF y0 = Lerp(Lerp(c[0][0][0], c[0][0][1], f[0]), Lerp(c[0][1][0], c[0][1][1], f[0]), f[1]);
    const VF y1 = Lerp(Lerp(c[1][0][0], c[1][0][1], f[0]), Lerp(c[1][1][0], c[1][1][1], f[0]), f[1]);
    hn::StoreU(Lerp(y0, y1, f[2]), df, out + i);
  }
}

void ValueCellStage(const Batch3& b, const AxisWrap wrap[3], size_t n, uint32_t seed, float* out) {
  const DF df;
  const DI di;
  const DU du;
  const VU s = hn::Set(du, seed);
  const VF half = hn::Set(df, 0.5f);
  for (size_t i = 0; i < n; i += hn::Lanes(df)) {
    VU h = s;
    for (int a = 0; a < 3; ++a) {
      const VI lo = hn::LoadU(di, b.lo[a] + i);
      const VI hi = hn::LoadU(di, b.hi[a] + i);
      // Nearest lattice point: the upper corner when the fraction is at least one half.
      const auto up = hn::RebindMask(di, hn::Ge(hn::LoadU(df, b.frac[a] + i), half));
      VU k[2];
      AxisKeys(a, lo, hi, wrap[a], 0, 2, k);
      h = hn::Xor(h, hn::IfThenElse(hn::RebindMask(du, up), k[1], k[0]));
    }
    hn::StoreU(HashToValue(Mix32(h)), df, out + i);
  }
}

void ValueCubicStage(const Batch3& b, const AxisWrap wrap[3], size_t n, uint32_t seed,
                     float* out) {
  const DF df;
  const DI di;
  const DU du;
  const VU s = hn::Set(du, seed);
  for (size_t i = 0; i < n; i += hn::Lanes(df)) {
    VU k[3][4];
    VF w[3][4];
    for (int a = 0; a < 3; ++a) {
      const VI lo = hn::LoadU(di, b.lo[a] + i);
      const VI hi = hn::LoadU(di, b.hi[a] + i);
      AxisKeys(a, lo, hi, wrap[a], -1, 4, k[a]);
      CatmullRom(hn::LoadU(df, b.frac[a] + i), w[a]);
    }
    VF acc_z = hn::Zero(df);
    for (int cz = 0; cz < 4; ++cz) {
      VF acc_y = hn::Zero(df);
      for (int cy = 0; cy < 4; ++cy) {
        const VU kyz = hn::Xor(s, hn::Xor(k[1][cy], k[2][cz]));
        VF acc_x = hn::Zero(df);
        for (int cx = 0; cx < 4; ++cx)
          acc_x = hn::Add(acc_x, hn::Mul(w[0][cx], HashToValue(Mix32(hn::Xor(kyz, k[0][cx])))));
        acc_y = hn::Add(acc_y, hn::Mul(w[1][cy], acc_x));
      }
      acc_z = hn::Add(acc_z, hn::Mul(w[2][cz], acc_y));
    }
    hn::StoreU(acc_z, df, out + i);
  }
}

/// One batch of at most kChunk points, n a multiple of 16.
void EvaluateChunk(Basis basis, const double* const pos[3], size_t n, const NoiseTransform& xf,
                   float* out) {
  Batch3 batch;
  SplitLattice<3>(pos, n, xf.scale, xf.offset, xf.period, batch);
  const AxisWrap wrap[3] = {MakeWrap(xf.period[0]), MakeWrap(xf.period[1]), MakeWrap(xf.period[2])};
  const uint32_t seed = mixSeed(xf.seed);
  switch (basis) {
    case Basis::kPerlin: PerlinStage(batch, wrap, n, seed, out); break;
    case Basis::kValueLinear: ValueLinearStage(batch, wrap, n, seed, out); break;
    case Basis::kValueCell: ValueCellStage(batch, wrap, n, seed, out); break;
    case Basis::kValueCubic: ValueCubicStage(batch, wrap, n, seed, out); break;
    case Basis::kSimplex: break;  // simplex_simd.cpp; noise_batch.cpp never routes it here
  }
}

const char* TargetName() { return hwy::TargetName(HWY_TARGET); }

}  // namespace HWY_NAMESPACE
}  // namespace vdbake::noise
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vdbake::noise::detail {

HWY_EXPORT(EvaluateChunk);
HWY_EXPORT(TargetName);

void latticeChunk(Basis basis, const double* const pos[3], size_t n, const NoiseTransform& xf,
                  float* out) {
  HWY_DYNAMIC_DISPATCH(EvaluateChunk)(basis, pos, n, xf, out);
}

const char* targetName() { return HWY_DYNAMIC_DISPATCH(TargetName)(); }

}  // namespace vdbake::noise::detail
#endif  // HWY_ONCE
