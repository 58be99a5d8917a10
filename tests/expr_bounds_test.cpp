// Bounds of `expr` fields: sampled soundness over random boxes and expressions, and tightness
// where the answer is known.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "field/expr_node.h"

namespace vdbake::field {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const std::vector<std::string> kFieldNames = {"f", "g", "h"};

FieldLookup testLookup() {
  FieldLookup lookup;
  lookup.names = kFieldNames;
  lookup.find = [](std::string_view name) -> std::optional<int> {
    for (size_t i = 0; i < kFieldNames.size(); ++i)
      if (kFieldNames[i] == name) return static_cast<int>(i);
    return std::nullopt;
  };
  return lookup;
}

/// A world box, a time and the intervals of the fields f, g, h.
struct Box {
  double lo[3] = {0, 0, 0};
  double hi[3] = {1, 1, 1};
  double time = 0;
  Interval fields[3] = {{0, 1}, {0, 1}, {0, 1}};

  BoundsContext context() const {
    BoundsContext ctx;
    for (int a = 0; a < 3; ++a) {
      ctx.lo[a] = lo[a];
      ctx.hi[a] = hi[a];
    }
    ctx.time = time;
    ctx.fields = fields;
    return ctx;
  }
  std::string describe() const {
    std::ostringstream s;
    s.precision(17);
    for (int a = 0; a < 3; ++a) s << "xyz"[a] << "=[" << lo[a] << ", " << hi[a] << "] ";
    s << "t=" << time;
    for (int i = 0; i < 3; ++i) s << " " << kFieldNames[i] << "=[" << fields[i].lo << ", " << fields[i].hi << "]";
    return s.str();
  }
};

Box cube(double lo, double hi) {
  Box b;
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = lo;
    b.hi[a] = hi;
  }
  return b;
}

Interval boundsOf(const std::string& source, const Box& box) {
  return compileExpr(source, testLookup())->bounds(box.context());
}

/// What the baker stores: the value as a float, NaN and infinities (also float overflow) as 0.
double gridValue(double v) { return std::isfinite(static_cast<float>(v)) ? v : 0.0; }

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
double logUniform(std::mt19937_64& rng, double lo, double hi) {
  return std::pow(10.0, uniform(rng, lo, hi));
}

/// One axis of a random box: tiny, unit, huge, straddling 0, negative, far or a single point.
void randomAxis(std::mt19937_64& rng, double& lo, double& hi) {
  const double sign = rng() % 2 ? 1.0 : -1.0;
  double c = 0, w = 0;
  switch (rng() % 7) {
    case 0: c = sign * logUniform(rng, -3, 3), w = logUniform(rng, -12, -3); break;
    case 1: c = uniform(rng, -3, 3), w = uniform(rng, 0, 4); break;
    case 2: c = uniform(rng, -1e3, 1e3), w = logUniform(rng, 3, 8); break;
    case 3: lo = -uniform(rng, 0, 2), hi = uniform(rng, 0, 2); return;
    case 4: hi = -uniform(rng, 0, 5), lo = hi - uniform(rng, 0, 5); return;
    case 5: c = sign * logUniform(rng, 5, 12), w = logUniform(rng, -2, 3); break;
    default: lo = hi = uniform(rng, -4, 4); return;
  }
  lo = c - w / 2;
  hi = c + w / 2;
}

/// A random field interval: a point, small, straddling 0, large, half open or unknown.
Interval randomFieldInterval(std::mt19937_64& rng) {
  const double a = uniform(rng, -3, 3);
  switch (rng() % 7) {
    case 0: return {a, a};
    case 1: return {a, a + uniform(rng, 0, 0.5)};
    case 2: return {-uniform(rng, 0, 2), uniform(rng, 0, 2)};
    case 3: return {-1e6, uniform(rng, -1e6, 1e6)};
    case 4: return {a, kInf};
    case 5: return Interval::everything();
    default: return {0, 1};
  }
}

Box randomBox(std::mt19937_64& rng) {
  Box b;
  for (int a = 0; a < 3; ++a) randomAxis(rng, b.lo[a], b.hi[a]);
  const double times[] = {0, 1.5, -2, 1e5};
  b.time = times[rng() % 4];
  for (Interval& f : b.fields) f = randomFieldInterval(rng);
  return b;
}

/// A sample of [lo, hi], with its ends, ±0 and integers more likely than chance makes them.
double sampleIn(std::mt19937_64& rng, double lo, double hi) {
  const unsigned pick = rng() % 20;
  if (pick == 0) return lo;
  if (pick == 1) return hi;
  if (pick == 2 && lo <= 0 && hi >= 0) return rng() % 2 ? 0.0 : -0.0;
  if (pick == 3 && std::isfinite(lo) && std::isfinite(hi)) {
    const double n = std::round(uniform(rng, lo, hi));
    if (n >= lo && n <= hi) return n;
  }
  if (std::isinf(lo) || std::isinf(hi)) {
    // Infinite ends: may hold NaN and infinities too (as expr_bounds.cpp reads such intervals).
    const double special[] = {kNaN, kInf, -kInf, 1e300, -1e300, 0.0};
    const double v = pick < 8 ? special[rng() % 6] : std::ldexp(uniform(rng, -1, 1), static_cast<int>(rng() % 80));
    return std::isnan(v) || (v >= lo && v <= hi) ? v : (std::isinf(lo) ? hi : lo);
  }
  return std::min(hi, std::max(lo, lo + (hi - lo) * uniform(rng, 0, 1)));
}

/// Evaluates `source` on `blocks` blocks of samples in the box; every grid value must lie in
/// the bounds. Returns a failure message, or "" when sound.
std::string checkSound(const std::string& source, const Box& box, std::mt19937_64& rng, int blocks) {
  const FieldNodePtr node = compileExpr(source, testLookup());
  const Interval b = node->bounds(box.context());
  if (std::isnan(b.lo) || std::isnan(b.hi) || !(b.lo <= b.hi)) return source + ": bad bounds over " + box.describe();
  BlockPositions pos;
  std::array<std::array<double, kBlockSize>, 3> fields;
  const double* const pointers[3] = {fields[0].data(), fields[1].data(), fields[2].data()};
  std::array<double, kBlockSize> out;
  for (int block = 0; block < blocks; ++block) {
    for (size_t i = 0; i < kBlockSize; ++i) {
      pos.x[i] = sampleIn(rng, box.lo[0], box.hi[0]);
      pos.y[i] = sampleIn(rng, box.lo[1], box.hi[1]);
      pos.z[i] = sampleIn(rng, box.lo[2], box.hi[2]);
      for (int f = 0; f < 3; ++f) fields[f][i] = sampleIn(rng, box.fields[f].lo, box.fields[f].hi);
    }
    EvalSettings settings;
    settings.time = box.time;
    node->evaluate(BlockContext(pos, settings, pointers), out.data());
    for (size_t i = 0; i < kBlockSize; ++i) {
      if (b.contains(gridValue(out[i]))) continue;
      std::ostringstream s;
      s.precision(17);
      s << source << " = " << out[i] << " outside [" << b.lo << ", " << b.hi << "] at x=" << pos.x[i]
        << " y=" << pos.y[i] << " z=" << pos.z[i] << " f=" << fields[0][i] << " g=" << fields[1][i]
        << " h=" << fields[2][i] << " over " << box.describe();
      return s.str();
    }
  }
  return "";
}

// Every op and function, alone and in the combinations whose rules are delicate.
const char* const kCurated[] = {
    "x", "y", "z", "r", "t", "f", "-x", "!x", "!f", "!(x > 0)", "sin(x)", "sin(x*100)", "sin(x*1e6)",
    "cos(x)", "cos(f*3)", "tan(x)", "tan(x*0.1)", "asin(x)", "asin(f)", "acos(x)", "acos(f*0.5)",
    "atan(x)", "atan(1/x)", "abs(x)", "sign(x)", "sign(f)", "floor(x)", "ceil(x*3)", "fract(x)",
    "fract(x*10)", "sqrt(x)", "sqrt(f)", "sqrt(x*x+y*y)", "exp(x)", "exp(-r)", "exp(x*100)", "log(x)",
    "log(abs(x))", "log(r)", "x+y", "x-y", "x-x", "f-f", "x*y", "x*x", "f*f", "x*f", "x/y", "1/x", "f/g",
    "x/x", "x%1", "x%0.3", "x%-0.7", "x%f", "mod(x, 2.5)", "mod(x*1e6, 1)", "mod(f, 0.1)", "x<y",
    "x<=y", "x>y", "x>=y", "x==y", "x!=y", "x==x", "x<x", "x<=x", "f!=f", "floor(x)==floor(y)", "f<g",
    "x&&y", "x||y", "f&&g", "floor(x)&&y", "f||0", "atan2(y,x)", "atan2(f,g)", "atan2(x, 1)",
    "atan2(1/x, 1/y)", "pow(x,2)", "pow(x,3)", "pow(x,0.5)", "pow(x,-1)", "pow(x,-2)", "pow(x,-3)",
    "pow(x,0)", "pow(abs(x),y)", "pow(x,y)", "pow(f,g)", "pow(2,x)", "pow(0.5,x)", "pow(0,x)",
    "pow(1,x)", "pow(x,1e300)", "pow(-x, floor(y))", "pow(x*0, -1)", "pow(-(x*0), -3)", "pow(sqrt(x), 0)",
    "pow(1, sqrt(x))", "min(x,y)", "max(x,f)", "min(f,sqrt(x))", "max(sqrt(x),1)", "min(sqrt(x),1)",
    "min(1,sqrt(x))", "step(x,y)", "step(0,x)", "step(sqrt(x),0)", "step(f,g)", "x>0?y:f", "f?x:y",
    "sqrt(x)?1:2", "sqrt(x)>=0?0:5", "sqrt(x)+5", "clamp(x,0,1)", "clamp(f*10,g,h)", "clamp(x,1,0)",
    "clamp(sqrt(x),0,1)", "lerp(f,g,x)", "lerp(x,y,f)", "mix(0,1,x)", "lerp(f,g,clamp(x,0,1))",
    "lerp(1e300, -1e300, f)", "smoothstep(0,1,x)", "smoothstep(1,0,x)", "smoothstep(f,g,x)",
    "smoothstep(x,x,y)", "smoothstep(0,0,x)", "smoothstep(f,1,sqrt(x))", "length(p)",
    "length(p - vec3(0,1,0))", "length(vec3(x,x,y))", "dot(p,p)", "dot(p, vec3(1,-2,3))",
    "dot(p, vec3(f,g,h))", "length(sin(p))", "(p*2 + vec3(f,0,1)).y", "max(p, vec3(1,2,3)).z",
    "length(p) < 0.5 ? 1 : 0", "(1 + sin(8*x + f/0.2)) / 2", "exp(1000*x)", "x*1e300*1e300",
    "1e308*x + 1e308*y", "(1/x) * 0", "(1/x) - (1/y)", "log(x) * 0", "0/x", "t*x", "sin(t)",
    "fract(p * 3).z", "floor(p / 0.5).x + x % 0.5", "fract(x - 1e-20)",
    // NaN where a real-valued rule would decide the comparison.
    "fract(1/x) >= 0 ? 0 : 5", "max(x/y, 0) >= 0 ? 0 : 5", "max(x*(1/y), 0) >= 0 ? 0 : 5",
    "max(asin(x*2), -2) >= -2 ? 0 : 5", "max(log(x), -1e308) >= -1e308 ? 0 : 5",
    "max(sin(1/x), -1) >= -1 ? 0 : 5", "max(pow(x, 0.5), 0) >= 0 ? 0 : 5",
    "max((1/x) - (1/y), 0) >= 0 ? 0 : 5", "pow(-(x*0), -3) > 0 ? 0 : 5", "pow(-(1/(x*0)), 1.5) > 0 ? 0 : 5", "atan2(-(x*0), y)",
};

TEST(ExprBounds, CuratedExpressionsAreSound) {
  std::mt19937_64 rng(1);
  for (const char* source : kCurated) {
    for (int trial = 0; trial < 150; ++trial) {
      const std::string failure = checkSound(source, randomBox(rng), rng, 1);
      ASSERT_EQ(failure, "");
    }
  }
}

/// Random expressions over numbers and vectors, every op reachable.
class ExprGenerator {
 public:
  explicit ExprGenerator(std::mt19937_64& rng) : mRng(rng) {}

  std::string number(int depth) {
    static const char* const kLeaves[] = {"x", "y", "z", "r", "t", "f", "g", "h", "0", "1", "2", "0.5",
                                          "3", "0.1", "1e-3", "100", "1e6", "pi", "-2.5", "7", "1e300"};
    static const char* const kUnary[] = {"-", "!", "sin", "cos", "tan", "asin", "acos", "atan", "abs",
                                         "sign", "floor", "ceil", "fract", "sqrt", "exp", "log"};
    static const char* const kInfix[] = {"+", "-", "*", "/", "%", "<", "<=", ">", ">=", "==", "!=", "&&", "||"};
    static const char* const kBinary[] = {"atan2", "pow", "min", "max", "step", "mod"};
    static const char* const kTernary[] = {"clamp", "lerp", "mix", "smoothstep"};
    if (depth <= 0 || pick(4) == 0) return pickOf(kLeaves);
    const int d = depth - 1;
    switch (pick(7)) {
      case 0: return std::string(pickOf(kUnary)) + "(" + number(d) + ")";
      case 1:
      case 2: return "(" + number(d) + " " + pickOf(kInfix) + " " + number(d) + ")";
      case 3: return std::string(pickOf(kBinary)) + "(" + number(d) + ", " + number(d) + ")";
      case 4: return std::string(pickOf(kTernary)) + "(" + number(d) + ", " + number(d) + ", " + number(d) + ")";
      case 5: return "(" + number(d) + " ? " + number(d) + " : " + number(d) + ")";
      default: {
        const int k = pick(3);
        if (k == 0) return "length(" + vector(d) + ")";
        if (k == 1) return "dot(" + vector(d) + ", " + vector(d) + ")";
        return vector(d) + (pick(3) == 0 ? ".x" : pick(2) ? ".y" : ".z");
      }
    }
  }

  std::string vector(int depth) {
    if (depth <= 0 || pick(3) == 0) return pick(2) ? "p" : "vec3(" + number(0) + ", " + number(0) + ", " + number(0) + ")";
    const int d = depth - 1;
    switch (pick(8)) {
      case 0: return "(" + vector(d) + " + " + vector(d) + ")";
      case 1: return "(" + vector(d) + " - " + number(d) + ")";
      case 2: return "(" + number(d) + " * " + vector(d) + ")";
      case 3: return "(" + vector(d) + " % " + number(d) + ")";
      case 4: return "sin(" + vector(d) + ")";
      case 5: return "max(" + vector(d) + ", " + number(d) + ")";
      case 6: return "lerp(" + vector(d) + ", " + vector(d) + ", " + number(d) + ")";
      default: return "(" + number(d) + " ? " + vector(d) + " : " + vector(d) + ")";
    }
  }

 private:
  int pick(int n) { return static_cast<int>(mRng() % static_cast<unsigned>(n)); }
  template <size_t N>
  const char* pickOf(const char* const (&items)[N]) { return items[mRng() % N]; }

  std::mt19937_64& mRng;
};

TEST(ExprBounds, RandomExpressionsAreSound) {
  std::mt19937_64 rng(2);
  ExprGenerator gen(rng);
  for (int n = 0; n < 3000; ++n) {
    const std::string source = gen.number(1 + n % 4);
    for (int trial = 0; trial < 4; ++trial) {
      const std::string failure = checkSound(source, randomBox(rng), rng, 1);
      ASSERT_EQ(failure, "");
    }
  }
}

TEST(ExprBounds, PositionsTimeAndFieldsAreExact) {
  Box box;
  box.lo[0] = 1, box.hi[0] = 2, box.lo[1] = -3, box.hi[1] = -1, box.time = 1.5;
  box.fields[0] = {0.2, 0.7};
  box.fields[1] = {-1, 1};
  EXPECT_EQ(boundsOf("x", box).lo, 1);
  EXPECT_EQ(boundsOf("x", box).hi, 2);
  EXPECT_EQ(boundsOf("y", box).lo, -3);
  EXPECT_EQ(boundsOf("t * 2", box).lo, 3);
  EXPECT_EQ(boundsOf("t * 2", box).hi, 3);
  EXPECT_EQ(boundsOf("f", box).lo, 0.2);
  EXPECT_EQ(boundsOf("f", box).hi, 0.7);
  EXPECT_DOUBLE_EQ(boundsOf("2 * f + g", box).lo, -0.6);
  EXPECT_DOUBLE_EQ(boundsOf("2 * f + g", box).hi, 2.4);
  // Without field intervals nothing is known.
  BoundsContext noFields = box.context();
  noFields.fields = nullptr;
  EXPECT_EQ(compileExpr("f", testLookup())->bounds(noFields).hi, kInf);
}

/// The exact distances from the origin to the nearest and farthest point of a box.
Interval distanceRange(const Box& b) {
  double near = 0, far = 0;
  for (int a = 0; a < 3; ++a) {
    const double n = b.lo[a] > 0 ? b.lo[a] : b.hi[a] < 0 ? -b.hi[a] : 0.0;
    const double f = std::max(std::fabs(b.lo[a]), std::fabs(b.hi[a]));
    near += n * n;
    far += f * f;
  }
  return {std::sqrt(near), std::sqrt(far)};
}

TEST(ExprBounds, RadiusAndLengthAreTheBoxDistances) {
  const Interval unit = boundsOf("r", cube(1, 2));
  EXPECT_EQ(unit.lo, std::sqrt(3.0));
  EXPECT_EQ(unit.hi, std::sqrt(12.0));
  EXPECT_EQ(boundsOf("r", cube(-1, 1)).lo, 0);
  Box side;
  side.lo[0] = 3, side.hi[0] = 4, side.lo[1] = -1, side.hi[1] = 1, side.lo[2] = -2, side.hi[2] = -1;
  EXPECT_EQ(boundsOf("r", side).lo, std::sqrt(10.0));
  EXPECT_EQ(boundsOf("r", side).hi, std::sqrt(21.0));
  EXPECT_EQ(boundsOf("length(p - vec3(0, 1, 0))", cube(-1, 1)).hi, std::sqrt(6.0));
  EXPECT_EQ(boundsOf("dot(p, p)", cube(1, 2)).lo, 3);
  EXPECT_EQ(boundsOf("dot(p, p)", cube(1, 2)).hi, 12);
  std::mt19937_64 rng(3);
  for (int n = 0; n < 2000; ++n) {
    const Box box = randomBox(rng);
    const Interval exact = distanceRange(box), r = boundsOf("r", box), len = boundsOf("length(p)", box);
    EXPECT_EQ(r.lo, exact.lo) << box.describe();
    EXPECT_EQ(r.hi, exact.hi) << box.describe();
    EXPECT_EQ(len.lo, exact.lo);
    if (box.lo[0] > 0 || box.hi[0] < 0) {
      EXPECT_GT(r.lo, 0);
    }
  }
}

TEST(ExprBounds, SinAndCosAreExact) {
  Box box;
  box.lo[0] = 0, box.hi[0] = 0.1;
  const Interval s = boundsOf("sin(x)", box);
  EXPECT_EQ(s.lo, 0);
  EXPECT_GE(s.hi, std::sin(0.1));
  EXPECT_LT(s.hi, 0.0999);
  box.lo[0] = 1, box.hi[0] = 2;  // holds pi/2
  EXPECT_EQ(boundsOf("sin(x)", box).hi, 1);
  EXPECT_NEAR(boundsOf("sin(x)", box).lo, std::sin(1.0), 1e-14);
  EXPECT_NEAR(boundsOf("cos(x)", box).lo, std::cos(2.0), 1e-14);
  EXPECT_NEAR(boundsOf("cos(x)", box).hi, std::cos(1.0), 1e-14);
  box.lo[0] = -0.1, box.hi[0] = 0.1;
  EXPECT_EQ(boundsOf("cos(x)", box).hi, 1);
  box.lo[0] = 0, box.hi[0] = 10;
  EXPECT_EQ(boundsOf("sin(x)", box).lo, -1);
  EXPECT_EQ(boundsOf("sin(x)", box).hi, 1);
  box.lo[0] = 0.5, box.hi[0] = 1;
  EXPECT_NEAR(boundsOf("atan(x)", box).hi, std::atan(1.0), 1e-14);
  EXPECT_NEAR(boundsOf("tan(x)", box).hi, std::tan(1.0), 1e-14);
}

TEST(ExprBounds, ClampAndSmoothstepStayInRange) {
  std::mt19937_64 rng(4);
  for (int n = 0; n < 500; ++n) {
    Box box = randomBox(rng);
    // 1 / x is never NaN (1 / 0 is inf), so the clamp is never NaN either.
    const Interval c = boundsOf("clamp(1 / x, 0.25, 0.75)", box);
    EXPECT_GE(c.lo, 0.25);
    EXPECT_LE(c.hi, 0.75);
    box.fields[0] = {-uniform(rng, 0, 5), uniform(rng, 0, 5)};
    const Interval finite = boundsOf("clamp(f * 100 + x, 0.25, 0.75)", box);
    EXPECT_GE(finite.lo, 0.25);
    EXPECT_LE(finite.hi, 0.75);
    const Interval s = boundsOf("smoothstep(f, g, x)", box);
    EXPECT_GE(s.lo, 0);
    EXPECT_LE(s.hi, 1);
  }
  Box box;
  box.lo[0] = 0.25, box.hi[0] = 0.5;
  auto smooth = [](double t) { return t * t * (3 - 2 * t); };
  EXPECT_NEAR(boundsOf("smoothstep(0, 1, x)", box).lo, smooth(0.25), 1e-14);
  EXPECT_NEAR(boundsOf("smoothstep(0, 1, x)", box).hi, smooth(0.5), 1e-14);
  EXPECT_NEAR(boundsOf("smoothstep(1, 0, x)", box).lo, smooth(0.5), 1e-14);
  // lerp over t in [0.25, 0.5]: (1 - t) f + t g, from 0.75 * 0 + 0.25 * 2 to 0.5 * 1 + 0.5 * 3.
  box.fields[0] = {0, 1}, box.fields[1] = {2, 3};
  const Interval l = boundsOf("lerp(f, g, x)", box);
  EXPECT_NEAR(l.lo, 0.5, 1e-14);
  EXPECT_NEAR(l.hi, 2, 1e-14);
}

TEST(ExprBounds, DecidedComparisonsArePoints) {
  const Box box = cube(0, 1);
  for (const char* one : {"x > -1", "x <= 1", "x != 5", "x == x", "(x >= 0) && (y < 2)", "x < 5 ? 1 : 3",
                          "step(0, x)", "!(x * 0)", "(x + 1) || 0", "r <= sqrt(3)"}) {
    EXPECT_EQ(boundsOf(one, box).lo, 1) << one;
    EXPECT_EQ(boundsOf(one, box).hi, 1) << one;
  }
  for (const char* zero : {"x < -1", "x > 1", "x == 5", "x < x", "!(x + 1)", "x > 2 && y < 2", "step(2, x)", "!(x - 5)"}) {
    EXPECT_EQ(boundsOf(zero, box).lo, 0) << zero;
    EXPECT_EQ(boundsOf(zero, box).hi, 0) << zero;
  }
  EXPECT_EQ(boundsOf("x < 0.5", box).lo, 0);
  EXPECT_EQ(boundsOf("x < 0.5", box).hi, 1);
}

TEST(ExprBounds, NonFiniteValuesFollowTheBakersRule) {
  // NaN flows through ops and compares false: it is not 0 until the result.
  Box box = cube(-1, 1);
  EXPECT_TRUE(boundsOf("sqrt(x) >= 0 ? 0 : 5", box).contains(5));
  EXPECT_TRUE(boundsOf("sqrt(x) + 5", box).contains(0));
  EXPECT_TRUE(boundsOf("min(1, sqrt(x))", box).contains(1));
  EXPECT_TRUE(boundsOf("log(x)", box).contains(0));
  EXPECT_EQ(boundsOf("log(x)", box).lo, -kInf);
  EXPECT_EQ(boundsOf("1 / x", box).lo, -kInf);
  box = cube(0, 1);
  EXPECT_EQ(boundsOf("sqrt(x) >= 0 ? 0 : 5", box).hi, 0);
  EXPECT_EQ(boundsOf("sqrt(x) + 5", box).lo, 5);
  EXPECT_EQ(boundsOf("sqrt(x) + 5", box).hi, 6);
  box = cube(1, 2);
  EXPECT_EQ(boundsOf("1 / x", box).lo, 0.5);
  EXPECT_EQ(boundsOf("1 / x", box).hi, 1);
  // exp(1000) is inf, a 0 in the grid; 1e39 overflows the float grid.
  box.hi[0] = 1000;
  EXPECT_EQ(boundsOf("exp(x)", box).lo, 0);
  EXPECT_EQ(boundsOf("x * 1e36", box).lo, 0);
  EXPECT_EQ(boundsOf("x * 1e30", box).lo, 1e30);
}

TEST(ExprBounds, FloorFractAndMod) {
  Box box;
  box.lo[0] = 1.25, box.hi[0] = 1.75;
  EXPECT_EQ(boundsOf("floor(x)", box).hi, 1);
  EXPECT_EQ(boundsOf("ceil(x)", box).lo, 2);
  EXPECT_EQ(boundsOf("fract(x)", box).lo, 0.25);
  EXPECT_EQ(boundsOf("fract(x)", box).hi, 0.75);
  EXPECT_EQ(boundsOf("x % 1", box).lo, 0.25);
  EXPECT_EQ(boundsOf("x % 1", box).hi, 0.75);
  box.lo[0] = -10, box.hi[0] = 10;
  EXPECT_EQ(boundsOf("fract(x)", box).lo, 0);
  EXPECT_EQ(boundsOf("fract(x)", box).hi, 1);
  const Interval m = boundsOf("x % 0.3", box);
  EXPECT_GT(m.lo, -1e-12);
  EXPECT_LT(m.hi, 0.3 + 1e-12);
  const Interval negative = boundsOf("mod(x, -2)", box);
  EXPECT_GT(negative.lo, -2 - 1e-12);
  EXPECT_LT(negative.hi, 1e-12);
}

TEST(ExprBounds, Pow) {
  Box box = cube(-2, 1);
  EXPECT_NEAR(boundsOf("pow(x, 2)", box).lo, 0, 1e-13);
  EXPECT_NEAR(boundsOf("pow(x, 2)", box).hi, 4, 1e-13);
  EXPECT_NEAR(boundsOf("pow(x, 3)", box).lo, -8, 1e-13);
  EXPECT_NEAR(boundsOf("pow(x, 3)", box).hi, 1, 1e-13);
  box = cube(-1, 4);
  EXPECT_EQ(boundsOf("pow(x, 0.5)", box).lo, 0);  // NaN for x < 0: 0 in the grid
  EXPECT_NEAR(boundsOf("pow(x, 0.5)", box).hi, 2, 1e-13);
  box = cube(0, 3);
  EXPECT_NEAR(boundsOf("pow(2, x)", box).lo, 1, 1e-13);
  EXPECT_NEAR(boundsOf("pow(2, x)", box).hi, 8, 1e-13);
  EXPECT_EQ(boundsOf("pow(x, -1)", box).hi, kInf);
}

}  // namespace
}  // namespace vdbake::field
