// Every node kind's bounds hold: values sampled anywhere in a box (random points, corners,
// face centres) never leave the interval the node reports for that box.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "field/registry.h"
#include "recipe/recipe.h"

namespace vdbake::field {
namespace {

struct Box {
  double lo[3], hi[3];
};

/// Points inside the box: its 8 corners, its centre, then uniform random ones.
BlockPositions samplesIn(const Box& b, std::mt19937_64& rng) {
  BlockPositions p;
  std::uniform_real_distribution<double> u(0, 1);
  for (size_t i = 0; i < kBlockSize; ++i) {
    double* c[3] = {p.x, p.y, p.z};
    for (int a = 0; a < 3; ++a) {
      double t = i < 8 ? ((i >> a) & 1) : i == 8 ? 0.5 : u(rng);
      c[a][i] = b.lo[a] + t * (b.hi[a] - b.lo[a]);
    }
  }
  return p;
}

/// Random boxes: tiny to huge, straddling 0 or not, far away.
Box randomBox(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  const double sizes[] = {1e-4, 0.01, 0.1, 0.5, 2, 20};
  const double centers[] = {0, 0.3, 3, 1e6};
  const double size = sizes[rng() % 6], center = centers[rng() % 4];
  Box b;
  for (int a = 0; a < 3; ++a) {
    const double c = center * u(rng) + u(rng);
    b.lo[a] = c - size * (0.5 + 0.5 * std::fabs(u(rng)));
    b.hi[a] = c + size * (0.5 + 0.5 * std::fabs(u(rng)));
  }
  return b;
}

void expectBoundsHold(const FieldNode& node, const std::string& what, int boxes = 300) {
  std::mt19937_64 rng(42);
  std::vector<double> out(kBlockSize);
  for (int k = 0; k < boxes; ++k) {
    const Box b = randomBox(rng);
    const double time = (k % 3) * 0.7;
    BoundsContext ctx;
    for (int a = 0; a < 3; ++a) {
      ctx.lo[a] = b.lo[a];
      ctx.hi[a] = b.hi[a];
    }
    ctx.time = time;
    const Interval r = node.bounds(ctx);
    const BlockPositions p = samplesIn(b, rng);
    EvalSettings settings;
    settings.time = time;
    node.evaluate(BlockContext(p, settings, nullptr), out.data());
    for (size_t i = 0; i < kBlockSize; ++i) {
      const double v = std::isfinite(out[i]) ? out[i] : 0.0;  // the grid's NaN policy
      // Float kernels round; the baker culls with a 1e-5 margin, so that is the tolerance.
      ASSERT_GE(v, r.lo - 1e-5 * std::max(1.0, std::fabs(r.lo))) << what << " box " << k;
      ASSERT_LE(v, r.hi + 1e-5 * std::max(1.0, std::fabs(r.hi))) << what << " box " << k;
    }
  }
}

FieldNodePtr makeDefault(const NodeKind& k, const std::vector<std::pair<std::string, ParamValue>>& set = {}) {
  ParamValues v;
  for (const auto& p : k.params)
    if (!p.optional) v.set(p.name, p.defaultValue);
  for (const auto& [n, value] : set) v.set(n, value);
  BuildContext ctx;
  ctx.recipeSeed = 9;
  return k.factory(v, ctx);
}

TEST(Bounds, EveryStandaloneKindHoldsItsBounds) {
  for (const auto& k : registry()) {
    if (k.name == "expr" || k.name == "warp") continue;  // need other fields: tested through recipes
    expectBoundsHold(*makeDefault(k), k.name);
  }
}

TEST(Bounds, VariantsHoldTheirBounds) {
  const std::vector<std::pair<std::string, std::vector<std::pair<std::string, ParamValue>>>> variants = {
      {"stripes", {{"smooth", true}, {"width", 0.05}}},
      {"checker", {{"dims", 2.0}, {"size", 0.01}}},
      {"fbm", {{"basis", std::string("worley_f1")}, {"basis_mode", std::string("ridge")}, {"octaves", 3.5}}},
      {"fbm", {{"basis", std::string("simplex")}, {"evolve", 2.0}, {"gain", 1.5}}},
      {"hybrid_multifractal", {{"basis_mode", std::string("ridge")}, {"offset", -0.5}}},
      {"ridged_multifractal", {{"offset", 3.0}, {"gain", 8.0}}},
      {"hetero_terrain", {{"basis", std::string("value_cubic")}, {"H", -1.0}}},
      {"multifractal", {{"basis", std::string("worley_f1_squared")}, {"offset", 0.0}}},
      {"marble", {{"k1", 40.0}, {"w", 0.01}}},
      {"wood", {{"ring_frequency", 400.0}, {"center", Vec3{0.3, -0.2, 0}}}},
      {"flame", {{"rim", 0.2}, {"noise_amount", 3.0}}},
      {"curl_noise", {{"basis", std::string("simplex")}, {"octaves", 4.0}, {"component", std::string("z")}}},
      {"worley", {{"output", std::string("f2_minus_f1")}}},
      {"worley_fractal", {{"octaves", 2.5}, {"gain", 1.8}, {"output", std::string("f2")}}},
      {"worley_fractal", {{"octaves", 1.3}, {"gain", 0.0}, {"normalize", true}}},
      {"noise_gradient", {{"octaves", 2.5}, {"gain", 1.5}, {"component", std::string("y")}}},
      {"shape", {{"shape", std::string("box")}, {"size", Vec3{0.3, 1.0, 0.2}}, {"falloff", 0.3}}},
      {"shape", {{"shape", std::string("ellipsoid")}, {"size", Vec3{0.3, 1.0, 0.2}}}},
      {"shape", {{"shape", std::string("cylinder")}, {"axis", std::string("x")}, {"falloff", 0.0}}},
  };
  for (const auto& [kind, set] : variants) expectBoundsHold(*makeDefault(*findKind(kind), set), kind);
}

TEST(Bounds, TightWhereTheAnswerIsKnown) {
  BoundsContext box{{0.1, 0.1, 0.1}, {0.2, 0.2, 0.2}};
  EXPECT_EQ(makeDefault(*findKind("constant"), {{"value", 3.0}})->bounds(box).hi, 3.0);
  // A box inside one checker cell is a single value.
  const Interval c = makeDefault(*findKind("checker"), {{"size", 1.0}})->bounds(box);
  EXPECT_EQ(c.lo, c.hi);
  // Below the flame's base, or far beside it, the flame is provably 0.
  BoundsContext below{{-0.1, -0.1, -1.0}, {0.1, 0.1, -0.5}};
  EXPECT_EQ(makeDefault(*findKind("flame"))->bounds(below).hi, 0.0);
  BoundsContext beside{{3.0, 3.0, 0.5}, {3.5, 3.5, 0.6}};
  EXPECT_EQ(makeDefault(*findKind("flame"))->bounds(beside).hi, 0.0);
  // A mask is 1 well inside and 0 well outside.
  EXPECT_EQ(makeDefault(*findKind("shape"))->bounds(box).lo, 1.0);
  EXPECT_EQ(makeDefault(*findKind("shape"))->bounds(beside).hi, 0.0);
}

}  // namespace
}  // namespace vdbake::field
