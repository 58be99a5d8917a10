// Numerical stability at the extremes (issue #5): far coordinates, exact negative integers,
// -0.0, octave counts up to the limit, lacunarity, gain, H and offsets at their edges, large
// warps, long times, tiny voxels and a single-voxel domain. Each case asserts the documented
// behaviour: finite, inside the documented bound, not degenerate (not constant, not blocky), or
// refused. Cases covered elsewhere are not repeated (docs/accuracy.md, "Extreme values", lists where):
// kernel-level far coordinates and NaN inputs (noise_test, noise4_test, worley_test), NaN/Inf in
// recipes (recipe_test), NaN/Inf made by expr (bake_test), every Worley jitter against brute
// force (worley_test), recipe refusals with file:line:col (cli_bad_input.sh).

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "bake/baker.h"
#include "field/fractal.h"
#include "field/registry.h"
#include "noise/precision.h"
#include "noise/worley.h"
#include "util/limits.h"

namespace vdbake {
namespace {

using field::BlockPositions;
using field::FractalKind;
using field::FractalSpec;
using field::kBlockSize;
using noise::Precision;

class Extremes : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { openvdb::initialize(); }
};

std::string number(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

/// Per-grid statistics of a bake over its whole domain (inactive voxels count as 0).
struct GridStats {
  double mean = 0, dev = 0, equalNeighbours = 0;
  bool finite = true;
};

GridStats stats(const openvdb::FloatGrid& g, int n) {
  auto acc = g.getConstAccessor();
  double s = 0, s2 = 0, eq = 0, count = 0;
  for (int x = 0; x < n; ++x)
    for (int y = 0; y < n; ++y)
      for (int z = 0; z < n; ++z) {
        const float v = acc.getValue(openvdb::Coord(x, y, z));
        if (!std::isfinite(v)) return {0, 0, 0, false};
        s += v;
        s2 += double(v) * v;
        count += 1;
        if (x + 1 < n) eq += acc.getValue(openvdb::Coord(x + 1, y, z)) == v;
      }
  GridStats st;
  st.mean = s / count;
  st.dev = std::sqrt(std::max(0.0, s2 / count - st.mean * st.mean));
  st.equalNeighbours = eq / (count * (n - 1) / n);
  return st;
}

openvdb::FloatGrid::ConstPtr grid(const BakeResult& r, const std::string& name) {
  for (const auto& g : r.grids)
    if (g->getName() == name) return openvdb::gridConstPtrCast<openvdb::FloatGrid>(g);
  ADD_FAILURE() << "no grid " << name;
  return nullptr;
}

double maxDiff(const openvdb::FloatGrid& a, const openvdb::FloatGrid& b, int n) {
  auto aa = a.getConstAccessor(), ba = b.getConstAccessor();
  double worst = 0;
  for (int x = 0; x < n; ++x)
    for (int y = 0; y < n; ++y)
      for (int z = 0; z < n; ++z) {
        const openvdb::Coord c(x, y, z);
        worst = std::max(worst, std::fabs(double(aa.getValue(c)) - ba.getValue(c)));
      }
  return worst;
}

BakeResult bakeAt(const std::string& text, Precision precision) {
  const Recipe r = parseRecipe(text, "x.toml", {});
  BakeOptions o;
  Quality q = r.quality;
  q.precision = precision;
  o.quality = q;
  return bake(r, o);
}

// ---- coordinates ------------------------------------------------------------------------------

/// fBm (Perlin), simplex turbulence and Worley F1 over a 32^3 box of 0.03 voxels starting at
/// `x0`; 6 lattice cells across, so the statistics of one box are stable enough to compare.
std::string farRecipe(double x0) {
  return "[domain]\nmin = [" + number(x0) + ", -0.48, 0.25]\nmax = [" + number(x0 + 0.96) +
         ", 0.48, 1.21]\nvoxel_size = 0.03\n"
         "[fields.f]\ntype = \"fbm\"\nfrequency = 6.0\noctaves = 6\n"
         "[fields.s]\ntype = \"turbulence\"\nbasis = \"simplex\"\nfrequency = 6.0\noctaves = 4\n"
         "[fields.w]\ntype = \"worley\"\nfrequency = 6.0\n"
         "[grids.density]\nfield = \"f\"\n[grids.temperature]\nfield = \"s\"\n[grids.flame]\nfield = \"w\"\n";
}

TEST_F(Extremes, FarCoordinatesLookLikeTheOriginAndMatchTheDoublePath) {
  // Voxel centres at 1e4 ... 1e12, around +-2^31 world units (where int32 casts break other
  // noise libraries; the lattice index 2^31 itself is noise_test's FarFromOriginAsSharpAsNearIt)
  // and around 2^32 / 6 (lattice 2^32 at frequency 6: the carry between the hash's 32-bit
  // halves), starting a few voxels before the boundary so the domain straddles it.
  const double v = 0.03;
  const double centres[] = {1e4, 1e6, 16777216.0, 1e9, 1e12, 2147483648.0 - 3 * v, 2147483648.0 + 3 * v,
                            -2147483648.0 - 3 * v, 4294967296.0 / 6 - 3 * v, -1e12};
  const int n = 32;
  const BakeResult home = bakeAt(farRecipe(0.0), Precision::kFloat);
  for (const char* g : {"density", "temperature", "flame"}) {
    const GridStats h = stats(*grid(home, g), n);
    for (double c : centres) {
      const BakeResult f = bakeAt(farRecipe(c), Precision::kFloat), d = bakeAt(farRecipe(c), Precision::kDouble);
      const GridStats a = stats(*grid(f, g), n);
      ASSERT_TRUE(a.finite) << g << " at " << c;
      // Same statistics: 6 cells across leave sampling noise of about a fifth of the deviation.
      EXPECT_NEAR(a.dev, h.dev, 0.3 * h.dev) << g << " at " << c;
      EXPECT_NEAR(a.mean, h.mean, 0.6 * h.dev) << g << " at " << c;
      EXPECT_LT(a.equalNeighbours, 0.01) << g << " blocky at " << c;
      // The float kernels against the double ones at the same far positions: rounding only
      // (kFloatKernelTolerance per octave, summed with the octave weights, below 2e-5).
      EXPECT_LE(maxDiff(*grid(f, g), *grid(d, g), n), 2e-5) << g << " at " << c;
    }
  }
}

TEST_F(Extremes, ExactNegativeIntegersLandInTheirOwnCell) {
  // Cell [c, c + 1) holds c: the SIMD split (double floor) and the integer reference agree at
  // exact negative integers, also where the 32-bit halves carry (-2^31, -2^32, -2^40).
  const double cells[] = {-1.0, -3.0, -2147483648.0, -2147483649.0, -4294967296.0, -4294967297.0, -1099511627776.0};
  const double offsets[] = {0.0, 0.25, -0.25, 0.75};
  std::vector<double> x, y, z;
  for (double c : cells)
    for (double d : offsets) {
      x.push_back(c + d);
      y.push_back(0.3);
      z.push_back(0.7);
    }
  noise::NoiseTransform xf;
  xf.seed = 17;
  std::vector<float> cell(x.size()), linear(x.size());
  noise::evaluate(noise::Basis::kValueCell, x.data(), y.data(), z.data(), x.size(), xf, cell.data());
  noise::evaluate(noise::Basis::kValueLinear, x.data(), y.data(), z.data(), x.size(), xf, linear.data());
  // Worley at jitter 0 puts each feature at its cell centre: c + 0.25 and c + 0.75 are nearest
  // to cell c's, c - 0.25 to cell c - 1's (c itself is a tie, not tested).
  noise::WorleyParams wp;
  wp.jitter = 0;
  wp.output = noise::WorleyOutput::kCellId;
  std::vector<float> id(x.size());
  noise::evaluateWorley(wp, x.data(), y.data(), z.data(), x.size(), xf, id.data());
  for (size_t k = 0; k < std::size(cells); ++k) {
    const size_t i = std::size(offsets) * k;
    for (size_t j = i; j < i + std::size(offsets); ++j) {
      EXPECT_EQ(cell[j], noise::evaluateReference(noise::Basis::kValueCell, x[j], y[j], z[j], xf)) << x[j];
      EXPECT_NEAR(linear[j], noise::evaluateReference(noise::Basis::kValueLinear, x[j], y[j], z[j], xf), 1e-6) << x[j];
    }
    // Value cell noise takes the nearest lattice point: c for c, c + 0.25 and c - 0.25.
    EXPECT_EQ(cell[i], cell[i + 1]) << cells[k];
    EXPECT_EQ(cell[i], cell[i + 2]) << cells[k];
    EXPECT_NE(cell[i], cell[i + 3]) << cells[k];  // c + 0.75 is nearest c + 1
    EXPECT_EQ(id[i + 1], id[i + 3]) << cells[k];  // both in cell c
    EXPECT_NE(id[i + 1], id[i + 2]) << cells[k];  // c - 0.25 is in cell c - 1
  }
}

// ---- -0.0 ---------------------------------------------------------------------------------------

TEST_F(Extremes, MinusZeroBehavesAsZeroInEveryParameter) {
  // For every kind and every number parameter that accepts 0, -0.0 gives exactly the values of
  // 0.0 (compared with ==, for which -0 == 0): no sign of zero leaks into a division or a log.
  BlockPositions p;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (size_t i = 0; i < kBlockSize; ++i) {
    p.x[i] = u(rng);
    p.y[i] = u(rng);
    p.z[i] = 0.5 + 0.4 * u(rng);
  }
  field::EvalSettings settings;
  settings.time = 0.5;
  int checked = 0;
  for (const field::NodeKind& k : field::registry()) {
    for (const field::ParamSpec& target : k.params) {
      const bool number = target.type == field::ParamType::kFloat || target.type == field::ParamType::kVec3;
      if (!number || target.min > 0.0 || target.max < 0.0) continue;
      std::vector<double> out[2];
      bool built = true;
      for (int sign = 0; sign < 2; ++sign) {
        const double zero = sign ? -0.0 : 0.0;
        field::ParamValues v;
        for (const auto& s : k.params)
          if (!s.optional) v.set(s.name, s.defaultValue);
        if (target.type == field::ParamType::kVec3) v.set(target.name, field::Vec3{zero, zero, zero});
        else v.set(target.name, zero);
        field::FieldNodePtr node;
        try {
          node = k.factory(v, field::BuildContext{});
        } catch (const std::exception&) {
          built = false;  // needs other fields (expr, warp sources) or refuses 0 in context
          break;
        }
        out[sign].resize(kBlockSize);
        node->evaluate(field::BlockContext(p, settings, nullptr), out[sign].data());
      }
      if (!built) continue;
      ++checked;
      for (size_t i = 0; i < kBlockSize; ++i)
        ASSERT_EQ(out[0][i], out[1][i]) << k.name << "." << target.name << " = -0.0 at " << i;
    }
  }
  EXPECT_GT(checked, 40);  // the loop really covered the parameters
}

// ---- octaves, lacunarity, gain, H, offsets ----------------------------------------------------

BlockPositions cloud(uint64_t seed, double spread = 2.0) {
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

std::vector<double> run(FractalKind kind, const FractalSpec& s, const BlockPositions& p) {
  std::vector<double> out(kBlockSize);
  field::evaluateFractal(kind, s, p, field::EvalSettings{}, out.data());
  return out;
}

/// Finite, inside fractalRange (the documented interval), and not constant.
void expectSane(FractalKind kind, const FractalSpec& s, const std::string& what, bool mayBeConstant = false) {
  const field::Interval range = field::fractalRange(kind, s);
  ASSERT_FALSE(std::isnan(range.lo) || std::isnan(range.hi)) << what << ": NaN bound";
  for (uint64_t seed : {1, 2}) {
    const auto v = run(kind, s, cloud(seed));
    double lo = v[0], hi = v[0];
    for (double x : v) {
      ASSERT_TRUE(std::isfinite(x)) << what;
      ASSERT_GE(x, range.lo) << what;
      ASSERT_LE(x, range.hi) << what;
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
    if (!mayBeConstant) {
      EXPECT_LT(lo, hi) << what << ": constant";
    }
  }
}

TEST_F(Extremes, OctaveCountsUpToTheLimit) {
  FractalSpec s;
  s.gain = 0.5;
  // 0 octaves: fBm is the empty sum, exactly 0.
  s.octaves = 0;
  for (double v : run(FractalKind::kFbm, s, cloud(3))) ASSERT_EQ(v, 0.0);
  for (double o : {0.25, 2.5, 15.0, 40.0, 64.0}) {
    s.octaves = o;
    expectSane(FractalKind::kFbm, s, "fbm octaves " + number(o));
    for (FractalKind k : {FractalKind::kMultifractal, FractalKind::kHeteroTerrain, FractalKind::kHybrid,
                          FractalKind::kRidged}) {
      FractalSpec m = s;
      m.octaves = std::max(1.0, o);
      expectSane(k, m, "multifractal kind " + std::to_string(int(k)) + " octaves " + number(o));
    }
  }
  // Octaves past 40 add at most sum_{o >= 40} 0.5^o B < 2^-38: below float resolution of the
  // sum, so 64 octaves bake to the 40-octave floats wherever the double sum is not within
  // 2^-38 of a float rounding boundary (the grids are float).
  s.octaves = 40;
  const auto a = run(FractalKind::kFbm, s, cloud(4));
  s.octaves = 64;
  const auto b = run(FractalKind::kFbm, s, cloud(4));
  for (size_t i = 0; i < kBlockSize; ++i) ASSERT_NEAR(a[i], b[i], std::ldexp(noise::kPerlinBound, -38));
  EXPECT_EQ(field::kMaxOctaves, 64.0);  // the limit documented in docs/accuracy.md; 65 is refused (recipe_test)
}

TEST_F(Extremes, LacunarityGainHAndOffsetsAtTheirEdges) {
  FractalSpec s;
  s.octaves = 8;
  for (double lac : {1.0, 1.0 + 1e-12, 1.99, 2.0, 16.0}) {
    s.lacunarity = lac;
    expectSane(FractalKind::kFbm, s, "lacunarity " + number(lac));
    // The band limit is finite and inside [0, octaves] even where log(lacunarity) is ~0.
    const double kept = field::bandLimitedOctaves(s, 0.01);
    EXPECT_TRUE(kept >= 0.0 && kept <= s.octaves) << lac;
  }
  s.lacunarity = 2.0;
  for (double gain : {0.0, 1.0, 2.0}) {
    s.gain = gain;
    expectSane(FractalKind::kFbm, s, "gain " + number(gain));
  }
  // Gain 0: only the first octave (0^0 = 1) remains.
  s.gain = 0.0;
  FractalSpec one = s;
  one.octaves = 1;
  EXPECT_EQ(run(FractalKind::kFbm, s, cloud(5)), run(FractalKind::kFbm, one, cloud(5)));
  // H < 0: amplitudes grow with the octave; finite and bounded by the interval for every H.
  s.useH = true;
  for (double H : {-2.0, -0.5, 0.0, 4.0}) {
    s.H = H;
    s.lacunarity = 16.0;
    s.octaves = 64;  // octave 63: 16^(2 * 63) = 2^504 amplitude, still finite in double
    expectSane(FractalKind::kFbm, s, "H " + number(H));
  }
  FractalSpec m;
  m.octaves = 6;
  for (double offset : {0.0, -10.0, -1.0, 10.0})
    for (FractalKind k : {FractalKind::kMultifractal, FractalKind::kHeteroTerrain, FractalKind::kHybrid,
                          FractalKind::kRidged}) {
      m.offset = offset;
      expectSane(k, m, "kind " + std::to_string(int(k)) + " offset " + number(offset));
    }
}

TEST_F(Extremes, OverflowingMultifractalsNeverReachAGridAndCullingAgrees) {
  // H = -2 at lacunarity 16 over 64 octaves: the product of octaves overflows double. The
  // overflowed values become 0 (and are counted); the bounds become "everything", so culling
  // keeps every leaf and the culled bake equals the dense one.
  const std::string text =
      "[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\nresolution = 16\n"
      "[fields.m]\ntype = \"multifractal\"\nH = -2\nlacunarity = 16\noctaves = 64\noffset = 10\n"
      "[grids.density]\nfield = \"m\"\nthreshold = 0.5\n";
  const Recipe r = parseRecipe(text, "m.toml", {});
  BakeOptions culled, dense;
  dense.cull = false;
  const BakeResult a = bake(r, culled), b = bake(r, dense);
  EXPECT_GT(a.stats.nonFinite, 0u);
  const auto ga = grid(a, "density"), gb = grid(b, "density");
  EXPECT_EQ(ga->activeVoxelCount(), gb->activeVoxelCount());
  EXPECT_EQ(maxDiff(*ga, *gb, 16), 0.0);
  for (auto it = ga->cbeginValueAll(); it; ++it) ASSERT_TRUE(std::isfinite(*it));
}

// ---- warps, time, tiny voxels, one voxel -------------------------------------------------------

std::vector<double> fieldAt(const Recipe& r, const std::string& name, const BlockPositions& p,
                            const field::EvalSettings& settings) {
  field::ProgramScratch scratch;
  std::vector<double> out(kBlockSize);
  for (size_t i = 0; i < r.program->fieldCount(); ++i)
    if (r.program->name(static_cast<int>(i)) == name)
      r.program->evaluateField(static_cast<int>(i), p, settings, scratch, out.data());
  return out;
}

TEST_F(Extremes, HugeWarpsAndLongTimesStayFiniteAndSharp) {
  const std::string text =
      "[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\nresolution = 8\n"
      "[fields.n]\ntype = \"fbm\"\nvelocity = [0.3, 0, 0.1]\nevolve = 0.5\n"
      "[fields.w3]\ntype = \"warp\"\nsource = \"n\"\namplitude = 1e3\n"
      "[fields.w7]\ntype = \"warp\"\nsource = \"n\"\namplitude = 1e7\n"
      "[grids.density]\nfield = \"w7\"\n[grids.temperature]\nfield = \"w3\"\n[grids.flame]\nfield = \"n\"\n";
  const Recipe r = parseRecipe(text, "w.toml", {});
  // A row of points 0.001 apart, at t = 0 and t = 1e6 s (velocity moves the pattern 3e5 units).
  for (double t : {0.0, 1e6}) {
    BlockPositions p;
    for (size_t i = 0; i < kBlockSize; ++i) {
      p.x[i] = 0.2 + 0.001 * static_cast<double>(i);
      p.y[i] = 0.4;
      p.z[i] = 0.6;
    }
    field::EvalSettings settings;
    settings.time = t;
    field::EvalSettings doubles = settings;
    doubles.precision = Precision::kDouble;
    const field::Interval bound = field::Interval{-2.0, 2.0};  // fBm of 4 Perlin octaves, gain 0.5: < 1.94
    for (const char* f : {"n", "w3", "w7"}) {
      const auto v = fieldAt(r, f, p, settings), vd = fieldAt(r, f, p, doubles);
      size_t distinct = 0;
      for (size_t i = 0; i < kBlockSize; ++i) {
        ASSERT_TRUE(std::isfinite(v[i])) << f << " t " << t;
        ASSERT_GE(v[i], bound.lo);
        ASSERT_LE(v[i], bound.hi);
        distinct += i > 0 && v[i] != v[i - 1];
      }
      EXPECT_GT(distinct, kBlockSize * 9 / 10) << f << " blocky at t " << t;
      // Unwarped, float and double agree to kernel rounding. A warp multiplies the rounding of
      // its displacement by the amplitude (1e3 * 1e-6 moves a point by 1e-3 units), so warped
      // fields only agree where that is small: the 1e3 warp to about 1e-2.
      double worst = 0;
      for (size_t i = 0; i < kBlockSize; ++i) worst = std::max(worst, std::fabs(v[i] - vd[i]));
      const double allowed = std::string(f) == "n" ? 2e-5 : std::string(f) == "w3" ? 5e-2 : 1e300;
      EXPECT_LT(worst, allowed) << f << " t " << t;
    }
  }
}

TEST_F(Extremes, TinyVoxelsAreSmoothAndMicronVoxelsAreRefused) {
  // The smallest voxel OpenVDB's transform accepts (limits::kMinVoxelSize), near the origin and near
  // x = 1e4: 6e-5 lattice cells per voxel, many float ulps of the cell fraction, so neighbouring
  // voxels still differ.
  for (double x0 : {0.0, 1e4}) {
    const double v = limits::kMinVoxelSize, span = 32 * v;
    const std::string text = "[domain]\nmin = [" + number(x0) + ", 0.3, 0.6]\nmax = [" + number(x0 + span) + ", " +
                             number(0.3 + span) + ", " + number(0.6 + span) + "]\nvoxel_size = " + number(v) +
                             "\n[fields.n]\ntype = \"perlin\"\n[grids.density]\nfield = \"n\"\n";
    const BakeResult res = bakeAt(text, Precision::kFloat);
    const GridStats s = stats(*grid(res, "density"), 32);
    ASSERT_TRUE(s.finite);
    EXPECT_LT(s.equalNeighbours, 0.02) << x0;
    EXPECT_GT(s.dev, 0.0) << x0;
  }
  // 1e-6: refused at the recipe, where it is written, before anything is evaluated (OpenVDB
  // would throw only when the grids are assembled).
  for (const char* size : {"voxel_size = 1e-6", "resolution = 100000"}) {
    const std::string text = std::string("[domain]\nmin = [0, 0, 0]\nmax = [0.1, 0.1, 0.1]\n") + size +
                             "\n[fields.n]\ntype = \"perlin\"\n[grids.density]\nfield = \"n\"\n";
    try {
      parseRecipe(text, "tiny.toml", {});
      ADD_FAILURE() << size << " parsed";
    } catch (const RecipeError& e) {
      EXPECT_NE(std::string(e.what()).find("tiny.toml:4:"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("OpenVDB transforms need at least"), std::string::npos) << e.what();
    }
  }
}

TEST_F(Extremes, ASingleVoxelDomainBakesItsCentre) {
  const std::string text =
      "[domain]\nmin = [0.1, 0.2, 0.3]\nmax = [0.15, 0.25, 0.35]\nvoxel_size = 0.05\n"
      "[fields.n]\ntype = \"expr\"\nexpr = \"2 + x + 10 * y + 100 * z\"\n[grids.density]\nfield = \"n\"\n";
  const Recipe r = parseRecipe(text, "one.toml", {});
  ASSERT_EQ(r.domain.voxelCount(), 1u);
  const BakeResult res = bake(r, {});
  const auto g = grid(res, "density");
  EXPECT_EQ(g->activeVoxelCount(), 1u);
  EXPECT_FLOAT_EQ(g->tree().getValue(openvdb::Coord(0, 0, 0)), 2 + 0.125 + 10 * 0.225 + 100 * 0.325);
}

}  // namespace
}  // namespace vdbake
