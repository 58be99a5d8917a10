// Fractal sums and multifractals against Musgrave's formulas written out per point, their
// documented bounds, fractional octaves, and the warp and flame kinds.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "field/blackbody.h"
#include "field/fractal.h"
#include "field/octave_schedule.h"
#include "field/registry.h"
#include "recipe/recipe.h"

namespace vdbake::field {
namespace {

BlockPositions randomBlock(double spread, uint64_t seed) {
  BlockPositions p;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-spread, spread);
  for (size_t i = 0; i < kBlockSize; ++i) {
    p.x[i] = u(rng);
    p.y[i] = u(rng);
    p.z[i] = u(rng);
  }
  return p;
}

/// octave[o][i]: the shaped basis of octave o at point i.
std::vector<std::vector<double>> octaves(const FractalSpec& s, const BlockPositions& p, int count) {
  std::vector<std::vector<double>> n(count, std::vector<double>(kBlockSize));
  for (int o = 0; o < count; ++o) evaluateOctave(s, o, p, EvalSettings{}, n[o].data());
  return n;
}

std::vector<double> run(FractalKind kind, const FractalSpec& s, const BlockPositions& p,
                        const EvalSettings& settings = {}) {
  std::vector<double> out(kBlockSize);
  evaluateFractal(kind, s, p, settings, out.data());
  return out;
}

TEST(Fractal, BandLimitDropsOctavesAboveNyquist) {
  FractalSpec s;
  s.frequency = {4, 4, 4};
  s.octaves = 8;
  // Voxels 1/256 apart resolve up to 128 cycles per unit: 4 * 2^o < 128 keeps octaves 0..4 and
  // the limit log2(1 / (2 * 4 / 256)) + 1 = 6.
  EXPECT_DOUBLE_EQ(bandLimitedOctaves(s, 1.0 / 256), 6.0);
  EXPECT_DOUBLE_EQ(bandLimitedOctaves(s, 0.0), 8.0);        // no band limit
  EXPECT_DOUBLE_EQ(bandLimitedOctaves(s, 1e-9), 8.0);       // fine spacing keeps them all
  EXPECT_DOUBLE_EQ(bandLimitedOctaves(s, 1.0), 0.0);        // coarser than every octave
  EXPECT_NEAR(bandLimitedOctaves(s, 1.0 / 300), 6.2288, 1e-3);  // the fraction fades the last
  // Band limiting evaluates the sum with the limited octave count.
  const BlockPositions p = randomBlock(2, 30);
  EvalSettings bandLimited;
  bandLimited.bandLimitSpacing = 1.0 / 256;
  FractalSpec six = s;
  six.octaves = 6;
  std::vector<double> limited(kBlockSize), direct(kBlockSize);
  evaluateFractal(FractalKind::kFbm, s, p, bandLimited, limited.data());
  evaluateFractal(FractalKind::kFbm, six, p, EvalSettings{}, direct.data());
  EXPECT_EQ(limited, direct);
}

TEST(Fractal, FbmIsTheWeightedOctaveSumWithFractionalLastOctave) {
  FractalSpec s;
  s.octaves = 3.25;
  s.gain = 0.6;
  const BlockPositions p = randomBlock(3, 1);
  const auto n = octaves(s, p, 4);
  const auto v = run(FractalKind::kFbm, s, p);
  for (size_t i = 0; i < kBlockSize; ++i)
    ASSERT_NEAR(v[i], n[0][i] + 0.6 * n[1][i] + 0.36 * n[2][i] + 0.25 * 0.216 * n[3][i], 1e-12);
}

TEST(OctaveSchedule, CountFadeAndWeights) {
  FractalSpec s;
  s.octaves = 3.25;
  s.gain = 0.6;
  s.lacunarity = 2.5;
  s.H = 0.5;
  const OctaveSchedule a(s);
  EXPECT_EQ(a.count(), 4);
  EXPECT_EQ(a.whole(), 3);
  EXPECT_DOUBLE_EQ(a.fraction(), 0.25);
  EXPECT_EQ(a.fade(2), 1.0);
  EXPECT_EQ(a.fade(3), 0.25);
  EXPECT_DOUBLE_EQ(a.fbmWeight(2), 0.36);
  EXPECT_DOUBLE_EQ(a.fbmWeight(3), 0.25 * 0.216);  // the faded octave's weight carries the fade
  EXPECT_EQ(a.spectralWeight(0), 1.0);
  EXPECT_DOUBLE_EQ(a.spectralWeight(3), std::pow(2.5, -1.5));  // unfaded, lacunarity^(-H o)
  s.useH = true;
  EXPECT_DOUBLE_EQ(OctaveSchedule(s).fbmWeight(2), std::pow(2.5, -1.0));  // H replaces gain
  s.octaves = 3;
  EXPECT_EQ(OctaveSchedule(s).count(), 3);  // whole octaves: no faded one
  s.octaves = 0;
  EXPECT_EQ(OctaveSchedule(s).count(), 0);
  // The transforms scale by lacunarity^o and reseed per octave.
  const OctaveSchedule b(s);
  EXPECT_DOUBLE_EQ(b.transform(2, 0).scale[0], s.frequency[0] * 6.25);
  EXPECT_NE(b.transform(1, 0).seed, b.transform(0, 0).seed);
}

TEST(OctaveSchedule, GradientBoundHoldsWithFractionalOctavesAndSteepGain) {
  // The bound sums the same faded weights the gradient does; with gain 1.5 the finest octave
  // dominates, so a bound that dropped or mis-weighted an octave would fail here.
  const NodeKind* k = findKind("noise_gradient");
  ParamValues v;
  for (const auto& p : k->params)
    if (!p.optional) v.set(p.name, p.defaultValue);
  v.set("octaves", 2.5);
  v.set("gain", 1.5);
  const FieldNodePtr node = k->factory(v, BuildContext());
  BoundsContext box{{-1, -1, -1}, {1, 1, 1}};
  const Interval r = node->bounds(box);
  std::vector<double> out(kBlockSize);
  for (uint64_t seed = 0; seed < 8; ++seed) {
    const BlockPositions p = randomBlock(1, 100 + seed);
    node->evaluate(BlockContext(p, EvalSettings{}, nullptr), out.data());
    for (double g : out) {
      ASSERT_GE(g, r.lo);
      ASSERT_LE(g, r.hi);
    }
  }
  // 2.5 octaves weigh 1 + 1.5 * 2 + 0.5 * 2.25 * 4 (weight times frequency ratio): tighter
  // than the ceil(octaves) sum 1 + 3 + 9 the schedule replaced.
  v.set("octaves", 3.0);
  EXPECT_LT(r.hi, k->factory(v, BuildContext())->bounds(box).hi);
}

TEST(Fractal, FbmFromHEqualsGainOfLacunarityToMinusH) {
  FractalSpec a, b;
  a.useH = true;
  a.H = 0.8;
  a.lacunarity = 2.1;
  b.lacunarity = 2.1;
  b.gain = std::pow(2.1, -0.8);
  const BlockPositions p = randomBlock(3, 2);
  const auto va = run(FractalKind::kFbm, a, p), vb = run(FractalKind::kFbm, b, p);
  for (size_t i = 0; i < kBlockSize; ++i) ASSERT_NEAR(va[i], vb[i], 1e-12);
}

TEST(Fractal, OctaveCountIsContinuous) {
  const BlockPositions p = randomBlock(3, 3);
  FractalSpec s;
  s.octaves = 3.0;
  const auto at3 = run(FractalKind::kFbm, s, p);
  s.octaves = 3.0 + 1e-9;
  const auto above = run(FractalKind::kFbm, s, p);
  for (size_t i = 0; i < kBlockSize; ++i) ASSERT_NEAR(at3[i], above[i], 1e-8);
}

TEST(Fractal, MusgraveFormulasPerPoint) {
  FractalSpec s;
  s.octaves = 5;
  s.H = 0.7;
  s.lacunarity = 1.97;
  s.offset = 0.8;
  s.gain = 1.6;
  const BlockPositions p = randomBlock(2, 4);
  const auto n = octaves(s, p, 5);
  const double pwHL = std::pow(s.lacunarity, -s.H);
  const auto multi = run(FractalKind::kMultifractal, s, p);
  const auto hetero = run(FractalKind::kHeteroTerrain, s, p);
  const auto hybrid = run(FractalKind::kHybrid, s, p);
  const auto ridged = run(FractalKind::kRidged, s, p);
  for (size_t i = 0; i < kBlockSize; ++i) {
    double m = 1, pwr = 1;
    for (int o = 0; o < 5; ++o, pwr *= pwHL) m *= pwr * n[o][i] + s.offset;
    EXPECT_NEAR(multi[i], m, 1e-12);

    double h = s.offset + n[0][i];
    pwr = pwHL;
    for (int o = 1; o < 5; ++o, pwr *= pwHL) h += (n[o][i] + s.offset) * pwr * h;
    EXPECT_NEAR(hetero[i], h, 1e-12);

    double y = 0, weight = 1;
    pwr = 1;
    for (int o = 0; weight > 0.001 && o < 5; ++o) {
      weight = std::min(weight, 1.0);
      const double signal = (n[o][i] + s.offset) * pwr;
      pwr *= pwHL;
      y += weight * signal;
      weight *= s.gain * signal;
    }
    EXPECT_NEAR(hybrid[i], y, 1e-12);

    double signal = (s.offset - std::fabs(n[0][i])) * (s.offset - std::fabs(n[0][i]));
    double r = signal;
    pwr = pwHL;
    for (int o = 1; o < 5; ++o, pwr *= pwHL) {
      const double w = std::clamp(signal * s.gain, 0.0, 1.0);
      signal = (s.offset - std::fabs(n[o][i])) * (s.offset - std::fabs(n[o][i])) * w;
      r += signal * pwr;
    }
    EXPECT_NEAR(ridged[i], r, 1e-12);
  }
}

TEST(Fractal, EveryKindStaysInItsInterval) {
  const FractalKind kinds[] = {FractalKind::kFbm, FractalKind::kMultifractal, FractalKind::kHeteroTerrain,
                               FractalKind::kHybrid, FractalKind::kRidged};
  for (FractalKind kind : kinds)
    for (BasisShape shape : {BasisShape::kSigned, BasisShape::kAbs, BasisShape::kRidge})
      for (double octaves : {1.0, 2.5, 6.0}) {
        FractalSpec s;
        s.shape = shape;
        s.octaves = octaves;
        s.offset = 0.9;
        s.gain = 1.5;
        s.H = 0.5;
        const Interval r = fractalRange(kind, s);
        for (uint64_t seed = 0; seed < 10; ++seed)
          for (double v : run(kind, s, randomBlock(4, seed))) {
            ASSERT_GE(v, r.lo) << static_cast<int>(kind);
            ASSERT_LE(v, r.hi) << static_cast<int>(kind);
          }
      }
}

TEST(Fractal, FbmIntervalIsTight) {
  // Sampled extremes reach a good part of the fBm interval (it is exact for one octave).
  FractalSpec s;
  s.octaves = 1;
  double peak = 0;
  for (uint64_t seed = 0; seed < 200; ++seed)
    for (double v : run(FractalKind::kFbm, s, randomBlock(50, seed))) peak = std::max(peak, std::fabs(v));
  EXPECT_GT(peak, 0.85 * fractalRange(FractalKind::kFbm, s).hi);
}

TEST(Fractal, VelocityMovesThePatternWithTime) {
  FractalSpec s;
  s.velocity = {0, 0, 0.5};
  BlockPositions p = randomBlock(2, 5), later = p;
  EvalSettings twoSeconds;
  twoSeconds.time = 2.0;
  for (size_t i = 0; i < kBlockSize; ++i) later.z[i] = p.z[i] + 1.0;  // moved 0.5 * 2 upward
  const auto a = run(FractalKind::kFbm, s, p), b = run(FractalKind::kFbm, s, later, twoSeconds);
  for (size_t i = 0; i < kBlockSize; ++i) ASSERT_NEAR(a[i], b[i], 1e-5);
}

// ---- through recipes: warp, flame -----------------------------------------------------------

const std::string kHead = "[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\nresolution = 8\n";

/// Evaluates field `name` of a recipe on a block.
std::vector<double> fieldValues(const std::string& recipe, const std::string& name, const BlockPositions& p,
                                const EvalSettings& settings = {}) {
  const Recipe r = parseRecipe(recipe, "w.toml", {});
  ProgramScratch scratch;
  std::vector<double> out(kBlockSize);
  for (size_t i = 0; i < r.program->fieldCount(); ++i)
    if (r.program->name(static_cast<int>(i)) == name) {
      r.program->evaluateField(static_cast<int>(i), p, settings, scratch, out.data());
      return out;
    }
  ADD_FAILURE() << "no field " << name;
  return {};
}

TEST(Warp, ConstantVectorFieldsShiftTheSource) {
  const std::string recipe = kHead + R"(
[fields.n]
type = "fbm"
[fields.half]
type = "constant"
value = 0.5
[fields.zero]
type = "constant"
value = 0.0
[fields.w]
type = "warp"
source = "n"
amplitude = 0.2
vector_x = "half"
vector_y = "zero"
vector_z = "zero"
[fields.ww]
type = "warp"
source = "w"
amplitude = 0.4
vector_x = "zero"
vector_y = "half"
vector_z = "zero"
[grids.density]
field = "ww"
)";
  BlockPositions p = randomBlock(1, 6), shifted = p, both = p;
  for (size_t i = 0; i < kBlockSize; ++i) {
    shifted.x[i] += 0.1;
    both.x[i] += 0.1;
    both.y[i] += 0.2;
  }
  const auto w = fieldValues(recipe, "w", p), n = fieldValues(recipe, "n", shifted);
  for (size_t i = 0; i < kBlockSize; ++i) ASSERT_DOUBLE_EQ(w[i], n[i]);
  // A warp of a warp: the shifts add up.
  const auto ww = fieldValues(recipe, "ww", p), nn = fieldValues(recipe, "n", both);
  for (size_t i = 0; i < kBlockSize; ++i) ASSERT_NEAR(ww[i], nn[i], 1e-15);
}

TEST(Warp, ZeroAmplitudeIsTheSourceAndFbmWarpChangesIt) {
  const std::string recipe = kHead + R"(
[fields.n]
type = "perlin"
[fields.still]
type = "warp"
source = "n"
amplitude = 0
[fields.moved]
type = "warp"
source = "n"
amplitude = 0.3
[grids.density]
field = "moved"
[grids.temperature]
field = "still"
)";
  const BlockPositions p = randomBlock(1, 7);
  const auto n = fieldValues(recipe, "n", p), still = fieldValues(recipe, "still", p),
             moved = fieldValues(recipe, "moved", p);
  EXPECT_EQ(n, still);
  size_t differ = 0;
  for (size_t i = 0; i < kBlockSize; ++i) differ += std::fabs(n[i] - moved[i]) > 1e-3;
  EXPECT_GT(differ, kBlockSize / 2);
}

TEST(Warp, CycleThroughTheSourceIsAnError) {
  const std::string recipe = kHead + R"(
[fields.a]
type = "warp"
source = "b"
[fields.b]
type = "expr"
expr = "a + 1"
[grids.density]
field = "b"
)";
  EXPECT_THROW(parseRecipe(recipe, "w.toml", {}), RecipeError);
  try {
    parseRecipe(kHead + "[fields.a]\ntype = \"warp\"\nsource = \"nosie\"\n[fields.noise]\ntype = \"perlin\"\n"
                        "[grids.density]\nfield = \"a\"\n", "w.toml", {});
    FAIL();
  } catch (const RecipeError& e) {
    EXPECT_NE(std::string(e.what()).find("w.toml:7:10: fields.a.source: no field `nosie` (did you mean `noise`?)"),
              std::string::npos) << e.what();
  }
}

TEST(Flame, InUnitRangeEmptyOutsideItsHeightAndAnimated) {
  const std::string recipe = kHead + "[fields.f]\ntype = \"flame\"\nbase = [0, 0, 0.2]\nheight = 1.0\n[grids.density]\nfield = \"f\"\n";
  BlockPositions p = randomBlock(0.7, 8);
  for (size_t i = 0; i < kBlockSize; ++i) p.z[i] += 0.7;  // z in [0, 1.4]: below, in and above
  const auto a = fieldValues(recipe, "f", p);
  size_t lit = 0;
  for (size_t i = 0; i < kBlockSize; ++i) {
    ASSERT_GE(a[i], 0.0);
    ASSERT_LE(a[i], 1.0);
    if (p.z[i] < 0.2 || p.z[i] > 1.2) {
      ASSERT_EQ(a[i], 0.0);
    }
    lit += a[i] > 0;
  }
  EXPECT_GT(lit, 20u);
  EvalSettings later;
  later.time = 0.5;
  const auto b = fieldValues(recipe, "f", p, later);
  EXPECT_NE(a, b);
}

TEST(Blackbody, WhiteNearD65RedWhenCool) {
  const Rgb hot = blackbodyColor(6500);
  for (float c : hot) EXPECT_GT(c, 0.85f);
  const Rgb cool = blackbodyColor(1500);
  EXPECT_EQ(cool[0], 1.0f);
  EXPECT_LT(cool[1], 0.5f);
  EXPECT_LT(cool[2], cool[1]);
  // Blue rises monotonically with temperature up to white.
  float last = 0;
  for (double k = 1000; k <= 6500; k += 250) {
    EXPECT_GE(blackbodyColor(k)[2], last);
    last = blackbodyColor(k)[2];
  }
}

}  // namespace
}  // namespace vdbake::field

namespace vdbake::field {
namespace {

/// A field of a recipe evaluated at arbitrary positions.
struct RecipeField {
  Recipe recipe;
  int index = -1;
  RecipeField(const std::string& text, const std::string& name) : recipe(parseRecipe(text, "v.toml", {})) {
    for (size_t i = 0; i < recipe.program->fieldCount(); ++i)
      if (recipe.program->name(static_cast<int>(i)) == name) index = static_cast<int>(i);
  }
  std::vector<double> at(const BlockPositions& p, double time = 0) const {
    ProgramScratch scratch;
    std::vector<double> out(kBlockSize);
    EvalSettings settings;
    settings.time = time;
    recipe.program->evaluateField(index, p, settings, scratch, out.data());
    return out;
  }
};

BlockPositions offsetBlock(const BlockPositions& p, int axis, double h) {
  BlockPositions q = p;
  double* c[3] = {q.x, q.y, q.z};
  for (size_t i = 0; i < kBlockSize; ++i) c[axis][i] += h;
  return q;
}

TEST(VectorNoise, GradientMatchesFiniteDifferences) {
  const std::string head = kHead + "[fields.n]\ntype = \"fbm\"\nbasis = \"simplex\"\noctaves = 3\nfrequency = 2\n";
  const RecipeField fbm(head + "[grids.density]\nfield = \"n\"\n", "n");
  const BlockPositions p = randomBlock(1, 21);
  // Float kernels: h small enough for the curvature, large enough for float rounding.
  const double h = 1e-3;
  for (int axis = 0; axis < 3; ++axis) {
    const std::string name = std::string("d") + "xyz"[axis];
    const RecipeField grad(head + "[fields." + name + "]\ntype = \"noise_gradient\"\nbasis = \"simplex\"\noctaves = 3\n"
                           "frequency = 2\ncomponent = \"" + "xyz"[axis] + "\"\n[grids.density]\nfield = \"" + name + "\"\n", name);
    const auto g = grad.at(p), plus = fbm.at(offsetBlock(p, axis, h)), minus = fbm.at(offsetBlock(p, axis, -h));
    for (size_t i = 0; i < kBlockSize; ++i)
      ASSERT_NEAR(g[i], (plus[i] - minus[i]) / (2 * h), 5e-3 * std::max(1.0, std::fabs(g[i]))) << axis;
  }
}

TEST(VectorNoise, CurlIsDivergenceFree) {
  std::string text = kHead;
  for (const char* c : {"x", "y", "z"})
    text += std::string("[fields.v") + c + "]\ntype = \"curl_noise\"\nbasis = \"perlin\"\ncomponent = \"" + c + "\"\n";
  text += "[grids.velocity]\nfields = [\"vx\", \"vy\", \"vz\"]\n";
  const RecipeField vx(text, "vx"), vy(text, "vy"), vz(text, "vz");
  const BlockPositions p = randomBlock(1, 22);
  const double h = 1e-4;
  double divergence = 0, scale = 0;
  const RecipeField* comp[3] = {&vx, &vy, &vz};
  std::vector<double> div(kBlockSize, 0.0);
  for (int a = 0; a < 3; ++a) {
    const auto plus = comp[a]->at(offsetBlock(p, a, h)), minus = comp[a]->at(offsetBlock(p, a, -h));
    for (size_t i = 0; i < kBlockSize; ++i) {
      const double d = (plus[i] - minus[i]) / (2 * h);
      div[i] += d;
      scale = std::max(scale, std::fabs(d));
    }
  }
  for (double d : div) divergence = std::max(divergence, std::fabs(d));
  // Each term is of order `scale`; their sum cancels to float and finite-difference precision.
  EXPECT_GT(scale, 1.0);
  EXPECT_LT(divergence, 2e-3 * scale) << "scale " << scale;
}

TEST(PeriodicNoise, OppositeFacesOfAWholePeriodMatch) {
  // frequency 4 over a domain of 1: period 4 cells repeats every world unit.
  for (const char* basis : {"perlin", "value_cubic", "worley_f1"}) {
    const RecipeField f(kHead + "[fields.n]\ntype = \"fbm\"\nbasis = \"" + basis +
                            "\"\nfrequency = 4\nperiod = 4\noctaves = 3\n[grids.density]\nfield = \"n\"\n", "n");
    const BlockPositions p = randomBlock(1, 23);
    for (int axis = 0; axis < 3; ++axis) {
      const auto a = f.at(p), b = f.at(offsetBlock(p, axis, 1.0)), c = f.at(offsetBlock(p, axis, -3.0));
      for (size_t i = 0; i < kBlockSize; ++i) {
        ASSERT_NEAR(a[i], b[i], 1e-5) << basis << " axis " << axis;
        ASSERT_NEAR(a[i], c[i], 1e-5) << basis << " axis " << axis;
      }
    }
  }
}

TEST(PeriodicNoise, RefusedWhereItCannotTile) {
  auto error = [](const std::string& body) {
    try {
      parseRecipe(kHead + "[fields.n]\n" + body + "[grids.density]\nfield = \"n\"\n", "p.toml", {});
    } catch (const RecipeError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("type = \"fbm\"\nbasis = \"simplex\"\nperiod = 4\n").find("p.toml:8:10: fields.n.period: simplex"),
            std::string::npos);
  EXPECT_NE(error("type = \"fbm\"\nperiod = 4\nlacunarity = 2.5\n").find("fields.n.lacunarity: a periodic fractal"),
            std::string::npos);
  EXPECT_NE(error("type = \"fbm\"\nperiod = 4.5\n").find("whole numbers"), std::string::npos);
  EXPECT_NE(error("type = \"fbm\"\nbasis = \"value_linear\"\nevolve = 1\n").find("only perlin and simplex"),
            std::string::npos);
}

TEST(EvolvingNoise, ChangesInPlaceContinuously) {
  const RecipeField f(kHead + "[fields.n]\ntype = \"fbm\"\nbasis = \"simplex\"\nevolve = 1.5\n[grids.density]\nfield = \"n\"\n", "n");
  BlockPositions p = randomBlock(1, 24);
  const auto a = f.at(p), b = f.at(p, 1e-4), c = f.at(p, 2.0);
  double small = 0, big = 0;
  for (size_t i = 0; i < kBlockSize; ++i) {
    small = std::max(small, std::fabs(a[i] - b[i]));
    big = std::max(big, std::fabs(a[i] - c[i]));
  }
  EXPECT_LT(small, 5e-3);  // continuous in time
  EXPECT_GT(big, 0.2);     // and it does change
}

}  // namespace
}  // namespace vdbake::field
