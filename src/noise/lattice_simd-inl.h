// Highway building blocks shared by the noise SIMD translation units: the double-precision
// split of positions into lattice cells and fractions (axis-aligned and skewed), corner hashing
// with optional periods, gradient selection from hash bits, fades.
//
// Included once per Highway target (foreach_target re-includes the .cpp); the toggle guard below
// is Highway's idiom for per-target headers. Everything here mirrors hash.h bit for bit.

#if defined(VDBAKE_NOISE_LATTICE_SIMD_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef VDBAKE_NOISE_LATTICE_SIMD_INL_H_
#undef VDBAKE_NOISE_LATTICE_SIMD_INL_H_
#else
#define VDBAKE_NOISE_LATTICE_SIMD_INL_H_
#endif

#include <hwy/highway.h>

#include <cstdint>

#include "noise/batch_internal.h"
#include "noise/hash.h"
#include "noise/noise.h"

HWY_BEFORE_NAMESPACE();
namespace vdbake::noise {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using detail::kChunk;

/// Per-batch lattice split of D axes: float fraction in the cell, biased low and high halves of
/// the cell index (see LatticeIndex).
template <int D>
struct LatticeBatch {
  alignas(64) float frac[D][kChunk];
  alignas(64) int32_t lo[D][kChunk];
  alignas(64) int32_t hi[D][kChunk];
};

/// How one axis wraps: `on` for a periodic axis, `last` = the biased low half of its last cell.
struct AxisWrap {
  bool on = false;
  int32_t last = 0;
};

inline AxisWrap MakeWrap(uint32_t period) {
  AxisWrap w;
  w.on = period != 0;
  // (period - 1) - 2^31 reinterpreted as int32: the biased index of cell period - 1.
  w.last = static_cast<int32_t>((period - 1u) ^ 0x80000000u);
  return w;
}

/// NaN -> 0, then clamped to +-limit: what every split does to a noise-space coordinate first.
template <class V>
HWY_INLINE V SanitizeCoord(V u, V limit) {
  u = hn::IfThenElseZero(hn::Eq(u, u), u);
  return hn::Min(hn::Max(u, hn::Neg(limit)), limit);
}

/// Stores cell index f (an integral double) as the biased low and the high 32-bit halves the
/// hash keys are made of (see LatticeIndex).
template <class DD>
HWY_INLINE void StoreCellIndex(DD dd, hn::Vec<DD> f, int32_t* lo, int32_t* hi) {
  const hn::Rebind<int32_t, DD> di;
  const auto h = hn::Floor(hn::Mul(f, hn::Set(dd, 0x1p-32)));
  const auto low = hn::Sub(hn::Sub(f, hn::Mul(h, hn::Set(dd, 0x1p32))), hn::Set(dd, 0x1p31));
  hn::StoreU(hn::DemoteTo(di, low), di, lo);
  hn::StoreU(hn::DemoteTo(di, h), di, hi);
}

/// Stage 1 for one axis: u = p * scale + offset in double, NaN -> 0, clamped; cell = floor(u),
/// reduced modulo `period` when it is non-zero; fraction u - cell to float.
inline void SplitAxis(const double* pos, size_t n, double scale, double offset, uint32_t period,
                      float* frac, int32_t* lo, int32_t* hi) {
  const hn::ScalableTag<double> dd;
  const hn::Rebind<float, decltype(dd)> df;
  const hn::Rebind<int32_t, decltype(dd)> di;
  const auto limit = hn::Set(dd, kMaxLatticeCoord);
  const auto s = hn::Set(dd, scale);
  const auto o = hn::Set(dd, offset);
  const auto p = hn::Set(dd, static_cast<double>(period));
  const auto zero = hn::Zero(dd);
  for (size_t i = 0; i < n; i += hn::Lanes(dd)) {
    const auto u = SanitizeCoord(hn::Add(hn::Mul(hn::LoadU(dd, pos + i), s), o), limit);
    const auto f = hn::Floor(u);
    hn::StoreU(hn::DemoteTo(df, hn::Sub(u, f)), df, frac + i);
    if (period == 0) {
      StoreCellIndex(dd, f, lo + i, hi + i);
      continue;
    }
    // f - period * floor(f / period): the quotient is off by at most one (one rounding of the
    // division), and every product and difference is an exact integer below 2^53; one
    // correction step each way makes the remainder exact.
    auto r = hn::Sub(f, hn::Mul(hn::Floor(hn::Div(f, p)), p));
    r = hn::IfThenElse(hn::Lt(r, zero), hn::Add(r, p), r);
    r = hn::IfThenElse(hn::Ge(r, p), hn::Sub(r, p), r);
    hn::StoreU(hn::DemoteTo(di, hn::Sub(r, hn::Set(dd, 0x1p31))), di, lo + i);
    hn::StoreU(hn::DemoteTo(di, zero), di, hi + i);
  }
}

template <int D>
inline void SplitLattice(const double* const pos[D], size_t n, const double* scale,
                         const double* offset, const uint32_t* period, LatticeBatch<D>& b) {
  for (int a = 0; a < D; ++a)
    SplitAxis(pos[a], n, scale[a], offset[a], period[a], b.frac[a], b.lo[a], b.hi[a]);
}

/// Stage 1 for simplex noise: u per axis as above (clamped to kMaxSimplexCoord), skewed in double
/// by s = skew * sum(u), and the skewed coordinate u + s split into cell and fraction. The cell
/// comes from the double skewed coordinate and the fraction is the exact double difference
/// xs - floor(xs), so both are consistent and as precise far from the origin as near it (the
/// only rounding is that of xs itself, a few ulps of |u|). Summation order is fixed
/// (((u0 + u1) + u2) + u3) and matches the reference.
template <int D>
inline void SplitSkewed(const double* const pos[D], size_t n, const double* scale,
                        const double* offset, double skew, LatticeBatch<D>& b) {
  const hn::ScalableTag<double> dd;
  const hn::Rebind<float, decltype(dd)> df;
  const auto limit = hn::Set(dd, kMaxSimplexCoord);
  const auto k = hn::Set(dd, skew);
  for (size_t i = 0; i < n; i += hn::Lanes(dd)) {
    hn::Vec<decltype(dd)> u[D];
    for (int a = 0; a < D; ++a)
      u[a] = SanitizeCoord(hn::Add(hn::Mul(hn::LoadU(dd, pos[a] + i), hn::Set(dd, scale[a])),
                                   hn::Set(dd, offset[a])),
                           limit);
    auto sum = u[0];
    for (int a = 1; a < D; ++a) sum = hn::Add(sum, u[a]);
    const auto s = hn::Mul(sum, k);
    for (int a = 0; a < D; ++a) {
      const auto xs = hn::Add(u[a], s);
      const auto f = hn::Floor(xs);
      hn::StoreU(hn::DemoteTo(df, hn::Sub(xs, f)), df, b.frac[a] + i);
      StoreCellIndex(dd, f, b.lo[a] + i, b.hi[a] + i);
    }
  }
}

using DF = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<DF>;
using DU = hn::RebindToUnsigned<DF>;
using VF = hn::Vec<DF>;
using VI = hn::Vec<DI>;
using VU = hn::Vec<DU>;
using MF = hn::Mask<DF>;

/// Hash key of one axis for lattice index (lo, hi).
HWY_INLINE VU Key(int axis, VI lo, VI hi) {
  const DU du;
  return hn::Xor(hn::Mul(hn::BitCast(du, lo), hn::Set(du, kPrimeLo[axis])),
                 hn::Mul(hn::BitCast(du, hi), hn::Set(du, kPrimeHi[axis])));
}

/// Hash key of one axis for lattice index (lo, hi) moved by d cells (carry into hi).
HWY_INLINE VU AxisKey(int axis, VI lo, VI hi, int32_t d) {
  const DI di;
  if (d != 0) {
    const VI moved = hn::Add(lo, hn::Set(di, d));
    // Signed wrap of the biased low half means a carry (d > 0) or borrow (d < 0).
    hi = d > 0 ? hn::Sub(hi, hn::VecFromMask(di, hn::Lt(moved, lo)))
               : hn::Add(hi, hn::VecFromMask(di, hn::Gt(moved, lo)));
    lo = moved;
  }
  return Key(axis, lo, hi);
}

/// Keys of one axis for the cells d0, d0 + 1, ..., d0 + count - 1 from (lo, hi), d0 in {-1, 0}.
/// A periodic axis holds its reduced index (hi = 0) and steps with wrap-around by selects, never
/// overflowing: the cell after `last` is 0, the one before 0 is `last`.
HWY_INLINE void AxisKeys(int axis, VI lo, VI hi, const AxisWrap& wrap, int d0, int count,
                         VU* keys) {
  if (!wrap.on) {
    for (int j = 0; j < count; ++j) keys[j] = AxisKey(axis, lo, hi, d0 + j);
    return;
  }
  const DI di;
  const VI first = hn::Set(di, INT32_MIN);  // biased index of cell 0
  const VI last = hn::Set(di, wrap.last);
  const VI one = hn::Set(di, 1);
  VI c = d0 < 0 ? hn::IfThenElse(hn::Eq(lo, first), last, hn::Sub(lo, one)) : lo;
  for (int j = 0; j < count; ++j) {
    keys[j] = Key(axis, c, hi);
    c = hn::IfThenElse(hn::Eq(c, last), first, hn::Add(c, one));
  }
}

/// mix32() after its first xorshift. That step distributes over xor, so a hash of xor-combined
/// keys can take each key pre-shifted (the leaf-grid path does, per axis, once per leaf).
HWY_INLINE VU Mix32Tail(VU h) {
  const DU du;
  h = hn::Mul(h, hn::Set(du, 0x7feb352du));
  h = hn::Xor(h, hn::ShiftRight<15>(h));
  h = hn::Mul(h, hn::Set(du, 0x846ca68bu));
  return hn::Xor(h, hn::ShiftRight<16>(h));
}

HWY_INLINE VU Mix32(VU h) { return Mix32Tail(hn::Xor(h, hn::ShiftRight<16>(h))); }

HWY_INLINE VF HashToValue(VU h) {
  const DF df;
  const DI di;
  const VF v = hn::ConvertTo(df, hn::BitCast(di, hn::ShiftRight<8>(h)));
  return hn::Sub(hn::Mul(v, hn::Set(df, 1.0f / 8388608.0f)), hn::Set(df, 1.0f));
}

/// x with its sign flipped where bit 31 of `sign` is set.
HWY_INLINE VF FlipSign(VF x, VU sign) {
  const DF df;
  const DU du;
  return hn::BitCast(df, hn::Xor(hn::BitCast(du, x), sign));
}

/// Branchless form of gradientDot(): selects instead of a switch, signs by xor of the sign bit.
/// On AVX-512 the 16 gradients fit one vector per axis, so three lane permutes and a dot
/// product replace the compares and selects (a third fewer instructions per Perlin corner).
/// Both give the same value: one gradient component is 0, the other two are exactly +-1, and
/// float addition commutes; only the sign of an exact 0 may differ.
HWY_INLINE VF GradientDot(VU h, VF x, VF y, VF z) {
  const DF df;
  const DI di;
#if HWY_TARGET <= HWY_AVX3
  static_assert(HWY_MAX_BYTES == 64, "the 16-entry tables need 16 float lanes");
  // gradientVector() for k = 0..15 (the cross-target tests compare this with the selects below).
  alignas(64) static constexpr float kGx[16] = {1, -1, 1, -1, 1, -1, 1, -1, 0, 0, 0, 0, 1, 0, -1, 0};
  alignas(64) static constexpr float kGy[16] = {1, 1, -1, -1, 0, 0, 0, 0, 1, -1, 1, -1, 1, -1, 1, -1};
  alignas(64) static constexpr float kGz[16] = {0, 0, 0, 0, 1, 1, -1, -1, 1, 1, -1, -1, 0, 1, 0, -1};
  const auto k = hn::IndicesFromVec(df, hn::BitCast(di, hn::ShiftRight<28>(h)));
  const VF gx = hn::TableLookupLanes(hn::Load(df, kGx), k);
  const VF gy = hn::TableLookupLanes(hn::Load(df, kGy), k);
  const VF gz = hn::TableLookupLanes(hn::Load(df, kGz), k);
  return hn::Add(hn::Add(hn::Mul(gx, x), hn::Mul(gy, y)), hn::Mul(gz, z));
#else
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
  return hn::Add(FlipSign(u, su), FlipSign(v, sv));
#endif
}

/// The gradient GradientDot() uses, as a vector (gradientVector() in hash.h).
HWY_INLINE void GradientVector(VU h, VF g[3]) {
  const DF df;
  const DI di;
  const DU du;
  const VI k = hn::BitCast(di, hn::ShiftRight<28>(h));
  const auto lt8 = hn::RebindMask(df, hn::Lt(k, hn::Set(di, 8)));
  const auto lt4 = hn::RebindMask(df, hn::Lt(k, hn::Set(di, 4)));
  const auto vx = hn::RebindMask(df, hn::Or(hn::Eq(k, hn::Set(di, 12)), hn::Eq(k, hn::Set(di, 14))));
  const VU ku = hn::BitCast(du, k);
  const VF one = hn::Set(df, 1.0f);
  const VF su = FlipSign(one, hn::ShiftLeft<31>(hn::And(ku, hn::Set(du, 1u))));
  const VF sv = FlipSign(one, hn::ShiftLeft<30>(hn::And(ku, hn::Set(du, 2u))));
  g[0] = hn::Add(hn::IfThenElseZero(lt8, su), hn::IfThenElseZero(vx, sv));
  g[1] = hn::Add(hn::IfThenZeroElse(lt8, su), hn::IfThenElseZero(lt4, sv));
  g[2] = hn::IfThenZeroElse(hn::Or(lt4, vx), sv);
}

/// Branchless gradientDot4(): the zero axis from the top two bits, the sign of axis a from bit
/// 26 + a (moved to bit 31).
HWY_INLINE VF GradientDot4(VU h, VF x, VF y, VF z, VF w) {
  const DF df;
  const DI di;
  const DU du;
  const VI zero = hn::BitCast(di, hn::ShiftRight<30>(h));
  const VU top = hn::Set(du, 0x80000000u);
  auto term = [&](int a, VF c, VU signBit) {
    return hn::IfThenZeroElse(hn::RebindMask(df, hn::Eq(zero, hn::Set(di, a))),
                              FlipSign(c, hn::And(signBit, top)));
  };
  const VF t0 = term(0, x, hn::ShiftLeft<5>(h));
  const VF t1 = term(1, y, hn::ShiftLeft<4>(h));
  const VF t2 = term(2, z, hn::ShiftLeft<3>(h));
  const VF t3 = term(3, w, hn::ShiftLeft<2>(h));
  return hn::Add(hn::Add(hn::Add(t0, t1), t2), t3);
}

HWY_INLINE VF Lerp(VF a, VF b, VF t) { return hn::Add(a, hn::Mul(t, hn::Sub(b, a))); }

/// Perlin's fade 6t^5 - 15t^4 + 10t^3.
HWY_INLINE VF Quintic(VF t) {
  const DF df;
  const VF inner = hn::Add(hn::Mul(t, hn::Sub(hn::Mul(t, hn::Set(df, 6.0f)), hn::Set(df, 15.0f))),
                           hn::Set(df, 10.0f));
  return hn::Mul(hn::Mul(hn::Mul(t, t), t), inner);
}

/// Derivative of the fade: 30 t^2 (t - 1)^2.
HWY_INLINE VF QuinticDerivative(VF t) {
  const DF df;
  const VF q = hn::Mul(t, hn::Sub(t, hn::Set(df, 1.0f)));
  return hn::Mul(hn::Set(df, 30.0f), hn::Mul(q, q));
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

/// Derivatives of the Catmull-Rom weights with respect to t.
HWY_INLINE void CatmullRomDerivative(VF t, VF w[4]) {
  const DF df;
  const VF half = hn::Set(df, 0.5f);
  const VF t2 = hn::Mul(t, t);
  // w0' = (-1 + 4t - 3t^2)/2, w1' = (9t^2 - 10t)/2, w2' = (1 + 8t - 9t^2)/2, w3' = (3t^2 - 2t)/2
  w[0] = hn::Mul(half, hn::Sub(hn::Sub(hn::Mul(hn::Set(df, 4.0f), t), hn::Set(df, 1.0f)),
                               hn::Mul(hn::Set(df, 3.0f), t2)));
  w[1] = hn::Mul(half, hn::Sub(hn::Mul(hn::Set(df, 9.0f), t2), hn::Mul(hn::Set(df, 10.0f), t)));
  w[2] = hn::Mul(half, hn::Sub(hn::Add(hn::Set(df, 1.0f), hn::Mul(hn::Set(df, 8.0f), t)),
                               hn::Mul(hn::Set(df, 9.0f), t2)));
  w[3] = hn::Mul(half, hn::Sub(hn::Mul(hn::Set(df, 3.0f), t2), hn::Add(t, t)));
}

/// One vector of points of a split batch, ready for its corners: per axis the fraction in the
/// cell and the keys of cells d0 .. d0 + kCells - 1.
template <int D, int kCells>
struct CellKeys {
  VF f[D];
  VU k[D][kCells];
};

/// The CellKeys of points i .. i + Lanes - 1; wrap == nullptr: no axis is periodic.
template <int D, int kCells>
HWY_INLINE CellKeys<D, kCells> LoadCellKeys(const LatticeBatch<D>& b, const AxisWrap* wrap,
                                            size_t i, int d0) {
  const DF df;
  const DI di;
  CellKeys<D, kCells> c;
  for (int a = 0; a < D; ++a) {
    AxisKeys(a, hn::LoadU(di, b.lo[a] + i), hn::LoadU(di, b.hi[a] + i), wrap ? wrap[a] : AxisWrap{},
             d0, kCells, c.k[a]);
    c.f[a] = hn::LoadU(df, b.frac[a] + i);
  }
  return c;
}

/// Hash of corner m of a cell (bit a of m: the upper cell along axis a), seed xor the axes'
/// keys, mixed (xor commutes, so the grouping does not change the bits).
template <int D>
HWY_INLINE VU CornerHash(VU seed, const CellKeys<D, 2>& c, int m) {
  VU h = seed;
  for (int a = 0; a < D; ++a) h = hn::Xor(h, c.k[a][(m >> a) & 1]);
  return Mix32(h);
}

/// Offset of a point from corner side `upper` of its cell along one axis: f or f - 1.
HWY_INLINE VF CornerOffset(VF f, int upper) {
  return upper ? hn::Sub(f, hn::Set(DF(), 1.0f)) : f;
}

/// Trilinear blend of c[m], m = x + 2y + 4z, along x, then y, then z.
HWY_INLINE VF Trilinear(const VF c[8], const VF w[3]) {
  const VF y0 = Lerp(Lerp(c[0], c[1], w[0]), Lerp(c[2], c[3], w[0]), w[1]);
  const VF y1 = Lerp(Lerp(c[4], c[5], w[0]), Lerp(c[6], c[7], w[0]), w[1]);
  return Lerp(y0, y1, w[2]);
}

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

}  // namespace HWY_NAMESPACE
}  // namespace vdbake::noise
HWY_AFTER_NAMESPACE();

#endif  // VDBAKE_NOISE_LATTICE_SIMD_INL_H_
