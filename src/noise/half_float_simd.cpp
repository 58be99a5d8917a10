// The per-target body of floatToHalf (noise/half_float.h): Imath's imath_float_to_half, branch
// by branch, as integer lane operations (no float arithmetic, so no rounding mode or FTZ can
// change a bit). A test compares it with Imath on every target.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "noise/half_float_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <cstring>

#include "noise/half_float.h"

HWY_BEFORE_NAMESPACE();
namespace vdbake::noise {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Lanes hold float bits as int32. Every shifted value below is non-negative (the sign is
// masked off first), so the arithmetic right shifts act as Imath's unsigned ones.
template <class D, class V = hn::Vec<D>>
HWY_INLINE V HalfBits(D d, V bits) {
  const V ui = hn::And(bits, hn::Set(d, 0x7fffffff));
  const V sign = hn::And(hn::ShiftRight<16>(bits), hn::Set(d, 0x8000));

  // Normal halves: rebias the exponent, round to nearest even at bit 13.
  const V t = hn::Sub(ui, hn::Set(d, 0x38000000));
  const V odd = hn::And(hn::ShiftRight<13>(t), hn::Set(d, 1));
  const V normal = hn::ShiftRight<13>(hn::Add(hn::Add(t, hn::Set(d, 0x00000fff)), odd));

  // Infinity stays infinity; a NaN keeps its top mantissa bits and at least one set.
  const V m = hn::ShiftRight<13>(hn::And(ui, hn::Set(d, 0x7fffff)));
  const auto quietBit = hn::AndNot(hn::Eq(ui, hn::Set(d, 0x7f800000)), hn::Eq(m, hn::Zero(d)));
  const V nanOrInf = hn::Or(hn::Or(hn::Set(d, 0x7c00), m), hn::IfThenElseZero(quietBit, hn::Set(d, 1)));

  // Subnormal halves: the mantissa with its hidden bit, shifted by 14..24 (clamped so the
  // lanes of other classes stay defined), rounded to nearest even on the bits shifted out.
  const V shift = hn::Min(hn::Max(hn::Sub(hn::Set(d, 0x7e), hn::ShiftRight<23>(ui)), hn::Set(d, 1)),
                          hn::Set(d, 31));
  const V mant = hn::Or(hn::Set(d, 0x800000), hn::And(ui, hn::Set(d, 0x7fffff)));
  const V rest = mant << hn::Sub(hn::Set(d, 32), shift);  // the shifted-out bits, at the top
  V sub = mant >> shift;
  const V half = hn::Set(d, static_cast<int32_t>(0x80000000u));
  const auto above = hn::AndNot(hn::Eq(rest, half), hn::Lt(rest, hn::Zero(d)));  // > 0x80000000 unsigned
  const auto tieOdd = hn::And(hn::Eq(rest, half), hn::Eq(hn::And(sub, hn::Set(d, 1)), hn::Set(d, 1)));
  sub = hn::Add(sub, hn::IfThenElseZero(hn::Or(above, tieOdd), hn::Set(d, 1)));

  V out = hn::IfThenElse(hn::Gt(ui, hn::Set(d, 0x477fefff)), hn::Set(d, 0x7c00), normal);
  out = hn::IfThenElse(hn::Lt(ui, hn::Set(d, 0x7f800000)), out, nanOrInf);
  out = hn::IfThenElse(hn::Lt(ui, hn::Set(d, 0x38800000)), sub, out);
  out = hn::IfThenElseZero(hn::Gt(ui, hn::Set(d, 0x33000000)), out);
  return hn::Or(out, sign);
}

void FloatToHalf(const float* HWY_RESTRICT in, uint16_t* HWY_RESTRICT out, size_t n) {
  const hn::ScalableTag<int32_t> d;
  const hn::Rebind<uint16_t, decltype(d)> d16;
  const size_t lanes = hn::Lanes(d);
  size_t i = 0;
  for (; i + lanes <= n; i += lanes) {
    const auto bits = hn::LoadU(d, reinterpret_cast<const int32_t*>(in + i));
    hn::StoreU(hn::DemoteTo(d16, HalfBits(d, bits)), d16, out + i);
  }
  if (i == n) return;
  // The tail through a full vector of zeros, so every lane is defined.
  constexpr size_t kMaxLanes = HWY_MAX_BYTES / sizeof(int32_t);
  HWY_ALIGN int32_t bits[kMaxLanes] = {};
  HWY_ALIGN uint16_t halves[kMaxLanes];
  std::memcpy(bits, in + i, (n - i) * sizeof(float));
  hn::Store(hn::DemoteTo(d16, HalfBits(d, hn::Load(d, bits))), d16, halves);
  std::memcpy(out + i, halves, (n - i) * sizeof(uint16_t));
}

}  // namespace HWY_NAMESPACE
}  // namespace vdbake::noise
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vdbake::noise {

HWY_EXPORT(FloatToHalf);

void floatToHalf(const float* in, uint16_t* out, size_t n) { HWY_DYNAMIC_DISPATCH(FloatToHalf)(in, out, n); }

}  // namespace vdbake::noise
#endif  // HWY_ONCE
