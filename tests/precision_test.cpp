// The evaluation-precision lever (noise/precision.h): the double path is the reference kernels
// bit for bit, the float path is the SIMD kernels bit for bit, the two agree within the
// documented tolerance, and every noise-bearing node kind really switches (its sources too).

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "field/fractal.h"
#include "noise/precision.h"
#include "recipe/recipe.h"

namespace vdbake {
namespace {

using noise::Precision;

struct Cloud {
  std::vector<double> x, y, z, w;
  explicit Cloud(size_t n, double spread = 20.0, uint64_t seed = 3) : x(n), y(n), z(n), w(n) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-spread, spread);
    for (size_t i = 0; i < n; ++i) {
      x[i] = u(rng);
      y[i] = u(rng);
      z[i] = u(rng);
      w[i] = u(rng);
    }
  }
};

/// max |a - b| and whether a and b differ anywhere.
double maxDiff(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = 0;
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::fabs(a[i] - b[i]));
  return worst;
}

TEST(PrecisionKernels, DoubleIsTheReferenceAndFloatTheSimdKernelBitForBit) {
  const size_t n = 1000;  // not a multiple of the chunk: the tail goes through scratch
  const Cloud c(n);
  noise::NoiseTransform xf;
  xf.seed = 11;
  xf.scale[1] = 1.7;
  xf.offset[2] = 0.25;
  for (noise::Basis b : {noise::Basis::kPerlin, noise::Basis::kSimplex, noise::Basis::kValueCell,
                         noise::Basis::kValueLinear, noise::Basis::kValueCubic}) {
    std::vector<double> f(n), d(n);
    std::vector<float> simd(n);
    noise::evaluate(Precision::kFloat, b, c.x.data(), c.y.data(), c.z.data(), n, xf, f.data());
    noise::evaluate(Precision::kDouble, b, c.x.data(), c.y.data(), c.z.data(), n, xf, d.data());
    noise::evaluate(b, c.x.data(), c.y.data(), c.z.data(), n, xf, simd.data());
    for (size_t i = 0; i < n; ++i) {
      ASSERT_EQ(f[i], static_cast<double>(simd[i])) << noise::basisName(b);
      ASSERT_EQ(d[i], noise::evaluateReference(b, c.x[i], c.y[i], c.z[i], xf)) << noise::basisName(b);
    }
    const double diff = maxDiff(f, d);
    EXPECT_LE(diff, noise::kFloatKernelTolerance) << noise::basisName(b);
    // Float rounding shows somewhere (value cell noise is exactly representable: no rounding).
    if (b != noise::Basis::kValueCell) {
      EXPECT_GT(diff, 0.0) << noise::basisName(b);
    }
  }
}

TEST(PrecisionKernels, FourDimensionalAndGradientsToo) {
  const size_t n = 700;
  const Cloud c(n);
  noise::NoiseTransform4 xf4;
  xf4.seed = 5;
  for (noise::Basis4 b : {noise::Basis4::kPerlin, noise::Basis4::kSimplex}) {
    std::vector<double> f(n), d(n);
    noise::evaluate4(Precision::kFloat, b, c.x.data(), c.y.data(), c.z.data(), c.w.data(), n, xf4, f.data());
    noise::evaluate4(Precision::kDouble, b, c.x.data(), c.y.data(), c.z.data(), c.w.data(), n, xf4, d.data());
    for (size_t i = 0; i < n; ++i) ASSERT_EQ(d[i], noise::evaluate4Reference(b, c.x[i], c.y[i], c.z[i], c.w[i], xf4));
    EXPECT_LE(maxDiff(f, d), noise::kFloatKernelTolerance);
    EXPECT_GT(maxDiff(f, d), 0.0);
    std::vector<double> v(n), g[4] = {std::vector<double>(n), std::vector<double>(n), std::vector<double>(n),
                                      std::vector<double>(n)};
    double* const gp[4] = {g[0].data(), g[1].data(), g[2].data(), g[3].data()};
    noise::evaluate4Gradient(Precision::kDouble, b, c.x.data(), c.y.data(), c.z.data(), c.w.data(), n, xf4, v.data(), gp);
    for (size_t i = 0; i < n; ++i) {
      const noise::NoiseSample4 s = noise::evaluate4GradientReference(b, c.x[i], c.y[i], c.z[i], c.w[i], xf4);
      ASSERT_EQ(v[i], s.value);
      for (int a = 0; a < 4; ++a) ASSERT_EQ(g[a][i], s.d[a]);
    }
  }
  noise::NoiseTransform xf;
  for (noise::Basis b : {noise::Basis::kPerlin, noise::Basis::kSimplex, noise::Basis::kValueCubic}) {
    std::vector<double> vf(n), vd(n), gf[3], gd[3];
    for (int a = 0; a < 3; ++a) gf[a].resize(n), gd[a].resize(n);
    double* const pf[3] = {gf[0].data(), gf[1].data(), gf[2].data()};
    double* const pd[3] = {gd[0].data(), gd[1].data(), gd[2].data()};
    noise::evaluateGradient(Precision::kFloat, b, c.x.data(), c.y.data(), c.z.data(), n, xf, vf.data(), pf);
    noise::evaluateGradient(Precision::kDouble, b, c.x.data(), c.y.data(), c.z.data(), n, xf, vd.data(), pd);
    EXPECT_LE(maxDiff(vf, vd), noise::kFloatKernelTolerance) << noise::basisName(b);
    for (size_t i = 0; i < n; ++i) {
      const noise::NoiseSample s = noise::evaluateGradientReference(b, c.x[i], c.y[i], c.z[i], xf);
      ASSERT_EQ(vd[i], s.value);
      for (int a = 0; a < 3; ++a) ASSERT_EQ(gd[a][i], s.d[a]);
    }
    // Derivatives are up to the Lipschitz constant (~7), so their rounding is a few times larger.
    for (int a = 0; a < 3; ++a) EXPECT_LE(maxDiff(gf[a], gd[a]), 8 * noise::kFloatKernelTolerance);
  }
}

TEST(PrecisionKernels, WorleyDoubleIsTheReference) {
  const size_t n = 600;
  const Cloud c(n, 6.0);
  noise::NoiseTransform xf;
  xf.seed = 9;
  for (double jitter : {0.0, 0.46, 1.0})
    for (noise::WorleyOutput out : {noise::WorleyOutput::kF1, noise::WorleyOutput::kF2MinusF1}) {
      noise::WorleyParams p;
      p.jitter = jitter;
      p.output = out;
      std::vector<double> f(n), d(n);
      noise::evaluateWorley(Precision::kFloat, p, c.x.data(), c.y.data(), c.z.data(), n, xf, f.data());
      noise::evaluateWorley(Precision::kDouble, p, c.x.data(), c.y.data(), c.z.data(), n, xf, d.data());
      for (size_t i = 0; i < n; ++i) ASSERT_EQ(d[i], noise::evaluateWorleyReference(p, c.x[i], c.y[i], c.z[i], xf));
      // Distances are continuous, so even where float and double pick different (nearly tied)
      // features the values agree to rounding.
      EXPECT_LE(maxDiff(f, d), noise::kFloatKernelTolerance) << "jitter " << jitter;
    }
}

TEST(PrecisionNames, RoundTrip) {
  for (Precision p : {Precision::kFloat, Precision::kDouble}) {
    Precision back = p == Precision::kFloat ? Precision::kDouble : Precision::kFloat;
    ASSERT_TRUE(noise::parsePrecision(noise::precisionName(p), &back));
    EXPECT_EQ(back, p);
  }
  Precision q = Precision::kFloat;
  EXPECT_FALSE(noise::parsePrecision("half", &q));
}

// ---- through the field graph ------------------------------------------------------------------

const std::string kHead = "[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\nresolution = 8\n";

field::BlockPositions block(double spread, uint64_t seed) {
  field::BlockPositions p;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-spread, spread);
  for (size_t i = 0; i < field::kBlockSize; ++i) {
    p.x[i] = u(rng);
    p.y[i] = u(rng);
    p.z[i] = 0.6 + 0.5 * u(rng) / spread;  // inside the flame's height too
  }
  return p;
}

/// The settings the blocks above are evaluated with: a moment inside the animation, `precision`.
field::EvalSettings at(Precision precision) { return {0.37, 0.0, precision}; }

std::vector<double> fieldValues(const Recipe& r, const std::string& name, const field::BlockPositions& p,
                                const field::EvalSettings& settings) {
  field::ProgramScratch scratch;
  std::vector<double> out(field::kBlockSize);
  for (size_t i = 0; i < r.program->fieldCount(); ++i)
    if (r.program->name(static_cast<int>(i)) == name) {
      r.program->evaluateField(static_cast<int>(i), p, settings, scratch, out.data());
      return out;
    }
  ADD_FAILURE() << "no field " << name;
  return {};
}

TEST(PrecisionNodes, EveryNoiseKindSwitchesAndAgreesWithinTolerance) {
  // Each noise-bearing kind (all its noise comes through the batch entry points of precision.h).
  const std::string recipe = kHead + R"(
[fields.perlin]
type = "perlin"
[fields.simplex]
type = "simplex"
[fields.cubic]
type = "value_noise"
interpolation = "cubic"
[fields.fbm]
type = "fbm"
octaves = 5
[fields.evolving]
type = "fbm"
evolve = 0.8
[fields.turbulence]
type = "turbulence"
[fields.multifractal]
type = "multifractal"
[fields.hetero_terrain]
type = "hetero_terrain"
[fields.hybrid]
type = "hybrid_multifractal"
[fields.ridged]
type = "ridged_multifractal"
[fields.cellular_fbm]
type = "fbm"
basis = "worley_f1"
[fields.marble]
type = "marble"
[fields.wood]
type = "wood"
[fields.worley]
type = "worley"
[fields.worley_fractal]
type = "worley_fractal"
[fields.gradient]
type = "noise_gradient"
[fields.curl]
type = "curl_noise"
[fields.warp]
type = "warp"
source = "perlin"
[fields.flame]
type = "flame"
[grids.density]
field = "fbm"
)";
  const Recipe r = parseRecipe(recipe, "p.toml", {});
  const auto p = block(1.0, 4);
  for (const char* name : {"perlin", "simplex", "cubic", "fbm", "evolving", "turbulence", "multifractal",
                           "hetero_terrain", "hybrid", "ridged", "cellular_fbm", "marble", "wood", "worley",
                           "worley_fractal", "gradient", "curl", "warp", "flame"}) {
    const auto f = fieldValues(r, name, p, at(Precision::kFloat)), d = fieldValues(r, name, p, at(Precision::kDouble));
    double peak = 0;
    for (double v : d) peak = std::max(peak, std::fabs(v));
    const double diff = maxDiff(f, d);
    EXPECT_GT(diff, 0.0) << name << ": the double path did not reach its kernels";
    // Kernel rounding times the node's gain over its noise (octave weights, 1/w in marble,
    // frequencies in gradients): a loose 1e-4 of the value scale catches any real disagreement
    // (a wrong octave or seed moves values by O(1)).
    EXPECT_LE(diff, 1e-4 * (1.0 + peak)) << name;
  }
}

TEST(PrecisionNodes, DoubleFbmIsTheSumOfReferenceOctavesExactly) {
  field::FractalSpec s;
  s.octaves = 4.5;
  s.gain = 0.6;
  s.seed = 21;
  const auto p = block(2.0, 8);
  const field::EvalSettings e = at(Precision::kDouble);
  std::vector<double> out(field::kBlockSize);
  field::evaluateFractal(field::FractalKind::kFbm, s, p, e, out.data());
  for (size_t i = 0; i < field::kBlockSize; ++i) {
    double sum = 0;
    for (int o = 0; o < 5; ++o) {
      const double n = noise::evaluateReference(s.basis, p.x[i], p.y[i], p.z[i], field::octaveTransform(s, o, e.time));
      sum += std::pow(s.gain, o) * (o == 4 ? 0.5 : 1.0) * n;
    }
    ASSERT_EQ(out[i], sum) << i;
  }
}

TEST(PrecisionNodes, WarpSourcesAreSampledAtTheBlocksPrecision) {
  // A warp by constant fields adds no noise of its own: in double it must be exactly the double
  // source at the moved points, so the precision travelled with the warped positions.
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
[grids.density]
field = "w"
)";
  const Recipe r = parseRecipe(recipe, "w.toml", {});
  auto p = block(1.0, 6), moved = p;
  for (size_t i = 0; i < field::kBlockSize; ++i) moved.x[i] = p.x[i] + 0.1;
  const auto w = fieldValues(r, "w", p, at(Precision::kDouble)), n = fieldValues(r, "n", moved, at(Precision::kDouble)),
             nf = fieldValues(r, "n", moved, at(Precision::kFloat));
  EXPECT_EQ(w, n);
  EXPECT_NE(w, nf);
}

TEST(PrecisionRecipe, QualityTableAndPresets) {
  const std::string grid = "[fields.c]\ntype = \"perlin\"\n[grids.density]\nfield = \"c\"\n";
  EXPECT_EQ(parseRecipe(kHead + grid, "a.toml", {}).quality.precision, Precision::kFloat);
  const Recipe d = parseRecipe(kHead + "[quality]\nprecision = \"double\"\n" + grid, "b.toml", {});
  EXPECT_EQ(d.quality.precision, Precision::kDouble);
  EXPECT_EQ(d.quality.preset, "custom");
  const Recipe ref = parseRecipe(kHead + "[quality]\npreset = \"reference\"\n" + grid, "c.toml", {});
  EXPECT_EQ(ref.quality.precision, Precision::kDouble);
  for (const char* preset : {"draft", "preview", "final"}) {
    Quality q;
    ASSERT_TRUE(qualityPreset(preset, &q));
    EXPECT_EQ(q.precision, Precision::kFloat) << preset;
  }
  try {
    parseRecipe(kHead + "[quality]\nprecision = \"half\"\n" + grid, "e.toml", {});
    ADD_FAILURE() << "precision = half parsed";
  } catch (const RecipeError& e) {
    EXPECT_NE(std::string(e.what()).find("e.toml:6:13: quality.precision"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vdbake
