#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <thread>

#include "field/expr_node.h"

// Counts heap allocations, to check that evaluation allocates nothing in steady state. Out of
// line, or GCC inlines delete's free() next to a new and warns about a mismatch.
static std::atomic<size_t> gAllocations{0};
__attribute__((noinline)) void* operator new(size_t size) {
  ++gAllocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
__attribute__((noinline)) void operator delete(void* p) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete(void* p, size_t) noexcept { std::free(p); }

namespace vdbake::field {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Fields the tests can read: program indices 0, 1, 2.
const std::vector<std::string> kFieldNames = {"f", "noise", "warp"};

FieldLookup testLookup() {
  FieldLookup lookup;
  lookup.names = kFieldNames;
  lookup.find = [](std::string_view name) -> std::optional<int> {
    for (size_t i = 0; i < kFieldNames.size(); ++i) {
      if (kFieldNames[i] == name) return static_cast<int>(i);
    }
    return std::nullopt;
  };
  return lookup;
}

/// A block of known positions (leaf order, z fastest) and field values; `seed` shifts both.
struct TestBlock {
  explicit TestBlock(double seed = 0.0) {
    for (size_t n = 0; n < kBlockSize; ++n) {
      const double i = static_cast<double>(n >> 6), j = static_cast<double>((n >> 3) & 7),
                   k = static_cast<double>(n & 7);
      positions.x[n] = -1.3 + 0.37 * i + seed;
      positions.y[n] = 0.2 - 0.11 * j;
      positions.z[n] = 0.05 * k - 0.2 + 0.5 * seed;
      fields[0][n] = 0.5 * std::cos(0.1 * static_cast<double>(n) + seed);
      fields[1][n] = std::sin(0.07 * static_cast<double>(n));
      fields[2][n] = 0.25 * (i - j);
    }
    settings.time = 1.25 + seed;
  }

  double x(size_t n) const { return positions.x[n]; }
  double y(size_t n) const { return positions.y[n]; }
  double z(size_t n) const { return positions.z[n]; }
  double f(size_t n) const { return fields[0][n]; }

  std::array<double, kBlockSize> run(const FieldNode& node) const {
    const double* const pointers[3] = {fields[0].data(), fields[1].data(), fields[2].data()};
    std::array<double, kBlockSize> out;
    node.evaluate(BlockContext(positions, settings, pointers), out.data());
    return out;
  }

  BlockPositions positions;
  EvalSettings settings;
  std::array<std::array<double, kBlockSize>, 3> fields;
};

std::array<double, kBlockSize> evaluateExpr(std::string_view source, const TestBlock& block) {
  return block.run(*compileExpr(source, testLookup()));
}

/// Every lane of `source` equals expected(lane) (to 4 ulp; NaN matches NaN).
void expectLanes(std::string_view source, const std::function<double(size_t)>& expected,
                 const TestBlock& block = TestBlock()) {
  const auto out = evaluateExpr(source, block);
  for (size_t n = 0; n < kBlockSize; ++n) {
    const double want = expected(n);
    if (std::isnan(want)) {
      EXPECT_TRUE(std::isnan(out[n])) << source << " lane " << n;
    } else {
      EXPECT_DOUBLE_EQ(out[n], want) << source << " lane " << n;
    }
    if (::testing::Test::HasFailure()) return;  // one report per expression is enough
  }
}

double valueOf(std::string_view source) { return evaluateExpr(source, TestBlock())[0]; }

TEST(Expr, MatchesDirectComputation) {
  const TestBlock b;
  expectLanes("(1 + sin(8*x + f/0.2)) / 2",
              [&](size_t n) { return (1 + std::sin(8 * b.x(n) + b.f(n) / 0.2)) / 2; });
  expectLanes("x", [&](size_t n) { return b.x(n); });
  expectLanes("y - z", [&](size_t n) { return b.y(n) - b.z(n); });
  expectLanes("r", [&](size_t n) {
    return std::sqrt(b.x(n) * b.x(n) + b.y(n) * b.y(n) + b.z(n) * b.z(n));
  });
  expectLanes("t * x", [&](size_t n) { return 1.25 * b.x(n); });
  expectLanes("t", [](size_t) { return 1.25; });
  expectLanes("noise", [&](size_t n) { return b.fields[1][n]; });
  expectLanes("p.y + p.z", [&](size_t n) { return b.y(n) + b.z(n); });
  // Many temporaries live at once: registers must be reused only after their last reader.
  // No cancelling sums, so the reference stays within 4 ulp even if FMA-contracted.
  expectLanes(
      "(sin(x) + cos(y)) * (sin(z) - cos(x)) / (1 + (x*x + z*z) * (y*y + f*f)) * (2 + sin(x))",
      [&](size_t n) {
        const double x = b.x(n), y = b.y(n), z = b.z(n), f = b.f(n);
        return (std::sin(x) + std::cos(y)) * (std::sin(z) - std::cos(x)) /
               (1 + (x * x + z * z) * (y * y + f * f)) * (2 + std::sin(x));
      });
}

TEST(Expr, NumberLiterals) {
  EXPECT_EQ(valueOf("1.5"), 1.5);
  EXPECT_EQ(valueOf(".5"), 0.5);
  EXPECT_EQ(valueOf("1e-3"), 1e-3);
  EXPECT_EQ(valueOf("2E+2"), 200.0);
  EXPECT_EQ(valueOf("1."), 1.0);
  EXPECT_EQ(valueOf("1.e1"), 10.0);
  EXPECT_EQ(valueOf(" \t\n 7 "), 7.0);
}

TEST(Expr, Precedence) {
  EXPECT_EQ(valueOf("1 + 2 * 3"), 7.0);
  EXPECT_EQ(valueOf("(1 + 2) * 3"), 9.0);
  EXPECT_EQ(valueOf("10 - 4 - 3"), 3.0);
  EXPECT_EQ(valueOf("8 / 4 / 2"), 1.0);
  EXPECT_EQ(valueOf("2 * 3 % 4"), 2.0);
  EXPECT_EQ(valueOf("-2 * -3"), 6.0);
  EXPECT_EQ(valueOf("- -2"), 2.0);
  EXPECT_EQ(valueOf("+3"), 3.0);
  EXPECT_EQ(valueOf("!0 + 1"), 2.0);
  EXPECT_EQ(valueOf("1 + 2 < 4"), 1.0);
  EXPECT_EQ(valueOf("3 < 2 == 0"), 1.0);
  EXPECT_EQ(valueOf("1 || 0 && 0"), 1.0);
  EXPECT_EQ(valueOf("0 && 1 || 1"), 1.0);
  EXPECT_EQ(valueOf("0 || 1 && 0"), 0.0);
  EXPECT_EQ(valueOf("1 == 1 && 2 != 2"), 0.0);
  const TestBlock b;
  expectLanes("-p.x * 2", [&](size_t n) { return -b.x(n) * 2; });
}

TEST(Expr, FlooredModulo) {
  EXPECT_EQ(valueOf("-7 % 3"), 2.0);
  EXPECT_EQ(valueOf("7 % -3"), -2.0);
  EXPECT_EQ(valueOf("mod(7.5, 2)"), 1.5);
  const TestBlock b;
  expectLanes("x % 0.3", [&](size_t n) { return b.x(n) - 0.3 * std::floor(b.x(n) / 0.3); });
}

TEST(Expr, ComparisonsGiveOneOrZero) {
  const TestBlock b;
  const auto truth = [](bool v) { return v ? 1.0 : 0.0; };
  expectLanes("x < 0", [&](size_t n) { return truth(b.x(n) < 0); });
  expectLanes("x <= y", [&](size_t n) { return truth(b.x(n) <= b.y(n)); });
  expectLanes("x > f", [&](size_t n) { return truth(b.x(n) > b.f(n)); });
  expectLanes("x >= 0.18", [&](size_t n) { return truth(b.x(n) >= 0.18); });
  expectLanes("warp == 0", [&](size_t n) { return truth(b.fields[2][n] == 0); });
  expectLanes("warp != 0", [&](size_t n) { return truth(b.fields[2][n] != 0); });
  EXPECT_EQ(valueOf("sqrt(-1) == sqrt(-1)"), 0.0);
  EXPECT_EQ(valueOf("sqrt(-1) != sqrt(-1)"), 1.0);
}

TEST(Expr, LogicUsesTruthiness) {
  EXPECT_EQ(valueOf("2 && -3"), 1.0);
  EXPECT_EQ(valueOf("0.5 || 0"), 1.0);
  EXPECT_EQ(valueOf("0 || 0"), 0.0);
  EXPECT_EQ(valueOf("!2"), 0.0);
  EXPECT_EQ(valueOf("!0"), 1.0);
  EXPECT_EQ(valueOf("sqrt(-1) && 1"), 1.0);  // NaN is not 0, so it is true
  const TestBlock b;
  expectLanes("x > 0 && y > 0", [&](size_t n) { return b.x(n) > 0 && b.y(n) > 0 ? 1.0 : 0.0; });
}

TEST(Expr, TernarySelectsPerLaneAndIsRightAssociative) {
  EXPECT_EQ(valueOf("1 ? 2 : 3"), 2.0);
  EXPECT_EQ(valueOf("0 ? 2 : 0 ? 3 : 4"), 4.0);
  EXPECT_EQ(valueOf("1 ? 0 ? 5 : 6 : 7"), 6.0);
  EXPECT_EQ(valueOf("0 ? 1 : 2 + 3"), 5.0);  // the ternary binds loosest
  const TestBlock b;
  expectLanes("x < 0 ? -1 : x < 0.5 ? 0 : 1",
              [&](size_t n) { return b.x(n) < 0 ? -1.0 : b.x(n) < 0.5 ? 0.0 : 1.0; });
  // Both branches run, but the NaN of sqrt on negative lanes is not selected.
  expectLanes("x > 0 ? sqrt(x) : 0", [&](size_t n) { return b.x(n) > 0 ? std::sqrt(b.x(n)) : 0; });
  expectLanes("(x > 0 ? p : -p).z", [&](size_t n) { return b.x(n) > 0 ? b.z(n) : -b.z(n); });
}

TEST(Expr, VectorOps) {
  const TestBlock b;
  expectLanes("length(p - vec3(1, 2, 3))", [&](size_t n) {
    const double dx = b.x(n) - 1, dy = b.y(n) - 2, dz = b.z(n) - 3;
    return std::sqrt(dx * dx + dy * dy + dz * dz);
  });
  expectLanes("dot(p, vec3(1, 0, f))",
              [&](size_t n) { return b.x(n) * 1 + b.y(n) * 0 + b.z(n) * b.f(n); });
  expectLanes("(p * 2 + 1).z", [&](size_t n) { return b.z(n) * 2 + 1; });
  expectLanes("(2 / p).x", [&](size_t n) { return 2 / b.x(n); });
  expectLanes("(p * p).y", [&](size_t n) { return b.y(n) * b.y(n); });
  expectLanes("abs(p).x + floor(p * 4).y",
              [&](size_t n) { return std::fabs(b.x(n)) + std::floor(b.y(n) * 4); });
  expectLanes("lerp(p, vec3(1, 1, 1), 0.25).y",
              [&](size_t n) { return b.y(n) + (1 - b.y(n)) * 0.25; });
  expectLanes("clamp(p, -0.1, vec3(0.1, 0.2, 0.3)).z",
              [&](size_t n) { return std::min(std::max(b.z(n), -0.1), 0.3); });
  expectLanes("length(p) - r", [](size_t) { return 0.0; });
  expectLanes("vec3(x, t, 3).y", [](size_t) { return 1.25; });
}

TEST(Expr, Functions) {
  const TestBlock b;
  struct Case {
    const char* source;
    std::function<double(double, double)> expected;  // of (x, y)
  };
  const Case cases[] = {
      {"sin(x)", [](double x, double) { return std::sin(x); }},
      {"cos(x)", [](double x, double) { return std::cos(x); }},
      {"tan(x)", [](double x, double) { return std::tan(x); }},
      {"asin(y)", [](double, double y) { return std::asin(y); }},
      {"acos(y)", [](double, double y) { return std::acos(y); }},
      {"asin(x)", [](double x, double) { return std::asin(x); }},  // NaN outside [-1, 1]
      {"atan(x)", [](double x, double) { return std::atan(x); }},
      {"atan2(y, x)", [](double x, double y) { return std::atan2(y, x); }},
      {"abs(x)", [](double x, double) { return std::fabs(x); }},
      {"sign(y)", [](double, double y) { return y > 0 ? 1.0 : y < 0 ? -1.0 : 0.0; }},
      {"floor(x)", [](double x, double) { return std::floor(x); }},
      {"ceil(x)", [](double x, double) { return std::ceil(x); }},
      {"fract(x)", [](double x, double) { return x - std::floor(x); }},
      {"sqrt(x)", [](double x, double) { return std::sqrt(x); }},
      {"exp(x)", [](double x, double) { return std::exp(x); }},
      {"log(x)", [](double x, double) { return std::log(x); }},
      {"pow(x, y)", [](double x, double y) { return std::pow(x, y); }},
      {"min(x, y)", [](double x, double y) { return std::min(x, y); }},
      {"max(x, y)", [](double x, double y) { return std::max(x, y); }},
      {"clamp(x, -0.5, y)",
       [](double x, double y) { return std::min(std::max(x, -0.5), y); }},
      {"lerp(x, y, 0.3)", [](double x, double y) { return x + (y - x) * 0.3; }},
      {"mix(x, y, 0.3)", [](double x, double y) { return x + (y - x) * 0.3; }},
      {"smoothstep(-1, 1, x)",
       [](double x, double) {
         const double t = std::min(std::max((x + 1) / 2, 0.0), 1.0);
         return t * t * (3 - 2 * t);
       }},
      {"step(y, x)", [](double x, double y) { return x < y ? 0.0 : 1.0; }},
      {"mod(x, y)", [](double x, double y) { return x - y * std::floor(x / y); }},
  };
  for (const Case& c : cases) {
    expectLanes(c.source, [&](size_t n) { return c.expected(b.x(n), b.y(n)); });
  }
  EXPECT_EQ(valueOf("sign(0)"), 0.0);
  EXPECT_TRUE(std::signbit(valueOf("sign(-0)")));
  EXPECT_TRUE(std::isnan(valueOf("sign(sqrt(-1))")));
}

TEST(Expr, Constants) {
  EXPECT_EQ(valueOf("pi"), kPi);
  EXPECT_EQ(valueOf("tau"), 2 * kPi);
  EXPECT_EQ(valueOf("e"), std::exp(1.0));
}

TEST(Expr, ConstantFolding) {
  const FieldLookup lookup = testLookup();
  const auto ops = [&](std::string_view source) {
    return exprOpCount(*compileExpr(source, lookup));
  };
  // Constant expressions fold to one copy of the value, bit-identical to evaluating it.
  EXPECT_EQ(ops("2 * pi + sin(1)"), 1u);
  EXPECT_EQ(valueOf("2 * pi + sin(1)"), 2 * kPi + std::sin(1.0));
  EXPECT_EQ(ops("length(vec3(1, 2, 2))"), 1u);
  EXPECT_EQ(valueOf("length(vec3(1, 2, 2))"), 3.0);
  EXPECT_EQ(ops("sqrt(-1)"), 1u);
  EXPECT_TRUE(std::isnan(valueOf("sqrt(-1)")));
  EXPECT_EQ(ops("1 / 0 > 1e308 ? 4 : 5"), 1u);
  EXPECT_EQ(valueOf("1 / 0 > 1e308 ? 4 : 5"), 4.0);
  EXPECT_EQ(ops("x"), 1u);
  EXPECT_EQ(ops("x * (1 + 2)"), 1u);
  EXPECT_EQ(ops("vec3(x, 1, 2).y"), 1u);  // the unused components cost nothing
  EXPECT_EQ(ops("sin(x) * cos(2)"), 2u);
  // Repeated subexpressions run once: r + r is 3 muls, 2 adds, sqrt, add.
  EXPECT_EQ(ops("r + r"), 7u);
  EXPECT_EQ(ops("length(p) * r"), 7u);
  EXPECT_EQ(ops("t * 2"), 2u);  // fill time, multiply
}

TEST(Expr, DependenciesAreTheFieldsRead) {
  const FieldLookup lookup = testLookup();
  EXPECT_EQ(compileExpr("warp + f * warp + noise", lookup)->dependencies(),
            (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(compileExpr("warp * 2", lookup)->dependencies(), (std::vector<int>{2}));
  EXPECT_TRUE(compileExpr("x + t + pi", lookup)->dependencies().empty());
  // No lookup at all: builtins still work.
  const TestBlock block;
  EXPECT_EQ(block.run(*compileExpr("x + 1", FieldLookup{}))[0], block.x(0) + 1);
}

TEST(Expr, Errors) {
  struct Case {
    const char* source;
    size_t offset;
    const char* message;
  };
  const char* const kVectorResult =
      "expression must be a number; got a vector — use length(...) or .x";
  const Case cases[] = {
      {"", 0, "empty expression"},
      {"   ", 3, "empty expression"},
      {"1 +", 3, "unexpected end of expression"},
      {"1 + * 2", 4, "expected an expression; got `*`"},
      {",", 0, "expected an expression; got `,`"},
      {"(1 + 2", 0, "`(` is never closed"},
      {"((1 + 2)", 0, "`(` is never closed"},
      {"(1 2)", 3, "expected `)`; got `2`"},
      {"1 + 2)", 5, "unmatched `)`"},
      {"1 2", 2, "expected an operator or the end of the expression; got `2`"},
      {"x y", 2, "expected an operator or the end of the expression; got `y`"},
      {"2 ^ 3", 2, "`^` is not an operator; use pow(a, b)"},
      {"x = 1", 2, "`=` is not an operator; did you mean `==`?"},
      {"x & y", 2, "`&` is not an operator; did you mean `&&`?"},
      {"x | y", 2, "`|` is not an operator; did you mean `||`?"},
      {"1 # 2", 2, "unexpected character `#`"},
      {"x + \xC3\xA9", 4, "unexpected character `\xC3\xA9`"},
      {"1e", 0, "malformed number `1e`: the exponent has no digits"},
      {"2 * 1e+", 4, "malformed number `1e+`: the exponent has no digits"},
      {"1e999", 0, "number `1e999` is out of range"},
      {"1 + noize", 4, "unknown name `noize` (did you mean `noise`?)"},
      {"pii", 0, "unknown name `pii` (did you mean `pi`?)"},
      {"banana", 0, "unknown name `banana`"},
      {"sinn(x)", 0, "unknown function `sinn` (did you mean `sin`?)"},
      {"2 * smoothstepp(0, 1, x)", 4,
       "unknown function `smoothstepp` (did you mean `smoothstep`?)"},
      {"sin", 0, "`sin` is a function; call it as sin(x)"},
      {"sin(1, 2)", 0, "sin(x) takes 1 argument; got 2"},
      {"1 + clamp(x, 0)", 4, "clamp(v, lo, hi) takes 3 arguments; got 2"},
      {"atan2()", 0, "atan2(y, x) takes 2 arguments; got 0"},
      {"sin(1", 3, "`(` is never closed"},
      {"sin(1 2)", 6, "expected `,` or `)`; got `2`"},
      {"length(x)", 0, "length(v) takes a vector; argument 1 is a number"},
      {"x + dot(p, 1)", 4, "dot(a, b) takes vectors; argument 2 is a number"},
      {"vec3(1, p, 2).x", 0, "vec3(a, b, c) takes numbers; argument 2 is a vector"},
      {"p", 0, kVectorResult},
      {"  p * 2", 2, kVectorResult},
      {"p.w", 1, "unknown component `.w`; use .x, .y or .z"},
      {"x.x", 1, "`.x` needs a vector; got a number"},
      {"p.", 2, "expected x, y or z after `.`; got the end of the expression"},
      {"p < 1", 2, "`<` needs numbers; got a vector"},
      {"x && p", 2, "`&&` needs numbers; got a vector"},
      {"!p", 0, "`!` needs a number; got a vector"},
      {"p ? 1 : 2", 2, "the condition of `?:` must be a number; got a vector"},
      {"x > 0 ? p : 1", 6,
       "both branches of `?:` must have the same type; got a vector and a number"},
      {"x ? 1", 5, "expected `:`; got the end of the expression"},
      {"x ? 1 , 2", 6, "expected `:`; got `,`"},
  };
  const FieldLookup lookup = testLookup();
  for (const Case& c : cases) {
    try {
      compileExpr(c.source, lookup);
      ADD_FAILURE() << "no error for `" << c.source << "`";
    } catch (const ExprError& e) {
      EXPECT_EQ(e.offset, c.offset) << "`" << c.source << "`: " << e.what();
      EXPECT_STREQ(e.what(), c.message) << "`" << c.source << "`";
    }
  }
}

TEST(Expr, EvaluationDoesNotAllocate) {
  const FieldNodePtr node =
      compileExpr("x > 0 ? length(p * warp) : smoothstep(0, 1, fract(r * t + f))", testLookup());
  const TestBlock block;
  block.run(*node);  // the first call on a thread sizes its scratch
  const size_t before = gAllocations.load();
  for (int i = 0; i < 10; ++i) block.run(*node);
  EXPECT_EQ(gAllocations.load(), before);
}

TEST(Expr, ThreadSafe) {
  const FieldLookup lookup = testLookup();
  // Two nodes with different register needs share each thread's scratch.
  const FieldNodePtr nodes[2] = {
      compileExpr("(1 + sin(8*x + f/0.2)) / 2 + length(p * t) - noise * r", lookup),
      compileExpr("x > 0 ? smoothstep(0, 1, fract(r * 3)) : dot(p, vec3(warp, 1, t))", lookup),
  };
  constexpr int kBlocks = 16;
  std::vector<TestBlock> blocks;
  std::vector<std::array<double, kBlockSize>> expected;
  for (int i = 0; i < kBlocks; ++i) {
    blocks.emplace_back(0.1 * i);
    expected.push_back(blocks.back().run(*nodes[i % 2]));
  }
  constexpr int kThreads = 8;
  std::vector<int> mismatches(kThreads, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int round = 0; round < 50; ++round) {
        const int i = (t * 7 + round * 3) % kBlocks;
        const auto out = blocks[i].run(*nodes[i % 2]);
        if (std::memcmp(out.data(), expected[i].data(), sizeof out) != 0) ++mismatches[t];
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (int t = 0; t < kThreads; ++t) EXPECT_EQ(mismatches[t], 0) << "thread " << t;
}

}  // namespace
}  // namespace vdbake::field
