// The determinism guarantee of docs/accuracy.md ("Determinism"), end to end through the baker: the same
// recipe gives bit-identical voxels at any thread count on every SIMD target; across SIMD
// targets the float kernels agree within kSimdTolerance; the double kernels are scalar, so a
// double-precision bake is bit-identical on every target.

#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <cmath>
#include <string>
#include <vector>

#include "bake/baker.h"
#include "noise/noise.h"

namespace vdbake {
namespace {

/// Largest |difference| of a voxel between two SIMD targets in this recipe: the kernels differ by
/// at most 2e-6 per basis sample across targets (noise_test, noise4_test: lane-count dependent
/// rounding; Worley is bit-identical), summed over octaves with their weights (< 2) and scaled by
/// the frequencies of the curl derivative (~8 here). Stated in docs/accuracy.md.
constexpr double kSimdTolerance = 1e-4;

const char* kRecipe = R"toml(
[domain]
min = [-0.5, -0.5, -0.5]
max = [0.5, 0.5, 0.5]
resolution = 24
[fields.f]
type = "fbm"
frequency = 3.0
octaves = 5
[fields.turb]
type = "turbulence"
basis = "simplex"
evolve = 0.7
[fields.w]
type = "worley"
output = "f2_minus_f1"
[fields.c]
type = "value_noise"
interpolation = "cubic"
[fields.v]
type = "curl_noise"
[fields.mix]
type = "expr"
expr = "f + 0.5 * turb + w + 0.25 * c"
[grids.density]
field = "mix"
[grids.temperature]
field = "v"
)toml";

struct Bake {
  std::vector<std::vector<float>> grids;  ///< per float grid, every voxel of the domain
};

Bake bakeOnce(const Recipe& r, int threads, noise::Precision precision) {
  BakeOptions o;
  o.threads = threads;
  Quality q;
  q.precision = precision;
  o.quality = q;
  const BakeResult res = bake(r, o);
  Bake out;
  for (const auto& g : res.grids) {
    const auto f = openvdb::gridConstPtrCast<openvdb::FloatGrid>(g);
    if (!f) continue;
    auto acc = f->getConstAccessor();
    std::vector<float> v;
    for (int x = 0; x < 24; ++x)
      for (int y = 0; y < 24; ++y)
        for (int z = 0; z < 24; ++z) v.push_back(acc.getValue(openvdb::Coord(x, y, z)));
    out.grids.push_back(std::move(v));
  }
  return out;
}

TEST(Determinism, ThreadCountsBitIdenticalAndSimdTargetsWithinTolerance) {
  openvdb::initialize();
  const Recipe r = parseRecipe(kRecipe, "d.toml", {});
  std::vector<Bake> floats, doubles;
  std::string names;
  for (int64_t target : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(target);
    ASSERT_EQ(std::string(noise::activeTarget()), hwy::TargetName(target));
    names += std::string(hwy::TargetName(target)) + " ";
    const Bake one = bakeOnce(r, 1, noise::Precision::kFloat), three = bakeOnce(r, 3, noise::Precision::kFloat);
    EXPECT_EQ(one.grids, three.grids) << hwy::TargetName(target) << ": thread count changed voxels";
    floats.push_back(one);
    doubles.push_back(bakeOnce(r, 2, noise::Precision::kDouble));
  }
  hwy::SetSupportedTargetsForTest(0);
  std::printf("targets baked: %s\n", names.c_str());
  ASSERT_FALSE(floats.empty());
  for (size_t t = 1; t < floats.size(); ++t) {
    EXPECT_EQ(doubles[t].grids, doubles[0].grids) << "double bake differs on target set " << t;
    for (size_t g = 0; g < floats[0].grids.size(); ++g) {
      double worst = 0;
      for (size_t i = 0; i < floats[0].grids[g].size(); ++i)
        worst = std::max(worst, std::fabs(double(floats[t].grids[g][i]) - floats[0].grids[g][i]));
      EXPECT_LE(worst, kSimdTolerance) << "grid " << g << " target set " << t;
    }
  }
  // The float bake is not the double one (the lever does something), within the same tolerance.
  double gap = 0;
  for (size_t i = 0; i < floats[0].grids[0].size(); ++i)
    gap = std::max(gap, std::fabs(double(floats[0].grids[0][i]) - doubles[0].grids[0][i]));
  EXPECT_GT(gap, 0.0);
  EXPECT_LE(gap, kSimdTolerance);
}

}  // namespace
}  // namespace vdbake
