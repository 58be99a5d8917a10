// Interval evaluation of a compiled `expr` program: the program's ops run once on intervals
// instead of on 512 lanes.
//
// What the evaluator tracks. Every value is a Range: [lo, hi] holds every non-NaN value the op
// can produce, and `nan` says whether NaN can occur. An infinite end counts as a value that may
// really occur, so inf - inf, 0 * inf and inf / inf raise the NaN flag.
//
// Why NaN has a flag of its own, not "NaN is 0". The baker turns NaN and infinities into 0,
// but only in the grid. Inside an expression NaN flows on (sqrt(-1) + 5 is NaN), compares false
// (`sqrt(x) >= 0 ? 0 : 5` gives 5 where x < 0), counts as true for && || ?:, and min/max let
// their first argument through when the second is NaN. Mapping NaN to 0 at the op that makes it
// would let such expressions escape their bounds.
//
// The rules:
// - Only the result gets the baker's rule: where it may be NaN, infinite or beyond float range
//   (the grid stores floats, and float overflow is infinite too), 0 joins the interval. So the
//   interval is about grid values: a node reading this field's raw buffer can still meet a NaN
//   or inf where the interval only says 0 (the field buffers are not sanitised between nodes).
// - A NaN end from interval math (inf - inf at the ends) becomes the whole line.
// - Where NaN is the only possible value (sqrt over [-2, -1]), the real part is a placeholder
//   {0}: it can only widen what follows.
// - Input fields: an interval with finite ends promises finite values (Interval::contains(NaN)
//   is false); one with an infinite end, such as the everything() of a node that knows nothing,
//   may also hold NaN and infinities.
// - Rounding: + - * / sqrt floor and friends are correctly rounded, and rounding is monotonic,
//   so the op applied to the ends (the same operations, in the same order, as the batch
//   kernels) bounds every computed value with no slack. libm functions (sin, exp, pow, ...) are
//   only accurate to about an ulp, so their end values move kUlps ulps outward, never across 0
//   (their results have the right sign, and a 0 end is kept exact).
// - Division by an interval holding 0 gives the whole line. sin, cos and tan look for extrema and
//   poles with a slack growing with |x|, so rounding cannot hide one just inside the interval.

#include "field/expr_bounds.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace vdbake::field {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;
/// How far libm end values move outward; glibc's functions are within about 1 ulp.
constexpr int kUlps = 16;

/// Every non-NaN value lies in [lo, hi] (±inf included); NaN is possible iff `nan`.
struct Range {
  double lo = -kInf;
  double hi = kInf;
  bool nan = true;
};

const Range kAnything{-kInf, kInf, true};

Range make(double lo, double hi, bool nan) {
  if (std::isnan(lo) || std::isnan(hi)) return {-kInf, kInf, nan};
  return {lo, hi, nan};
}
Range point(double v) { return std::isnan(v) ? Range{0, 0, true} : Range{v, v, false}; }
Range onlyNaN() { return {0, 0, true}; }
Range join(Range a, Range b) { return {std::min(a.lo, b.lo), std::max(a.hi, b.hi), a.nan || b.nan}; }
bool hasZero(Range a) { return a.lo <= 0 && a.hi >= 0; }
bool hasInf(Range a) { return a.lo == -kInf || a.hi == kInf; }
/// Truthiness as the kernels test it (v != 0): NaN is true.
bool canBeTrue(Range a) { return a.nan || a.lo != 0 || a.hi != 0; }
bool canBeFalse(Range a) { return hasZero(a); }

/// The 0/1 result of a comparison or logic op, from which outcomes can occur.
Range truth(bool canTrue, bool canFalse) {
  if (!canTrue && !canFalse) return {0, 1, false};  // unreachable for well-formed ranges
  return {canFalse ? 0.0 : 1.0, canTrue ? 1.0 : 0.0, false};
}

/// v moved kUlps ulps toward `to` (±inf), but never across 0, and 0 or infinities not at all.
double widen(double v, double to) {
  if (v == 0 || !std::isfinite(v)) return v;
  double w = v;
  for (int i = 0; i < kUlps; ++i) w = std::nextafter(w, to);
  return (v > 0) == (w > 0) ? w : 0.0;
}
/// A range from libm end values, widened for libm's error.
Range libm(double lo, double hi, bool nan) { return make(widen(lo, -kInf), widen(hi, kInf), nan); }

Range fromCorners(const double (&c)[4], bool nan) {
  for (double v : c)
    if (std::isnan(v)) return {-kInf, kInf, nan};
  return {std::min({c[0], c[1], c[2], c[3]}), std::max({c[0], c[1], c[2], c[3]}), nan};
}

// ---- Arithmetic.

Range neg(Range a) { return {-a.hi, -a.lo, a.nan}; }

Range add(Range a, Range b) {
  const bool infMinusInf = (a.hi == kInf && b.lo == -kInf) || (a.lo == -kInf && b.hi == kInf);
  return make(a.lo + b.lo, a.hi + b.hi, a.nan || b.nan || infMinusInf);
}
Range sub(Range a, Range b) { return add(a, neg(b)); }  // u - v is exactly u + (-v)

Range absolute(Range a) {
  const double m0 = a.lo >= 0 ? a.lo : a.hi <= 0 ? -a.hi : 0.0;
  return {m0, std::max(std::fabs(a.lo), std::fabs(a.hi)), a.nan};
}
/// x * x of one value: never negative, so r = |p| gets the exact distances of the box.
Range square(Range a) {
  const Range m = absolute(a);
  return {m.lo * m.lo, m.hi * m.hi, a.nan};
}

/// A corner product with 0 * inf taken as 0, the limit the corner stands for (the NaN that
/// 0 * inf really gives is flagged apart).
double cornerProduct(double p, double q) { return p == 0 || q == 0 ? 0.0 : p * q; }

Range mul(Range a, Range b) {
  const double c[4] = {cornerProduct(a.lo, b.lo), cornerProduct(a.lo, b.hi),
                       cornerProduct(a.hi, b.lo), cornerProduct(a.hi, b.hi)};
  const bool zeroTimesInf = (hasZero(a) && hasInf(b)) || (hasZero(b) && hasInf(a));
  return fromCorners(c, a.nan || b.nan || zeroTimesInf);
}

Range div(Range a, Range b) {
  const bool nan = a.nan || b.nan || (hasInf(a) && hasInf(b));
  if (hasZero(b)) return {-kInf, kInf, nan || hasZero(a)};  // u / ±0 is ±inf, 0 / 0 NaN
  const double c[4] = {a.lo / b.lo, a.lo / b.hi, a.hi / b.lo, a.hi / b.hi};
  return fromCorners(c, nan);
}

Range floorOf(Range a) { return {std::floor(a.lo), std::floor(a.hi), a.nan}; }

/// The kernel's floored a - b * floor(a / b).
Range mod(Range a, Range b) {
  // Op by op, as the kernel computes it: always sound, but loose, as a appears twice.
  const Range loose = sub(a, mul(b, floorOf(div(a, b))));
  const double m = b.lo;
  if (b.lo != b.hi || m == 0 || !std::isfinite(m) || hasInf(a)) return loose;
  // Inside one period floor(a / m) is one integer F for the whole interval (division and floor
  // are monotonic), and a - m F is monotonic in a.
  const double f = std::floor(a.lo / m);
  if (f == std::floor(a.hi / m)) return make(a.lo - m * f, a.hi - m * f, loose.nan);
  // Otherwise [0, m) (or (m, 0]), but rounding can land a little outside: a / m rounding up to
  // an integer, or m F rounding for large |a|. The error stays below (|a| + 2|m|) 2^-51; the
  // slack is four times that.
  const double big = std::max(std::fabs(a.lo), std::fabs(a.hi));
  if (!(big / std::fabs(m) < 1e300)) return loose;  // a / m could overflow to inf
  const double slack = (big + 2 * std::fabs(m)) * 0x1p-49 + 0x1p-1060;
  return {std::max(loose.lo, std::min(0.0, m) - slack), std::min(loose.hi, std::max(0.0, m) + slack),
          loose.nan};
}

// ---- Comparisons, logic, selection.

Range compare(ExprOp op, Range a, Range b, bool same) {
  if (op == ExprOp::kGreater || op == ExprOp::kGreaterEqual) std::swap(a, b);  // as b < a
  bool canTrue = false, canFalse = false;
  switch (op) {
    case ExprOp::kLess:
    case ExprOp::kGreater:
      canTrue = !same && a.lo < b.hi;
      canFalse = same || a.hi >= b.lo;
      break;
    case ExprOp::kLessEqual:
    case ExprOp::kGreaterEqual:
      canTrue = same || a.lo <= b.hi;
      canFalse = !same && a.hi > b.lo;
      break;
    default: {  // == and !=
      const bool onePoint = a.lo == a.hi && b.lo == b.hi && a.lo == b.lo;
      canTrue = same || (a.lo <= b.hi && b.lo <= a.hi);
      canFalse = !same && !onePoint;
      if (op == ExprOp::kNotEqual) std::swap(canTrue, canFalse);
    }
  }
  // Every comparison with NaN is false, so != is then true.
  if (a.nan || b.nan) (op == ExprOp::kNotEqual ? canTrue : canFalse) = true;
  return truth(canTrue, canFalse);
}

Range select(Range cond, Range whenTrue, Range whenFalse) {
  if (!canBeFalse(cond)) return whenTrue;
  if (!canBeTrue(cond)) return whenFalse;
  return join(whenTrue, whenFalse);
}

/// min and max as the kernels compute them (b < a ? b : a, a < b ? b : a): a NaN first argument
/// comes out, a NaN second one lets the first through whatever it is.
Range minMax(Range a, Range b, bool isMin) {
  Range r = isMin ? Range{std::min(a.lo, b.lo), std::min(a.hi, b.hi), a.nan}
                  : Range{std::max(a.lo, b.lo), std::max(a.hi, b.hi), a.nan};
  if (b.nan) r = {std::min(r.lo, a.lo), std::max(r.hi, a.hi), a.nan};
  return r;
}
Range clamp(Range v, Range lo, Range hi) { return minMax(minMax(v, lo, false), hi, true); }

/// u + (v - u) * t, op by op. For t in [0, 1] it is (1 - t) u + t v, increasing in u and v
/// and linear in t, so the extremes are at (u.lo, v.lo) and (u.hi, v.hi) with an end of t, give
/// or take the kernel's rounding: below 6 * 2^-53 of the largest |u|, |v| at each point, and
/// the slack is 16 * 2^-53.
Range lerp(Range u, Range v, Range t) {
  Range r = add(u, mul(sub(v, u), t));
  if (t.lo >= 0 && t.hi <= 1 && !u.nan && !v.nan && !t.nan && !hasInf(u) && !hasInf(v)) {
    auto at = [](double a, double b, double s) { return a + (b - a) * s; };
    const double big = std::max({std::fabs(u.lo), std::fabs(u.hi), std::fabs(v.lo), std::fabs(v.hi)});
    const double slack = big * 0x1p-49 + 0x1p-1060;
    r.lo = std::max(r.lo, std::min(at(u.lo, v.lo, t.lo), at(u.lo, v.lo, t.hi)) - slack);
    r.hi = std::min(r.hi, std::max(at(u.hi, v.hi, t.lo), at(u.hi, v.hi, t.hi)) + slack);
  }
  return r;
}

/// t = clamp((v - e0) / (e1 - e0), 0, 1) op by op (the whole line, so [0, 1], when e1 - e0 may
/// be 0), then t^2 (3 - 2t), increasing in t. Its rounding error is a few ulps of a positive
/// result (all terms are positive), and it never leaves [0, 1].
Range smoothstep(Range e0, Range e1, Range v) {
  const Range t = clamp(div(sub(v, e0), sub(e1, e0)), point(0), point(1));
  auto s = [](double x) { return x * x * (3.0 - 2.0 * x); };
  const Range r = libm(s(t.lo), s(t.hi), t.nan);
  return {std::max(r.lo, 0.0), std::min(r.hi, 1.0), r.nan};
}

// ---- Functions.

Range sign(Range a) {
  return {a.lo < 0 ? -1.0 : a.lo > 0 ? 1.0 : 0.0, a.hi > 0 ? 1.0 : a.hi < 0 ? -1.0 : 0.0, a.nan};
}

Range fract(Range a) {
  const bool nan = a.nan || hasInf(a);  // inf - floor(inf)
  const double f = std::floor(a.lo);
  if (!hasInf(a) && f == std::floor(a.hi)) return {a.lo - f, a.hi - f, nan};
  return {0, 1, nan};  // 1 itself too: just below an integer, v - floor(v) rounds to 1
}

Range sqrtOf(Range a) {
  if (a.hi < 0) return onlyNaN();
  return {std::sqrt(std::max(a.lo, 0.0)), std::sqrt(a.hi), a.nan || a.lo < 0};
}

Range expOf(Range a) {
  const Range r = libm(std::exp(a.lo), std::exp(a.hi), a.nan);
  return {std::max(r.lo, 0.0), r.hi, r.nan};
}

Range logOf(Range a) {
  if (a.hi < 0) return onlyNaN();
  // log(±0) is -inf, log of a negative NaN.
  return libm(std::log(std::max(a.lo, 0.0)), std::log(a.hi), a.nan || a.lo < 0);
}

/// Whether phase + k * period lies in [lo, hi] for an integer k. The slack, far above the
/// rounding of the quotients, keeps an extremum just inside from being missed.
bool hitsPhase(double lo, double hi, double phase, double period) {
  const double slack = (std::max(std::fabs(lo), std::fabs(hi)) + 1) * 0x1p-40;
  return std::ceil((lo - slack - phase) / period) <= std::floor((hi + slack - phase) / period);
}

/// sin or cos: the end values, with 1 or -1 where a maximum or minimum lies inside.
Range sinCos(Range a, bool isCos) {
  const bool nan = a.nan || hasInf(a);  // sin(inf) is NaN
  if (hasInf(a) || !(a.hi - a.lo < 2 * kPi)) return {-1, 1, nan};
  auto f = [isCos](double v) { return isCos ? std::cos(v) : std::sin(v); };
  const double at0 = f(a.lo), at1 = f(a.hi);
  Range r = libm(std::min(at0, at1), std::max(at0, at1), nan);
  if (hitsPhase(a.lo, a.hi, isCos ? 0 : kPi / 2, 2 * kPi)) r.hi = 1;
  if (hitsPhase(a.lo, a.hi, isCos ? kPi : -kPi / 2, 2 * kPi)) r.lo = -1;
  return {std::max(r.lo, -1.0), std::min(r.hi, 1.0), nan};
}

Range tanOf(Range a) {
  const bool nan = a.nan || hasInf(a);
  if (hasInf(a) || !(a.hi - a.lo < kPi) || hitsPhase(a.lo, a.hi, kPi / 2, kPi)) {
    return {-kInf, kInf, nan};  // a pole inside
  }
  return libm(std::tan(a.lo), std::tan(a.hi), nan);
}

/// asin (increasing) or acos (decreasing) over the part of a inside [-1, 1]; NaN outside.
Range arcSinCos(Range a, bool isAcos) {
  const double lo = std::max(a.lo, -1.0), hi = std::min(a.hi, 1.0);
  if (lo > hi) return onlyNaN();
  const bool nan = a.nan || a.lo < -1 || a.hi > 1;
  if (isAcos) return libm(std::acos(hi), std::acos(lo), nan);
  return libm(std::asin(lo), std::asin(hi), nan);
}

Range atan2Of(Range y, Range x) {
  const bool nan = y.nan || x.nan;
  const double pi = widen(kPi, kInf);
  // Around the origin, or across the cut along negative x (where ±0 in y picks ±pi): anything.
  if (hasZero(y) && x.lo <= 0) return {-pi, pi, nan};
  // Elsewhere the angle is continuous on the box, and a box seen from outside spans the angles
  // of its corners.
  const double c[4] = {std::atan2(y.lo, x.lo), std::atan2(y.lo, x.hi), std::atan2(y.hi, x.lo),
                       std::atan2(y.hi, x.hi)};
  const Range r = fromCorners(c, nan);
  const Range w = libm(r.lo, r.hi, nan);
  return {std::max(w.lo, -pi), std::min(w.hi, pi), nan};
}

bool isOddInteger(double v) {
  return std::fabs(v) < 0x1p53 && v == std::floor(v) && std::fmod(v, 2.0) != 0;
}
/// Whether [lo, hi] holds a negative odd integer (every double beyond 2^53 is even).
bool hasNegativeOddInteger(double lo, double hi) {
  double k = std::ceil(std::max(lo, -0x1p53));
  if (std::fmod(k, 2.0) == 0) k += 1;
  return k <= std::min(hi, -1.0);
}

/// pow over bases >= 0: monotonic in each argument (over the extended reals, pow(0, 0) = 1
/// included), so the extremes are at the corners. A base end of -0 counts as +0, but
/// pow(-0, negative odd integer) is -inf.
Range powNonnegative(Range base, Range e) {
  const double b0 = base.lo == 0 ? 0.0 : base.lo, b1 = base.hi == 0 ? 0.0 : base.hi;
  const double c[4] = {std::pow(b0, e.lo), std::pow(b0, e.hi), std::pow(b1, e.lo), std::pow(b1, e.hi)};
  const Range corners = fromCorners(c, false);
  Range r = libm(corners.lo, corners.hi, false);
  r.lo = std::max(r.lo, 0.0);
  if (base.lo == 0 && hasNegativeOddInteger(e.lo, e.hi)) r.lo = -kInf;
  return r;
}

Range powOf(Range a, Range b) {
  bool nan = a.nan || b.nan, any = false;
  Range r;
  auto include = [&](Range part) {
    r = any ? join(r, part) : part;
    any = true;
  };
  if (a.hi >= 0) include(powNonnegative({std::max(a.lo, 0.0), a.hi, false}, b));
  if (a.lo < 0) {
    // A negative base: |a|^b, negated for an odd integer b; NaN for a b that is no integer,
    // except that pow(-inf, b) is inf^b.
    const Range mag = powNonnegative({std::max(-a.hi, 0.0), -a.lo, false}, b);
    const bool integral = b.lo == b.hi && (std::isinf(b.lo) || b.lo == std::floor(b.lo));
    if (integral) {
      include(isOddInteger(b.lo) ? neg(mag) : mag);
    } else {
      nan = true;
      if (b.lo != b.hi) include({-mag.hi, mag.hi, false});  // integers inside b: either sign
      if (a.lo == -kInf) include(powNonnegative({kInf, kInf, false}, b));
    }
  }
  // pow(x, ±0) and pow(1, y) are 1 even for a NaN x or y; 1 is already in the range then, as
  // pow is monotonic in b between the corners and pow(1, y) = 1 for every y.
  if (!any) return onlyNaN();
  r.nan = nan;
  return r;
}

// ---- The program.

Range apply(ExprOp op, const Range (&in)[3], bool same) {
  const Range &a = in[0], &b = in[1], &c = in[2];
  switch (op) {
    case ExprOp::kNeg: return neg(a);
    case ExprOp::kNot: return truth(canBeFalse(a), canBeTrue(a));  // !v is v == 0
    case ExprOp::kSin: return sinCos(a, false);
    case ExprOp::kCos: return sinCos(a, true);
    case ExprOp::kTan: return tanOf(a);
    case ExprOp::kAsin: return arcSinCos(a, false);
    case ExprOp::kAcos: return arcSinCos(a, true);
    case ExprOp::kAtan: return libm(std::atan(a.lo), std::atan(a.hi), a.nan);
    case ExprOp::kAbs: return absolute(a);
    case ExprOp::kSign: return sign(a);
    case ExprOp::kFloor: return floorOf(a);
    case ExprOp::kCeil: return {std::ceil(a.lo), std::ceil(a.hi), a.nan};
    case ExprOp::kFract: return fract(a);
    case ExprOp::kSqrt: return sqrtOf(a);
    case ExprOp::kExp: return expOf(a);
    case ExprOp::kLog: return logOf(a);

    case ExprOp::kAdd: return add(a, b);
    // x - x is 0, except for infinities.
    case ExprOp::kSub: return same ? Range{0, 0, a.nan || hasInf(a)} : sub(a, b);
    case ExprOp::kMul: return same ? square(a) : mul(a, b);
    case ExprOp::kDiv: return div(a, b);
    case ExprOp::kMod: return mod(a, b);
    case ExprOp::kLess:
    case ExprOp::kLessEqual:
    case ExprOp::kGreater:
    case ExprOp::kGreaterEqual:
    case ExprOp::kEqual:
    case ExprOp::kNotEqual: return compare(op, a, b, same);
    case ExprOp::kAnd:
      return truth(canBeTrue(a) && canBeTrue(b), canBeFalse(a) || canBeFalse(b));
    case ExprOp::kOr:
      return truth(canBeTrue(a) || canBeTrue(b), canBeFalse(a) && canBeFalse(b));
    case ExprOp::kAtan2: return atan2Of(a, b);
    case ExprOp::kPow: return powOf(a, b);
    case ExprOp::kMin: return minMax(a, b, true);
    case ExprOp::kMax: return minMax(a, b, false);
    // v < edge ? 0 : 1; a NaN on either side gives 1.
    case ExprOp::kStep: return truth(b.hi >= a.lo || a.nan || b.nan, b.lo < a.hi);

    case ExprOp::kSelect: return select(a, b, c);
    case ExprOp::kClamp: return clamp(a, b, c);
    case ExprOp::kLerp: return lerp(a, b, c);
    case ExprOp::kSmoothstep: return smoothstep(a, b, c);
  }
  return kAnything;
}

Range fieldRange(const BoundsContext& box, int index) {
  if (!box.fields) return kAnything;
  const Interval f = box.fields[index];
  if (!(f.lo <= f.hi)) return kAnything;  // NaN ends or an empty interval: trust nothing
  return {f.lo, f.hi, f.lo == -kInf || f.hi == kInf};
}

Range read(const ExprBoundsOperand& o, const BoundsContext& box, const std::vector<Range>& registers) {
  switch (o.kind) {
    case ExprBoundsOperand::Kind::kPosition: return make(box.lo[o.index], box.hi[o.index], false);
    case ExprBoundsOperand::Kind::kTime: return point(box.time);
    case ExprBoundsOperand::Kind::kField: return fieldRange(box, o.index);
    case ExprBoundsOperand::Kind::kConstant: return point(o.value);
    case ExprBoundsOperand::Kind::kRegister: break;
  }
  return registers[o.index];
}

bool sameValue(const ExprBoundsOperand& a, const ExprBoundsOperand& b) {
  return a.kind == b.kind && a.index == b.index && a.value == b.value;
}

/// The baker's rule: NaN, infinities and values past float range are 0 in the grid.
Interval finish(Range r) {
  constexpr double kFloatMax = std::numeric_limits<float>::max();
  Interval out{r.lo, r.hi};
  if (r.nan || r.lo < -kFloatMax || r.hi > kFloatMax) out = hull(out, Interval::point(0));
  if (!(out.lo <= out.hi)) return Interval::everything();  // a bug must not cull anything
  return out;
}

}  // namespace

Interval exprProgramBounds(const ExprBoundsProgram& program, const BoundsContext& box) {
  std::vector<Range> registers(static_cast<size_t>(program.registerCount));
  Range result = kAnything;
  for (const ExprBoundsStep& step : program.steps) {
    Range in[3];
    const int arity = step.copy ? 1 : exprOpArity(step.op);
    for (int i = 0; i < arity; ++i) in[i] = read(step.args[i], box, registers);
    const Range out =
        step.copy ? in[0] : apply(step.op, in, arity >= 2 && sameValue(step.args[0], step.args[1]));
    (step.dst < 0 ? result : registers[step.dst]) = out;
  }
  return finish(result);
}

}  // namespace vdbake::field
