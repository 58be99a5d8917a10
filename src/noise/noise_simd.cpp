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

#include "noise/lattice_simd-inl.h"

HWY_BEFORE_NAMESPACE();
namespace vdbake::noise {
namespace HWY_NAMESPACE {

using Batch3 = LatticeBatch<3>;

void PerlinStage(const Batch3& b, const AxisWrap wrap[3], size_t n, uint32_t seed, float* out) {
  const DF df;
  const VU s = hn::Set(DU(), seed);
  for (size_t i = 0; i < n; i += hn::Lanes(df)) {
    const CellKeys<3, 2> cell = LoadCellKeys<3, 2>(b, wrap, i, 0);
    VF c[8];
    for (int m = 0; m < 8; ++m)
      c[m] = GradientDot(CornerHash(s, cell, m), CornerOffset(cell.f[0], m & 1),
                         CornerOffset(cell.f[1], (m >> 1) & 1), CornerOffset(cell.f[2], m >> 2));
    const VF w[3] = {Quintic(cell.f[0]), Quintic(cell.f[1]), Quintic(cell.f[2])};
    hn::StoreU(Trilinear(c, w), df, out + i);
  }
}

void ValueLinearStage(const Batch3& b, const AxisWrap wrap[3], size_t n, uint32_t seed,
                      float* out) {
  const DF df;
  const VU s = hn::Set(DU(), seed);
  for (size_t i = 0; i < n; i += hn::Lanes(df)) {
    const CellKeys<3, 2> cell = LoadCellKeys<3, 2>(b, wrap, i, 0);
    VF c[8];
    for (int m = 0; m < 8; ++m) c[m] = HashToValue(CornerHash(s, cell, m));
    hn::StoreU(Trilinear(c, cell.f), df, out + i);
  }
}

void ValueCellStage(const Batch3& b, const AxisWrap wrap[3], size_t n, uint32_t seed, float* out) {
  const DF df;
  const DU du;
  const VU s = hn::Set(du, seed);
  const VF half = hn::Set(df, 0.5f);
  for (size_t i = 0; i < n; i += hn::Lanes(df)) {
    const CellKeys<3, 2> cell = LoadCellKeys<3, 2>(b, wrap, i, 0);
    VU h = s;
    for (int a = 0; a < 3; ++a) {
      // Nearest lattice point: the upper corner when the fraction is at least one half.
      const auto up = hn::RebindMask(du, hn::Ge(cell.f[a], half));
      h = hn::Xor(h, hn::IfThenElse(up, cell.k[a][1], cell.k[a][0]));
    }
    hn::StoreU(HashToValue(Mix32(h)), df, out + i);
  }
}

void ValueCubicStage(const Batch3& b, const AxisWrap wrap[3], size_t n, uint32_t seed,
                     float* out) {
  const DF df;
  const VU s = hn::Set(DU(), seed);
  for (size_t i = 0; i < n; i += hn::Lanes(df)) {
    const CellKeys<3, 4> cell = LoadCellKeys<3, 4>(b, wrap, i, -1);
    VF w[3][4];
    for (int a = 0; a < 3; ++a) CatmullRom(cell.f[a], w[a]);
    VF acc_z = hn::Zero(df);
    for (int cz = 0; cz < 4; ++cz) {
      VF acc_y = hn::Zero(df);
      for (int cy = 0; cy < 4; ++cy) {
        const VU kyz = hn::Xor(s, hn::Xor(cell.k[1][cy], cell.k[2][cz]));
        VF acc_x = hn::Zero(df);
        for (int cx = 0; cx < 4; ++cx)
          acc_x = hn::Add(acc_x, hn::Mul(w[0][cx], HashToValue(Mix32(hn::Xor(kyz, cell.k[0][cx])))));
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
