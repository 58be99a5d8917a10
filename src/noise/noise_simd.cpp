// SIMD implementation of noise.h, compiled once per Highway target and dispatched at run time.
//
// Two stages per batch. Stage 1 (double lanes) maps positions into noise space and splits each
// coordinate into a lattice index (low/high 32-bit halves) and a float fraction. Stage 2 (float
// lanes, 16 wide on AVX-512) hashes the lattice corners and interpolates. Keeping the split in
// double is what makes far-from-origin textures exact; keeping the corner work in float is what
// makes it fast. All arithmetic avoids FMA contraction so every target gives the same bits up to
// the float rounding of the interpolation, which tests bound.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "noise/noise_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>
#include <cstring>

#include "noise/hash.h"
#include "noise/noise.h"

HWY_BEFORE_NAMESPACE();
namespace vdbake::noise {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

constexpr size_t kChunk = 512;

/// Per-batch lattice split of the three axes.
struct LatticeBatch {
  alignas(64) float frac[3][kChunk];
  alignas(64) int32_t lo[3][kChunk];
  alignas(64) int32_t hi[3][kChunk];
};

void SplitStage(const double* const pos[3], size_t n, const NoiseTransform& xf, LatticeBatch& b) {
  const hn::ScalableTag<double> dd;
  const hn::Rebind<float, decltype(dd)> df;
  const hn::Rebind<int32_t, decltype(dd)> di;
  const auto limit = hn::Set(dd, kMaxLatticeCoord);
  const auto neg_limit = hn::Set(dd, -kMaxLatticeCoord);
  const auto two_m32 = hn::Set(dd, 0x1p-32);
  const auto two_32 = hn::Set(dd, 0x1p32);
  const auto two_31 = hn::Set(dd, 0x1p31);
  for (int a = 0; a < 3; ++a) {
    const auto s = hn::Set(dd, xf.scale[a]);
    const auto o = hn::Set(dd, xf.offset[a]);
    for (size_t i = 0; i < n; i += hn::Lanes(dd)) {
      auto u = hn::Add(hn::Mul(hn::LoadU(dd, pos[a] + i), s), o);
      u = hn::IfThenElseZero(hn::Eq(u, u), u);  // NaN -> 0
      u = hn::Min(hn::Max(u, neg_limit), limit);
      const auto f = hn::Floor(u);
      const auto hi = hn::Floor(hn::Mul(f, two_m32));
      const auto lo = hn::Sub(hn::Sub(f, hn::Mul(hi, two_32)), two_31);
      hn::StoreU(hn::DemoteTo(df, hn::Sub(u, f)), df, b.frac[a] + i);
      hn::StoreU(hn::DemoteTo(di, lo), di, b.lo[a] + i);
      hn::StoreU(hn::DemoteTo(di, hi), di, b.hi[a] + i);
    }
  }
}

using DF = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<DF>;
using DU = hn::RebindToUnsigned<DF>;
using VF = hn::Vec<DF>;
using VI = hn::Vec<DI>;
using VU = hn::Vec<DU>;

/// Hash key of one axis for lattice index (lo, hi) moved by d cells (carry into hi).
HWY_INLINE VU AxisKey(int axis, VI lo, VI hi, int32_t d) {
  const DI di;
  const DU du;
  if (d != 0) {
    const VI moved = hn::Add(lo, hn::Set(di, d));
    // Signed wrap of the biased low half means a carry (d > 0) or borrow (d < 0).
    hi = d > 0 ? hn::Sub(hi, hn::VecFromMask(di, hn::Lt(moved, lo)))
               : hn::Add(hi, hn::VecFromMask(di, hn::Gt(moved, lo)));
    lo = moved;
  }
  return hn::Xor(hn::Mul(hn::BitCast(du, lo), hn::Set(du, kPrimeLo[axis])),
                 hn::Mul(hn::BitCast(du, hi), hn::Set(du, kPrimeHi[axis])));
}

HWY_INLINE VU Mix32(VU h) {
  const DU du;
  h = hn::Xor(h, hn::ShiftRight<16>(h));
  h = hn::Mul(h, hn::Set(du, 0x7feb352du));
  h = hn::Xor(h, hn::ShiftRight<15>(h));
  h = hn::Mul(h, hn::Set(du, 0x846ca68bu));
  return hn::Xor(h, hn::ShiftRight<16>(h));
}

HWY_INLINE VF HashToValue(VU h) {
  const DF df;
  const DI di;
  const VF v = hn::ConvertTo(df, hn::BitCast(di, hn::ShiftRight<8>(h)));
  return hn::Sub(hn::Mul(v, hn::Set(df, 1.0f / 8388608.0f)), hn::Set(df, 1.0f));
}

/// Branchless form of gradientDot(): selects instead of a switch, signs by xor of the sign bit.
HWY_INLINE VF GradientDot(VU h, VF x, VF y, VF z) {
  const DF df;
  const DI di;
  const DU du;
  const VI g = hn::BitCast(di, hn::ShiftRight<28>(h));
  const auto lt8 = hn::RebindMask(df, hn::Lt(g, hn::Set(di, 8)));
  const auto lt4 = hn::RebindMask(df, hn::Lt(g, hn::Set(di, 4)));
  const auto xsel = hn::RebindMask(
      df, hn::Or(hn::Eq(g, hn::Set(di, 12)), hn::Eq(g, hn::Set(di, 14))));
  const VF u = hn::IfThenElse(lt8, x, y);
  const VF v = hn::IfThenElse(lt4, y, hn::IfThenElse(xsel, x, z));
  const VU gu = hn::BitCast(du, g);
  const VU su = hn::ShiftLeft<31>(hn::And(gu, hn::Set(du, 1u)));
  const VU sv = hn::ShiftLeft<30>(hn::And(gu, hn::Set(du, 2u)));
  return hn::Add(hn::BitCast(df, hn::Xor(hn::BitCast(du, u), su)),
                 hn::BitCast(df, hn::Xor(hn::BitCast(du, v), sv)));
}

HWY_INLINE VF Lerp(VF a, VF b, VF t) { return hn::Add(a, hn::Mul(t, hn::Sub(b, a))); }

HWY_INLINE VF Quintic(VF t) {
  const DF df;
  const VF inner = hn::Add(hn::Mul(t, hn::Sub(hn::Mul(t, hn::Set(df, 6.0f)), hn::Set(df, 15.0f))),
                           hn::Set(df, 10.0f));
  return hn::Mul(hn::Mul(hn::Mul(t, t), t), inner);
}

void PerlinStage(const LatticeBatch& b, size_t n, uint32_t seed, float* out) {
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
      k[a][0] = AxisKey(a, lo, hi, 0);
      k[a][1] = AxisKey(a, lo, hi, 1);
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

void ValueLinearStage(const LatticeBatch& b, size_t n, uint32_t seed, float* out) {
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
      k[a][0] = AxisKey(a, lo, hi, 0);
      k[a][1] = AxisKey(a, lo, hi, 1);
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

void ValueCellStage(const LatticeBatch& b, size_t n, uint32_t seed, float* out) {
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
      h = hn::Xor(h, hn::IfThenElse(hn::RebindMask(du, up), AxisKey(a, lo, hi, 1),
                                    AxisKey(a, lo, hi, 0)));
    }
    hn::StoreU(HashToValue(Mix32(h)), df, out + i);
  }
}

/// Catmull-Rom weights for the lattice points at -1, 0, 1, 2 around fraction t.
HWY_INLINE void CatmullRom(VF t, VF w[4]) {
  const DF df;
  const VF half = hn::Set(df, 0.5f);
  const VF t2 = hn::Mul(t, t);
  const VF t3 = hn::Mul(t2, t);
  // w0 = (-t + 2t^2 - t^3)/2, w1 = (2 - 5t^2 + 3t^3)/2, w2 = (t + 4t^2 - 3t^3)/2, w3 = (t^3 - t^2)/2
  w[0] = hn::Mul(half, hn::Sub(hn::Sub(hn::Add(t2, t2), t), t3));
  w[1] = hn::Mul(half, hn::Add(hn::Sub(hn::Set(df, 2.0f), hn::Mul(hn::Set(df, 5.0f), t2)),
                               hn::Mul(hn::Set(df, 3.0f), t3)));
  w[2] = hn::Mul(half, hn::Sub(hn::Add(t, hn::Mul(hn::Set(df, 4.0f), t2)),
                               hn::Mul(hn::Set(df, 3.0f), t3)));
  w[3] = hn::Mul(half, hn::Sub(t3, t2));
}

void ValueCubicStage(const LatticeBatch& b, size_t n, uint32_t seed, float* out) {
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
      for (int d = 0; d < 4; ++d) k[a][d] = AxisKey(a, lo, hi, d - 1);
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
  LatticeBatch batch;
  SplitStage(pos, n, xf, batch);
  const uint32_t seed = mixSeed(xf.seed);
  switch (basis) {
    case Basis::kPerlin: PerlinStage(batch, n, seed, out); break;
    case Basis::kValueLinear: ValueLinearStage(batch, n, seed, out); break;
    case Basis::kValueCell: ValueCellStage(batch, n, seed, out); break;
    case Basis::kValueCubic: ValueCubicStage(batch, n, seed, out); break;
  }
}

const char* TargetName() { return hwy::TargetName(HWY_TARGET); }

}  // namespace HWY_NAMESPACE
}  // namespace vdbake::noise
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vdbake::noise {

HWY_EXPORT(EvaluateChunk);
HWY_EXPORT(TargetName);

void evaluate(Basis basis, const double* x, const double* y, const double* z, size_t n,
              const NoiseTransform& xf, float* out) {
  constexpr size_t kChunk = 512;
  constexpr size_t kPad = 16;  // widest float vector: every target's lanes divide it
  size_t i = 0;
  for (; i + kChunk <= n; i += kChunk) {
    const double* pos[3] = {x + i, y + i, z + i};
    HWY_DYNAMIC_DISPATCH(EvaluateChunk)(basis, pos, kChunk, xf, out + i);
  }
  const size_t rest = n - i;
  if (rest == 0) return;
  // Tail: pad to a whole number of vectors through scratch arrays.
  alignas(64) double px[kChunk] = {}, py[kChunk] = {}, pz[kChunk] = {};
  alignas(64) float po[kChunk];
  std::copy_n(x + i, rest, px);
  std::copy_n(y + i, rest, py);
  std::copy_n(z + i, rest, pz);
  const size_t padded = (rest + kPad - 1) / kPad * kPad;
  const double* pos[3] = {px, py, pz};
  HWY_DYNAMIC_DISPATCH(EvaluateChunk)(basis, pos, padded, xf, po);
  std::copy_n(po, rest, out + i);
}

const char* activeTarget() { return HWY_DYNAMIC_DISPATCH(TargetName)(); }

}  // namespace vdbake::noise
#endif  // HWY_ONCE
