// The per-target body of sinInPlace (noise/sine.h): fdlibm's __ieee754_rem_pio2 (medium range),
// __kernel_sin and __kernel_cos, lane by lane in Highway operations.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "noise/sine_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <cmath>
#include <utility>

#include "noise/sine.h"

HWY_BEFORE_NAMESPACE();
namespace vdbake::noise {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// fdlibm's constants: pi/2 in three 33-bit parts (n * part is exact for |n| < 2^20), each with
// the tail that the next part refines.
constexpr double kInvPio2 = 6.36619772367581382433e-01;
constexpr double kPio2_1 = 1.57079632673412561417e+00;
constexpr double kPio2_2 = 6.07710050630396597660e-11;
constexpr double kPio2_2t = 2.02226624879595063154e-21;
constexpr double kPio2_3 = 2.02226624871116645580e-21;
constexpr double kPio2_3t = 8.47842766036889956997e-32;
// Arguments the vector path takes: 2^-26 <= |x| < 2^18. The rest go to libm: below, sin(x) is
// x to the last bit; above, its exact large-argument reduction.
constexpr double kSmall = 1.4901161193847656e-08;
constexpr double kLarge = 262144.0;

template <class D, class V = hn::Vec<D>>
HWY_INLINE V KernelSin(D d, V x, V y) {
  const V z = hn::Mul(x, x);
  const V v = hn::Mul(z, x);
  V r = hn::Add(hn::Set(d, -2.50507602534068634195e-08), hn::Mul(z, hn::Set(d, 1.58969099521155010221e-10)));
  r = hn::Add(hn::Set(d, 2.75573137070700676789e-06), hn::Mul(z, r));
  r = hn::Add(hn::Set(d, -1.98412698298579493134e-04), hn::Mul(z, r));
  r = hn::Add(hn::Set(d, 8.33333333332248946124e-03), hn::Mul(z, r));
  // x - ((z * (y/2 - v*r) - y) - v*S1)
  const V inner = hn::Sub(hn::Mul(z, hn::Sub(hn::Mul(hn::Set(d, 0.5), y), hn::Mul(v, r))), y);
  return hn::Sub(x, hn::Sub(inner, hn::Mul(v, hn::Set(d, -1.66666666666666324348e-01))));
}

template <class D, class V = hn::Vec<D>>
HWY_INLINE V KernelCos(D d, V x, V y) {
  const V z = hn::Mul(x, x);
  V r = hn::Add(hn::Set(d, 2.08757232129817482790e-09), hn::Mul(z, hn::Set(d, -1.13596475577881948265e-11)));
  r = hn::Add(hn::Set(d, -2.75573143513906633035e-07), hn::Mul(z, r));
  r = hn::Add(hn::Set(d, 2.48015872894767294178e-05), hn::Mul(z, r));
  r = hn::Add(hn::Set(d, -1.38888888888741095749e-03), hn::Mul(z, r));
  r = hn::Add(hn::Set(d, 4.16666666666666019037e-02), hn::Mul(z, r));
  r = hn::Mul(z, r);
  const V zrxy = hn::Sub(hn::Mul(z, r), hn::Mul(x, y));
  // |x| < 0.3: 1 - (z/2 - (z*r - x*y)). Otherwise fdlibm splits 1 - z/2 as (1 - qx) - (z/2 - qx)
  // for accuracy, with qx = |x|/4 with its low word cleared, or 0.28125 past 0.78125.
  const V ax = hn::Abs(x);
  const hn::RebindToUnsigned<D> du;
  const auto quarterBits = hn::And(hn::Sub(hn::BitCast(du, ax), hn::Set(du, 0x0020000000000000ull)),
                                   hn::Set(du, 0xFFFFFFFF00000000ull));
  V qx = hn::IfThenElse(hn::Gt(ax, hn::Set(d, 0.78125)), hn::Set(d, 0.28125), hn::BitCast(d, quarterBits));
  qx = hn::IfThenElseZero(hn::Not(hn::Lt(ax, hn::Set(d, 0.3))), qx);
  const V hz = hn::Sub(hn::Mul(hn::Set(d, 0.5), z), qx);
  const V a = hn::Sub(hn::Set(d, 1.0), qx);
  return hn::Sub(a, hn::Sub(hz, zrxy));
}

template <class D, class V = hn::Vec<D>>
HWY_INLINE V SinMedium(D d, V t) {
  // n = round(t * 2/pi) and y0 + y1 = t - n*pi/2. fdlibm runs its second and third rounds only
  // where the first cancels; running all three everywhere gives the 151-bit reduction in every
  // lane without a per-lane branch.
  const V n = hn::Round(hn::Mul(t, hn::Set(d, kInvPio2)));
  V r = hn::Sub(t, hn::Mul(n, hn::Set(d, kPio2_1)));
  V w;
  for (const auto& [part, tail] : {std::pair{kPio2_2, kPio2_2t}, std::pair{kPio2_3, kPio2_3t}}) {
    const V prev = r;
    const V np = hn::Mul(n, hn::Set(d, part));
    r = hn::Sub(prev, np);
    w = hn::Sub(hn::Mul(n, hn::Set(d, tail)), hn::Sub(hn::Sub(prev, r), np));
  }
  const V y0 = hn::Sub(r, w);
  const V y1 = hn::Sub(hn::Sub(r, y0), w);
  // Quadrant n mod 4, in double (exact for these n): sin, cos, -sin, -cos of the remainder.
  const V q = hn::Sub(n, hn::Mul(hn::Set(d, 4.0), hn::Floor(hn::Mul(n, hn::Set(d, 0.25)))));
  const auto odd = hn::Or(hn::Eq(q, hn::Set(d, 1.0)), hn::Eq(q, hn::Set(d, 3.0)));
  const V mag = hn::IfThenElse(odd, KernelCos(d, y0, y1), KernelSin(d, y0, y1));
  return hn::IfThenElse(hn::Gt(q, hn::Set(d, 1.5)), hn::Neg(mag), mag);
}

void SinInPlace(double* HWY_RESTRICT v, size_t n) {
  const hn::ScalableTag<double> d;
  const size_t lanes = hn::Lanes(d);
  constexpr size_t kMaxLanes = HWY_MAX_BYTES / sizeof(double);
  HWY_ALIGN double args[kMaxLanes];
  size_t i = 0;
  for (; i + lanes <= n; i += lanes) {
    const auto t = hn::LoadU(d, v + i);
    const auto at = hn::Abs(t);
    const auto medium = hn::And(hn::Lt(at, hn::Set(d, kLarge)), hn::Not(hn::Lt(at, hn::Set(d, kSmall))));
    hn::StoreU(SinMedium(d, t), d, v + i);
    if (hn::AllTrue(d, medium)) continue;
    // Tiny, huge, infinite or NaN lanes: libm, one by one.
    hn::Store(t, d, args);
    for (size_t k = 0; k < lanes; ++k) {
      const double a = std::fabs(args[k]);
      if (!(a < kLarge && a >= kSmall)) v[i + k] = std::sin(args[k]);
    }
  }
  for (; i < n; ++i) v[i] = std::sin(v[i]);
}

}  // namespace HWY_NAMESPACE
}  // namespace vdbake::noise
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vdbake::noise {

HWY_EXPORT(SinInPlace);

void sinInPlace(double* v, size_t n) { HWY_DYNAMIC_DISPATCH(SinInPlace)(v, n); }

}  // namespace vdbake::noise
#endif  // HWY_ONCE
