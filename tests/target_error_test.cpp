// Accuracy on demand (bake/target_error.h): the chosen setting keeps its promise on the whole
// domain, the choice is the cheapest that met it on the probe, unreachable targets are refused,
// probe boxes sit where the recipe has something, and the sidecar spares a second probe.
// Labelled heavy: each recipe bakes a 6^3 reference of its whole 64^3 domain.

#include <gtest/gtest.h>
#include <openvdb/openvdb.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "bake/adaptive.h"
#include "bake/baker.h"
#include "bake/cost_model.h"
#include "bake/probe_boxes.h"
#include "bake/target_error.h"
#include "io/probe_cache.h"
#include "job/target_resolution.h"

namespace vdbake {
namespace {

/// RMSE of `grid` over the whole domain against `ref`, inactive = 0 (vector grids: worst component).
double wholeDomainRmse(const Recipe& recipe, const BakeResult& ref, const BakeResult& test, size_t grid) {
  const Domain& d = recipe.domain;
  double sse[3] = {0, 0, 0};
  const auto visit = [&](auto refGrid, auto testGrid) {
    auto ra = refGrid->getConstAccessor();
    auto ta = testGrid->getConstAccessor();
    using V = typename std::decay_t<decltype(*refGrid)>::ValueType;
    for (int z = 0; z < d.dims[2]; ++z)
      for (int y = 0; y < d.dims[1]; ++y)
        for (int x = 0; x < d.dims[0]; ++x) {
          const openvdb::Coord c(x, y, z);
          V a = openvdb::zeroVal<V>(), b = openvdb::zeroVal<V>();
          if (!ra.probeValue(c, a)) a = openvdb::zeroVal<V>();
          if (!ta.probeValue(c, b)) b = openvdb::zeroVal<V>();
          if constexpr (std::is_same_v<V, float>) {
            sse[0] += (double(b) - double(a)) * (double(b) - double(a));
          } else {
            for (int k = 0; k < 3; ++k) sse[k] += (double(b[k]) - double(a[k])) * (double(b[k]) - double(a[k]));
          }
        }
  };
  if (auto f = openvdb::gridConstPtrCast<openvdb::FloatGrid>(ref.grids[grid]))
    visit(f, openvdb::gridConstPtrCast<openvdb::FloatGrid>(test.grids[grid]));
  else
    visit(openvdb::gridConstPtrCast<openvdb::Vec3SGrid>(ref.grids[grid]),
          openvdb::gridConstPtrCast<openvdb::Vec3SGrid>(test.grids[grid]));
  return std::sqrt(std::max({sse[0], sse[1], sse[2]}) / static_cast<double>(d.voxelCount()));
}

BakeResult bakeAt(const Recipe& recipe, const Quality& q) {
  BakeOptions o;
  o.quality = q;
  return bake(recipe, o);
}

class TargetErrorPromise : public ::testing::TestWithParam<const char*> {};

// For targets across two decades: the chosen setting's whole-domain error is within the target,
// and every cheaper candidate's probe bound was not. The whole-domain reference is 6^3 with float
// kernels (the probe's is double): the kernels' rounding (~1e-7) is far below every target here,
// and the double reference of a whole 64^3 domain would take minutes on a shared machine.
TEST_P(TargetErrorPromise, ChosenSettingMeetsTargetOnWholeDomain) {
  openvdb::initialize();
  const Recipe recipe = loadRecipe(std::string(VDBAKE_SOURCE_DIR "/recipes/") + GetParam() + ".toml", {"domain.resolution=64"});
  const ProbeFigures figures = measureProbes(recipe, {0}, 0);
  ASSERT_FALSE(figures.plan.boxes.empty());
  size_t density = 0;
  while (recipe.grids[density].name != "density") ++density;
  Quality refQ;
  refQ.preset = "custom";
  refQ.supersample = kReferenceSamples;
  const BakeResult reference = bakeAt(recipe, refQ);
  std::map<std::string, double> measured;  // by candidate
  int chosen = 0;
  double lowestMet = HUGE_VAL, highestMet = 0;
  for (double e = 1e-1; e > 0.9e-4; e /= std::sqrt(10.0)) {
    TargetChoice choice;
    try {
      choice = chooseCandidate(recipe, figures, {ErrorTarget{"density", e}});
    } catch (const RecipeError& err) {
      // Refused: then truly no candidate's bound meets it (or it is below the reference's gap).
      bool anyMeets = false;
      for (const auto& c : figures.candidates) anyMeets = anyMeets || c.grids[density].bound <= e;
      EXPECT_TRUE(!anyMeets || e < figures.referenceGap[density].rmse) << GetParam() << " E=" << e << ": " << err.what();
      EXPECT_NE(std::string(err.what()).find("smallest reachable error"), std::string::npos);
      continue;
    }
    ++chosen;
    lowestMet = std::min(lowestMet, e);
    highestMet = std::max(highestMet, e);
    if (!measured.count(choice.candidate))
      measured[choice.candidate] = wholeDomainRmse(recipe, reference, bakeAt(recipe, choice.quality), density);
    EXPECT_LE(measured[choice.candidate], e) << GetParam() << ": " << choice.candidate << " promised " << choice.grids[0].bound;
    EXPECT_LE(choice.grids[0].bound, e);
    // Every cheaper candidate missed the target on the probe.
    double chosenCost = 0;
    for (const auto& c : figures.candidates)
      if (c.name == choice.candidate) chosenCost = c.voxelCost;
    for (const auto& c : figures.candidates)
      if (c.voxelCost < chosenCost) {
        EXPECT_GT(c.grids[density].bound, e) << GetParam() << ": " << c.name;
      }
  }
  EXPECT_GE(chosen, 3) << GetParam() << ": too few reachable targets to test";
  EXPECT_GE(highestMet / lowestMet, 9.9) << GetParam() << ": the reachable targets span less than a decade";
  for (const auto& [name, rmse] : measured) std::printf("%s %s: whole-domain density RMSE %.3g\n", GetParam(), name.c_str(), rmse);
}

INSTANTIATE_TEST_SUITE_P(Bundled, TargetErrorPromise, ::testing::Values("marble", "clouds", "cells"));

// An adaptive candidate's error is heavier-tailed than its boxes show (a leaf whose pilot
// under-reads its roughness may lie in no box: clouds at 48^3 promised 9.3e-4 and measured 1.67e-3),
// so its bound never falls below the old margin over its estimate; uniform ones keep the spread's.
// The boxes of the flame at 48^3 all lie in its core, where every leaf takes 4 samples per axis at
// TOL 2e-3; the leaves of middling roughness that take 2 hold most of the error and no box holds
// one. Scored from the boxes alone adaptive-band@0.002 read 4.6e-4 (bound 7.3e-4) where the
// whole domain measures 9.8e-4; the pilot census sees those leaves, and every band-limited
// adaptive candidate's bound holds over the whole domain.
TEST(TargetError, AdaptiveBoundsHoldOnLeavesNoProbeBoxHolds) {
  openvdb::initialize();
  const Recipe recipe = loadRecipe(VDBAKE_SOURCE_DIR "/recipes/flame.toml", {"domain.resolution=48"});
  const int64_t frame = recipe.animation.first;
  const ProbeFigures figures = measureProbes(recipe, {frame}, 0);
  EXPECT_GT(figures.censusSampled, 0u);
  size_t g = 0;
  while (recipe.grids[g].name != "density") ++g;
  BakeOptions o;
  o.frame = frame;
  o.quality = referenceQuality();
  const BakeResult reference = bake(recipe, o);
  int checked = 0;
  for (double tolerance : {1e-2, 5e-3, 2e-3, 1e-3}) {
    const std::string name = adaptiveName(tolerance, true);
    const auto c = std::find_if(figures.candidates.begin(), figures.candidates.end(),
                                [&](const CandidateFigures& f) { return f.name == name; });
    ASSERT_NE(c, figures.candidates.end()) << name;
    EXPECT_EQ(c->source, "per leaf and census") << name;
    o.quality = adaptiveQuality(tolerance, true);
    const double measured = wholeDomainRmse(recipe, reference, bake(recipe, o), g);
    EXPECT_GE(c->grids[g].bound, measured) << name << ": estimate " << c->grids[g].rmse;
    ++checked;
  }
  EXPECT_EQ(checked, 4);
}

// The error need not fall with k: a step on the voxel centres is hit by the centre sample of every
// odd k and by none of an even k's (the flame's burner plane at 48^3). The probe measures every
// uniform candidate, so ss3 and ss5 are seen above ss2 and ss4 (on a line through ss2 and ss4
// they would lie between them, and ss3 would be chosen where it breaks the target).
TEST(TargetError, ProbeMeasuresEveryUniformCandidateWhereTheErrorIsNotMonotone) {
  openvdb::initialize();
  const auto path = std::filesystem::temp_directory_path() / "vdbake_step_on_centres.toml";
  {
    std::ofstream out(path);
    out << "name = \"step\"\n[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\nresolution = 16\n"
           "[fields.s]\ntype = \"expr\"\nexpr = \"z >= 0.53125 ? 1 : 0\"\n"  // centres of layer 8 of 16
           "[grids.density]\nfield = \"s\"\n";
  }
  const Recipe recipe = loadRecipe(path.string(), {});
  const ProbeFigures figures = measureProbes(recipe, {0}, 0);
  std::map<std::string, double> rmse;
  for (const auto& c : figures.candidates) {
    if (c.name.rfind("adaptive", 0) != 0) {
      EXPECT_EQ(c.source.rfind("measured", 0), 0u) << c.name;
    }
    rmse[c.name] = c.grids[0].rmse;
  }
  // One layer of 16 off by half the step (ss1), a sixth (ss3), a tenth (ss5); ss2 and ss4 exact.
  // The pilot census can only raise ss1's figure (the leaves below the step see it in their halo).
  EXPECT_GE(rmse["ss1"], 0.5 / 4 - 1e-6);
  EXPECT_NEAR(rmse["ss3"], 1.0 / 6 / 4, 1e-6);
  EXPECT_NEAR(rmse["ss5"], 0.1 / 4, 1e-6);
  EXPECT_LT(rmse["ss2"], 1e-6);
  EXPECT_LT(rmse["ss4"], 1e-6);
  std::filesystem::remove(path);
}

TEST(TargetError, CandidatesAreRankedByTheCostModelAndCheapestFirst) {
  const Recipe recipe = loadRecipe(VDBAKE_SOURCE_DIR "/recipes/marble.toml", {"domain.resolution=32"});
  const auto c = targetCandidates(recipe);
  // Uniform k = 1..5, band limited and not, cheapest first; then the adaptive ladder.
  ASSERT_EQ(c.size(), 10u + 2 * std::size(kAdaptiveTolerances));
  for (size_t i = 1; i < 10; ++i) EXPECT_LE(c[i - 1].voxelCost, c[i].voxelCost) << c[i].name;
  EXPECT_EQ(c.front().name, "ss1-band");
  EXPECT_EQ(c[9].name, "ss5");
  for (size_t i = 10; i < c.size(); ++i) EXPECT_GT(c[i].quality.adaptiveTolerance, 0.0) << c[i].name;
  // A voxel's own work V plus k^3 samples' S: ss5 - ss1 is 124 S, ss2 - ss1 is 7 S; V > 0.
  const auto cost = [&](const char* name) {
    for (const auto& cand : c)
      if (cand.name == name) return cand.voxelCost;
    return -1.0;
  };
  const double s1 = cost("ss1"), s2 = cost("ss2"), s5 = cost("ss5");
  EXPECT_NEAR(s5 - s1, 124.0 / 7.0 * (s2 - s1), 1e-9 * s5);
  EXPECT_GT(s1 - (s2 - s1) / 7.0, 0.0);
}

TEST(TargetError, SamplingBoundIsTheEstimatePlusTStandardErrors) {
  // Every block probed: no sampling error. Equal boxes: no spread.
  EXPECT_DOUBLE_EQ(samplingBound({1, 2, 3, 6}, 4), 12.0);
  EXPECT_DOUBLE_EQ(samplingBound({2, 2, 2, 2}, 64), 128.0);
  // 4 boxes of 64 blocks: mean 3, sample variance 14/3, t(0.95, 3) = 2.353, correction 1 - 4/64.
  EXPECT_NEAR(samplingBound({1, 2, 3, 6}, 64), 64 * 3 + 2.353 * 64 * std::sqrt(0.9375 * (14.0 / 3) / 4), 1e-9);
  // One box standing for several blocks: no spread to measure, the fixed margin.
  EXPECT_DOUBLE_EQ(samplingBound({5}, 8), 40 * kSingleBoxMargin);
  EXPECT_DOUBLE_EQ(samplingBound({}, 8), 0.0);
}

TEST(TargetError, ParsesTargets) {
  auto t = parseErrorTargets("1e-3");
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].grid, "density");
  EXPECT_EQ(t[0].rmse, 1e-3);
  t = parseErrorTargets("density=2e-3,temperature=0.01");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[1].grid, "temperature");
  EXPECT_EQ(t[1].rmse, 0.01);
  for (const char* bad : {"", "0", "-1", "abc", "1e-3,2e-3", "densty=1e-3", "density=1e-3,density=2e-3", "nan", "density="})
    EXPECT_THROW(parseErrorTargets(bad), std::invalid_argument) << bad;
}

TEST(TargetError, UnreachableTargetIsRefusedWithTheSmallestReachableError) {
  openvdb::initialize();
  const Recipe recipe = loadRecipe(VDBAKE_SOURCE_DIR "/recipes/marble.toml", {"domain.resolution=32"});
  const ProbeFigures figures = measureProbes(recipe, {0}, 0);
  size_t density = 0;  // grids are in recipe order, not density first
  while (recipe.grids[density].name != "density") ++density;
  ASSERT_GT(figures.referenceGap[density].rmse, 0.0);
  try {
    chooseCandidate(recipe, figures, {ErrorTarget{"density", figures.referenceGap[density].rmse * 0.5}});
    FAIL() << "a target below the reference's convergence was accepted";
  } catch (const RecipeError& e) {
    EXPECT_NE(std::string(e.what()).find("smallest reachable error"), std::string::npos) << e.what();
  }
  EXPECT_THROW(chooseCandidate(recipe, figures, {ErrorTarget{"velocity", 1.0}}), RecipeError);  // no such grid
  // A generous target takes the cheapest candidate.
  EXPECT_EQ(chooseCandidate(recipe, figures, {ErrorTarget{"density", 10.0}}).candidate, targetCandidates(recipe).front().name);
}

// A recipe empty but for a ball in one corner: every probe box meets the ball's bounding box,
// and the weights stand for exactly the non-empty blocks.
TEST(TargetError, ProbeBoxesLandWhereTheRecipeIsNonEmpty) {
  const std::string text = R"toml(name = "corner"
[domain]
min = [-1, -1, -1]
max = [1, 1, 1]
resolution = 64
[fields.ball]
type = "expr"
expr = "0.25 - length(vec3(x + 0.75, y + 0.75, z + 0.75))"
[grids.density]
field = "ball"
threshold = 0.0
)toml";
  const Recipe recipe = parseRecipe(text, "corner.toml", {});
  Quality q;
  const ProbePlan plan = planProbes(recipe, {0}, {q}, UINT64_MAX);
  ASSERT_FALSE(plan.boxes.empty());
  ASSERT_EQ(plan.nonEmptyBlocks.size(), 1u);
  // The ball spans voxels [0, 16) on each axis (world [-1, -0.5)): blocks of 16^3 near the corner.
  double weights = 0;
  for (const ProbeBox& b : plan.boxes) {
    weights += b.weight;
    for (int a = 0; a < 3; ++a) EXPECT_LT(b.range.lo[a], 24) << "a box far from the corner";
  }
  EXPECT_DOUBLE_EQ(weights, static_cast<double>(plan.nonEmptyBlocks[0]));
  EXPECT_LT(plan.nonEmptyBlocks[0], 64u / 8);  // far fewer than the domain's 64 blocks
  // A tight budget shrinks the boxes and says so.
  const ProbePlan small = planProbes(recipe, {0}, {q}, 4096);
  EXPECT_TRUE(small.shrunk);
  EXPECT_EQ(small.edge, 8);
  EXPECT_LE(small.voxels, 4096u);
}

TEST(TargetError, SidecarSparesASecondProbe) {
  openvdb::initialize();
  const Recipe recipe = loadRecipe(VDBAKE_SOURCE_DIR "/recipes/clouds.toml", {"domain.resolution=32"});
  const std::string dir = ::testing::TempDir() + "/vdbake_probe_sidecar";
  std::filesystem::remove_all(dir);
  job::ResolveOptions o;
  o.cacheDir = dir;
  const std::vector<ErrorTarget> target = {ErrorTarget{"density", 0.05}};
  const TargetResolution first = job::resolveTargetError(recipe, {0}, target, o);
  EXPECT_FALSE(first.figures.fromCache);
  const TargetResolution second = job::resolveTargetError(recipe, {0}, target, o);
  EXPECT_TRUE(second.figures.fromCache);
  EXPECT_EQ(second.choice.candidate, first.choice.candidate);
  EXPECT_EQ(second.choice.grids[0].estimate, first.choice.grids[0].estimate);
  EXPECT_EQ(second.figures.plan.boxes.size(), first.figures.plan.boxes.size());
  // The key holds the recipe hash (overrides included), the frames and the targets.
  const std::string key = probeCacheKey(recipe, {0}, formatTargets(target));
  EXPECT_NE(key, probeCacheKey(recipe, {0}, "density=0.04"));
  EXPECT_NE(key, probeCacheKey(recipe, {0, 5}, formatTargets(target)));
  const Recipe other = loadRecipe(VDBAKE_SOURCE_DIR "/recipes/clouds.toml", {"domain.resolution=32", "seed=12"});
  EXPECT_NE(key, probeCacheKey(other, {0}, formatTargets(target)));
  ProbeFigures ignored;
  EXPECT_FALSE(readProbeCache(probeCachePath(recipe, dir), probeCacheKey(other, {0}, formatTargets(target)), recipe, &ignored));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vdbake
