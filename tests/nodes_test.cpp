// Node kinds through the registry: formulas, ranges, seeds, and the parameters' effects.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "field/registry.h"
#include "noise/noise.h"

namespace vdbake::field {
namespace {

/// A node of `kind` with its defaults, some parameters replaced.
FieldNodePtr makeNode(const std::string& kind, const std::vector<std::pair<std::string, ParamValue>>& set = {},
                      uint32_t seed = 0) {
  const NodeKind* k = findKind(kind);
  EXPECT_NE(k, nullptr) << kind;
  ParamValues v;
  for (const auto& p : k->params) v.set(p.name, p.defaultValue);
  for (const auto& [name, value] : set) v.set(name, value);
  BuildContext ctx;
  ctx.recipeSeed = seed;
  return k->factory(v, ctx);
}

BlockPositions randomBlock(double center, double spread, uint64_t seed) {
  BlockPositions p;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-spread, spread);
  for (size_t i = 0; i < kBlockSize; ++i) {
    p.x[i] = center + u(rng);
    p.y[i] = u(rng);
    p.z[i] = u(rng);
  }
  return p;
}

std::vector<double> run(const FieldNode& node, const BlockPositions& p) {
  std::vector<double> out(kBlockSize);
  node.evaluate(BlockContext(p, EvalSettings{}, nullptr), out.data());
  return out;
}

TEST(Registry, EveryKindHasDocumentedParameters) {
  for (const auto& k : registry()) {
    EXPECT_FALSE(k.doc.empty()) << k.name;
    EXPECT_FALSE(k.range.empty()) << k.name;
    for (const auto& p : k.params) EXPECT_FALSE(p.doc.empty()) << k.name << "." << p.name;
  }
}

TEST(Nodes, UnitRangeKindsStayInZeroOne) {
  for (const char* kind : {"stripes", "checker", "marble", "wood"}) {
    const auto node = makeNode(kind);
    for (uint64_t s = 0; s < 20; ++s)
      for (double v : run(*node, randomBlock(0, 5, s))) {
        ASSERT_GE(v, 0.0) << kind;
        ASSERT_LE(v, 1.0) << kind;
      }
  }
}

TEST(Nodes, FractalsStayWithinGainSumBound) {
  for (const char* kind : {"fbm", "turbulence"}) {
    for (double gain : {0.5, 0.9, 1.0}) {
      const auto node = makeNode(kind, {{"octaves", 8.0}, {"gain", gain}});
      double sum = 0, w = 1;
      for (int o = 0; o < 8; ++o, w *= gain) sum += w;
      const double bound = noise::kPerlinBound * sum;
      double peak = 0;
      for (uint64_t s = 0; s < 40; ++s)
        for (double v : run(*node, randomBlock(0, 10, s))) {
          ASSERT_LE(std::fabs(v), bound) << kind;
          if (std::string(kind) == "turbulence") {
            ASSERT_GE(v, 0.0);
          }
          peak = std::max(peak, std::fabs(v));
        }
      // Not degenerate. Independent octaves rarely line up, so the sum stays well inside the
      // worst case: compare with a tenth of it.
      EXPECT_GT(peak, 0.1 * bound) << kind << " gain " << gain;
    }
  }
}

TEST(Nodes, NormalizedFbmKeepsBasisRange) {
  const auto node = makeNode("fbm", {{"octaves", 6.0}, {"gain", 0.8}, {"normalize", true}});
  for (uint64_t s = 0; s < 20; ++s)
    for (double v : run(*node, randomBlock(0, 10, s))) ASSERT_LE(std::fabs(v), noise::kPerlinBound);
}

TEST(Nodes, LacunarityTwoIsNotZeroOnIntegerPoints) {
  // Unshifted octaves would all vanish on the lattice; the octave shift prevents it.
  const auto node = makeNode("fbm", {{"frequency", Vec3{1, 1, 1}}, {"lacunarity", 2.0}, {"octaves", 5.0}});
  BlockPositions p;
  for (size_t i = 0; i < kBlockSize; ++i) {
    p.x[i] = static_cast<double>(i % 8);
    p.y[i] = static_cast<double>((i / 8) % 8);
    p.z[i] = static_cast<double>(i / 64);
  }
  size_t zeros = 0;
  for (double v : run(*node, p)) zeros += v == 0.0;
  EXPECT_LT(zeros, 2u);
}

TEST(Nodes, MarbleIsTheLectureFormula) {
  const std::vector<std::pair<std::string, ParamValue>> f = {{"octaves", 5.0}, {"frequency", Vec3{3, 3, 3}}};
  auto params = f;
  params.push_back({"k1", 7.0});
  params.push_back({"w", 0.3});
  const auto marble = makeNode("marble", params, 11);
  const auto turb = makeNode("turbulence", f, 11);
  const BlockPositions p = randomBlock(0.3, 2, 5);
  const auto m = run(*marble, p), t = run(*turb, p);
  for (size_t i = 0; i < kBlockSize; ++i)
    ASSERT_NEAR(m[i], (1 + std::sin(7.0 * p.x[i] + t[i] / 0.3)) / 2, 1e-12);
}

TEST(Nodes, WoodIsTheLectureFormula) {
  const std::vector<std::pair<std::string, ParamValue>> f = {{"octaves", 3.0}};
  auto params = f;
  params.push_back({"ring_frequency", 1.0});
  params.push_back({"amplitude", 1.0});
  const auto wood = makeNode("wood", params);
  const auto fbm = makeNode("fbm", {{"octaves", 3.0}, {"frequency", Vec3{2, 2, 2}}});
  const BlockPositions p = randomBlock(0, 3, 9);
  const auto w = run(*wood, p), n = run(*fbm, p);
  for (size_t i = 0; i < kBlockSize; ++i)
    ASSERT_NEAR(w[i], (1 + std::sin(std::sqrt(p.x[i] * p.x[i] + p.y[i] * p.y[i]) + n[i])) / 2, 1e-12);
}

TEST(Nodes, StripesHardAndSmooth) {
  const auto hard = makeNode("stripes", {{"width", 0.5}});
  const auto smooth = makeNode("stripes", {{"width", 0.5}, {"smooth", true}});
  const BlockPositions p = randomBlock(0, 3, 2);
  const auto h = run(*hard, p), s = run(*smooth, p);
  const double pi = 3.14159265358979323846;
  for (size_t i = 0; i < kBlockSize; ++i) {
    EXPECT_EQ(h[i], std::sin(pi * p.x[i] / 0.5) > 0 ? 1.0 : 0.0);
    EXPECT_NEAR(s[i], (1 + std::sin(pi * p.x[i] / 0.5)) / 2, 1e-15);
  }
}

TEST(Nodes, CheckerParityIncludingNegativeCells) {
  const auto c3 = makeNode("checker", {{"size", 1.0}});
  const auto c2 = makeNode("checker", {{"size", 1.0}, {"dims", 2.0}});
  BlockPositions p;
  for (size_t i = 0; i < kBlockSize; ++i) {
    p.x[i] = -4.5 + static_cast<double>(i % 8);
    p.y[i] = -3.5 + static_cast<double>((i / 8) % 8);
    p.z[i] = -1e9 - 0.5 + static_cast<double>(i / 64);  // far cells too
  }
  const auto v3 = run(*c3, p), v2 = run(*c2, p);
  for (size_t i = 0; i < kBlockSize; ++i) {
    const long long a = std::llround(std::floor(p.x[i])), b = std::llround(std::floor(p.y[i])),
                    c = std::llround(std::floor(p.z[i]));
    EXPECT_EQ(v3[i], ((a + b + c) % 2 == 0) ? 1.0 : 0.0) << i;
    EXPECT_EQ(v2[i], ((a + b) % 2 == 0) ? 1.0 : 0.0) << i;
  }
}

TEST(Nodes, NoiseModes) {
  const BlockPositions p = randomBlock(0, 4, 3);
  const auto s = run(*makeNode("perlin"), p);
  const auto u = run(*makeNode("perlin", {{"mode", std::string("unsigned")}}), p);
  const auto a = run(*makeNode("perlin", {{"mode", std::string("abs")}}), p);
  for (size_t i = 0; i < kBlockSize; ++i) {
    EXPECT_NEAR(u[i], (s[i] + 1) / 2, 1e-7);
    EXPECT_NEAR(a[i], std::fabs(s[i]), 1e-7);
  }
}

TEST(Nodes, RecipeSeedAndNodeSeedChangeTheNoise) {
  const BlockPositions p = randomBlock(0, 4, 3);
  const auto a = run(*makeNode("fbm", {}, 1), p);
  const auto b = run(*makeNode("fbm", {}, 2), p);
  const auto c = run(*makeNode("fbm", {{"seed", 1.0}}, 1), p);
  const auto a2 = run(*makeNode("fbm", {}, 1), p);
  EXPECT_EQ(a, a2);
  EXPECT_NE(a, b);
  EXPECT_NE(a, c);
}

TEST(Nodes, ValueNoiseInterpolations) {
  const BlockPositions p = randomBlock(0, 4, 8);
  for (const char* interp : {"cell", "linear", "cubic"}) {
    const auto v = run(*makeNode("value_noise", {{"interpolation", std::string(interp)}}), p);
    const double bound = std::string(interp) == "cubic" ? 1.953125 : 1.0;
    for (double x : v) ASSERT_LE(std::fabs(x), bound) << interp;
  }
}

TEST(Nodes, WorleyFractalFadesAFractionalOctaveIn) {
  const BlockPositions p = randomBlock(0.3, 0.8, 11);
  const auto whole2 = run(*makeNode("worley_fractal", {{"octaves", 2.0}, {"gain", 1.5}}), p);
  const auto whole3 = run(*makeNode("worley_fractal", {{"octaves", 3.0}, {"gain", 1.5}}), p);
  const auto half = run(*makeNode("worley_fractal", {{"octaves", 2.5}, {"gain", 1.5}}), p);
  const auto justAbove = run(*makeNode("worley_fractal", {{"octaves", 2.0 + 1e-9}, {"gain", 1.5}}), p);
  for (size_t i = 0; i < kBlockSize; ++i) {
    // Octave 2 enters with half its weight gain^2: halfway between two and three octaves.
    ASSERT_NEAR(half[i], 0.5 * (whole2[i] + whole3[i]), 1e-12);
    ASSERT_NEAR(justAbove[i], whole2[i], 1e-8);  // continuous in the octave count
  }
  // normalize divides by the faded weights' sum: f1 stays within one layer's range.
  const auto normalized = run(*makeNode("worley_fractal", {{"octaves", 2.5}, {"gain", 1.5}, {"normalize", true}}), p);
  for (double v : normalized) {
    ASSERT_GE(v, 0.0);
    ASSERT_LE(v, 1.7321);
  }
}

TEST(Registry, GroupParametersHaveSoftRangesInsideTheirRanges) {
  for (const auto& k : registry())
    for (const auto& p : k.params) {
      if (!p.hasSoftRange()) continue;
      EXPECT_GE(p.softMin, p.min) << k.name << "." << p.name;
      EXPECT_LE(p.softMax, p.max) << k.name << "." << p.name;
    }
  const ParamSpec* frequency = findKind("fbm")->findParam("frequency");
  EXPECT_EQ(frequency->softMin, 0.1);
  EXPECT_EQ(frequency->softMax, 32);
  EXPECT_EQ(findKind("worley_fractal")->findParam("octaves")->softMax, 10);
}

TEST(Registry, WarpAndWorleyFractalShareTheFractalParameters) {
  // One declaration: the same range and type wherever the group is used.
  const ParamSpec* fbmGain = findKind("fbm")->findParam("gain");
  for (const char* kind : {"warp", "worley_fractal", "marble", "wood"}) {
    for (const char* name : {"gain", "octaves", "lacunarity", "frequency"}) {
      const ParamSpec* p = findKind(kind)->findParam(name);
      ASSERT_NE(p, nullptr) << kind << "." << name;
      const ParamSpec* ref = findKind("fbm")->findParam(name);
      EXPECT_EQ(p->type, ref->type) << kind << "." << name;
      EXPECT_EQ(p->max, ref->max) << kind << "." << name;
    }
    EXPECT_EQ(findKind(kind)->findParam("gain")->max, fbmGain->max);
  }
}

TEST(Params, AnUndeclaredNameIsAParamErrorNotACrash) {
  ParamValues v;
  v.set("octaves", 3.0);
  EXPECT_EQ(v.number("octaves"), 3.0);
  try {
    v.number("octavs");
    FAIL() << "read an undeclared parameter";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.param, "octavs");
  }
  EXPECT_THROW(v.string("octaves"), ParamError);  // declared as a number
  EXPECT_EQ(v.get(ParamKey<double>{"octaves"}), 3.0);
}

}  // namespace
}  // namespace vdbake::field
