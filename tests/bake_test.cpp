// The bake end to end in memory and through files: determinism, sparsity, transforms, the NaN
// policy, far-from-origin precision, round trips and slices.

#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "bake/baker.h"
#include "io/atomic_file.h"
#include "io/bake_output.h"
#include "io/slice.h"
#include "io/vdb_file.h"
#include "scene/scene_kinds.h"

namespace vdbake {
namespace {

// The bundled recipes use the scene masks (mesh, level_set); as in main, they join the registry
// before anything reads it.
[[maybe_unused]] const bool kSceneKinds = (scene::registerSceneKinds(), true);

class Bake : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { openvdb::initialize(); }
};

const char* kMarble = R"toml(
name = "m"
seed = 3
[domain]
min = [-1, -1, -1]
max = [1, 1, 1]
voxel_size = 0.04
[fields.turb]
type = "turbulence"
frequency = 2.0
octaves = 5
[fields.veins]
type = "expr"
expr = "(1 + sin(6*x + turb/0.3)) / 2"
[grids.density]
field = "veins"
threshold = 0.3
[grids.color]
field = "veins"
ramp = [[0.0, "#000000"], [1.0, "#ffffff"]]
)toml";

openvdb::FloatGrid::ConstPtr floatGrid(const BakeResult& r, const std::string& name) {
  for (const auto& g : r.grids)
    if (g->getName() == name) return openvdb::gridConstPtrCast<openvdb::FloatGrid>(g);
  return nullptr;
}

/// Voxel-for-voxel equality of values and active states over both trees.
template <typename GridT>
bool sameVoxels(const GridT& a, const GridT& b) {
  if (a.activeVoxelCount() != b.activeVoxelCount()) return false;
  auto acc = b.getConstAccessor();
  for (auto it = a.cbeginValueOn(); it; ++it) {
    if (!acc.isValueOn(it.getCoord()) || acc.getValue(it.getCoord()) != *it) return false;
  }
  return true;
}

TEST_F(Bake, SameVoxelsAtAnyThreadCount) {
  const Recipe r = parseRecipe(kMarble, "m.toml", {});
  BakeOptions one, two, four;
  one.threads = 1;
  two.threads = 2;
  four.threads = 4;
  const BakeResult a = bake(r, one), b = bake(r, two), c = bake(r, four);
  ASSERT_EQ(a.grids.size(), 2u);
  for (size_t g = 0; g < a.grids.size(); ++g) {
    if (auto fa = openvdb::gridConstPtrCast<openvdb::FloatGrid>(a.grids[g])) {
      EXPECT_TRUE(sameVoxels(*fa, *openvdb::gridConstPtrCast<openvdb::FloatGrid>(b.grids[g])));
      EXPECT_TRUE(sameVoxels(*fa, *openvdb::gridConstPtrCast<openvdb::FloatGrid>(c.grids[g])));
    } else {
      auto ca = openvdb::gridConstPtrCast<openvdb::Vec3SGrid>(a.grids[g]);
      EXPECT_TRUE(sameVoxels(*ca, *openvdb::gridConstPtrCast<openvdb::Vec3SGrid>(b.grids[g])));
      EXPECT_TRUE(sameVoxels(*ca, *openvdb::gridConstPtrCast<openvdb::Vec3SGrid>(c.grids[g])));
    }
  }
}

TEST_F(Bake, BelowThresholdIsInactiveAndEmptyLeavesAreNotStored) {
  const Recipe r = parseRecipe(kMarble, "m.toml", {});
  const BakeResult res = bake(r, {});
  const auto d = floatGrid(res, "density");
  ASSERT_TRUE(d);
  EXPECT_GT(d->activeVoxelCount(), 0u);
  EXPECT_LT(d->activeVoxelCount(), r.domain.voxelCount());
  for (auto it = d->cbeginValueOn(); it; ++it) ASSERT_GE(*it, 0.3f);
  for (auto it = d->cbeginValueOff(); it; ++it) ASSERT_EQ(*it, 0.0f);
  for (auto leaf = d->tree().cbeginLeaf(); leaf; ++leaf) ASSERT_FALSE(leaf->isEmpty());
  // Color follows density's active voxels.
  auto c = openvdb::gridConstPtrCast<openvdb::Vec3SGrid>(res.grids[0]->getName() == "color" ? res.grids[0] : res.grids[1]);
  EXPECT_EQ(c->activeVoxelCount(), d->activeVoxelCount());
  EXPECT_EQ(d->getGridClass(), openvdb::GRID_FOG_VOLUME);
}

TEST_F(Bake, ConstantRegionsBecomeTiles) {
  const Recipe r = parseRecipe(R"toml(
[domain]
min = [0, 0, 0]
max = [1, 1, 1]
resolution = 128
[fields.one]
type = "constant"
value = 1.0
[grids.density]
field = "one"
)toml", "c.toml", {});
  const BakeResult res = bake(r, {});
  const auto d = floatGrid(res, "density");
  EXPECT_EQ(d->activeVoxelCount(), 128u * 128u * 128u);
  EXPECT_EQ(d->tree().leafCount(), 0u);  // all collapsed into tiles
}

TEST_F(Bake, TransformPutsVoxelCentresInsideTheDomain) {
  const Recipe r = parseRecipe(kMarble, "m.toml", {"grids.density.threshold=-1"});
  const BakeResult res = bake(r, {});
  const auto d = floatGrid(res, "density");
  const openvdb::CoordBBox box = d->evalActiveVoxelBoundingBox();
  EXPECT_EQ(box.min(), openvdb::Coord(0, 0, 0));
  EXPECT_EQ(box.max(), openvdb::Coord(49, 49, 49));
  const openvdb::Vec3d first = d->indexToWorld(openvdb::Coord(0, 0, 0));
  EXPECT_NEAR(first.x(), -1.0 + 0.02, 1e-12);
  const openvdb::Vec3d outer = d->indexToWorld(box.max().asVec3d() + openvdb::Vec3d(0.5));
  EXPECT_NEAR(outer.z(), 1.0, 1e-12);
}

TEST_F(Bake, NonFiniteValuesNeverReachAGrid) {
  const Recipe r = parseRecipe(R"toml(
[domain]
min = [-1, -1, -1]
max = [1, 1, 1]
resolution = 16
[fields.bad]
type = "expr"
expr = "x > 0 ? sqrt(-1) : 1/(x - x)"
[grids.density]
field = "bad"
)toml", "n.toml", {});
  const BakeResult res = bake(r, {});
  EXPECT_EQ(res.stats.nonFinite, 16u * 16u * 16u);
  const auto d = floatGrid(res, "density");
  for (auto it = d->cbeginValueAll(); it; ++it) ASSERT_TRUE(std::isfinite(*it));
}

/// Mean, deviation and the fraction of equal x-neighbours of a bake's density.
struct Stats {
  double mean = 0, dev = 0, equalNeighbours = 0;
};

Stats densityStats(const BakeResult& res) {
  const auto d = floatGrid(res, "density");
  auto acc = d->getConstAccessor();
  double n = 0, s = 0, s2 = 0, eq = 0;
  for (auto it = d->cbeginValueOn(); it; ++it) {
    n += 1;
    s += *it;
    s2 += double(*it) * *it;
    eq += acc.getValue(it.getCoord().offsetBy(1, 0, 0)) == *it;
  }
  Stats st;
  st.mean = s / n;
  st.dev = std::sqrt(s2 / n - st.mean * st.mean);
  st.equalNeighbours = eq / n;
  return st;
}

TEST_F(Bake, FarFromOriginLooksLikeTheOrigin) {
  const char* recipe = R"toml(
[domain]
min = [-0.5, -0.5, -0.5]
max = [0.5, 0.5, 0.5]
resolution = 48
[fields.n]
type = "fbm"
frequency = 6.0
octaves = 4
[grids.density]
field = "n"
)toml";
  const Stats home = densityStats(bake(parseRecipe(recipe, "f.toml", {}), {}));
  for (const char* far : {"domain.min=[1e9, -0.5, -0.5]", "domain.min=[-1e12, -0.5, -0.5]"}) {
    std::string max = std::string(far).find("1e12") != std::string::npos ? "domain.max=[-999999999999, 0.5, 0.5]"
                                                                          : "domain.max=[1000000001, 0.5, 0.5]";
    const Recipe r = parseRecipe(recipe, "f.toml", {far, max});
    const Stats away = densityStats(bake(r, {}));
    EXPECT_NEAR(away.dev, home.dev, 0.25 * home.dev) << far;
    EXPECT_NEAR(away.mean, home.mean, 0.5 * home.dev) << far;
    EXPECT_LT(away.equalNeighbours, 0.01) << far << ": blocky";
  }
}

TEST_F(Bake, FileRoundTripKeepsVoxelsAndMetadata) {
  const Recipe r = parseRecipe(kMarble, "m.toml", {});
  const BakeResult res = bake(r, {});
  const auto dir = std::filesystem::temp_directory_path() / "vdbake_roundtrip";
  std::filesystem::create_directories(dir);
  const OutputPaths paths = outputPaths(r, dir.string(), 0);
  const std::string key = "0123456789abcdef";  // job/bake_key.h makes real ones
  writeBakeOutputs(r, res, paths, key, false, 0, r.quality);
  EXPECT_TRUE(outputsUpToDate(paths, key));
  EXPECT_FALSE(outputsUpToDate(paths, "0123456789abcdee"));
  const VdbContents back = readVdb(paths.vdb);
  EXPECT_EQ(back.meta->metaValue<std::string>(meta::kRecipe), r.text);
  for (const auto& g : back.grids) {
    if (auto f = openvdb::gridConstPtrCast<openvdb::FloatGrid>(g)) {
      EXPECT_TRUE(sameVoxels(*f, *floatGrid(res, "density")));
    }
  }
  for (const auto& p : paths.previews) EXPECT_TRUE(std::filesystem::exists(p));
  std::filesystem::remove_all(dir);
}

TEST_F(Bake, HalfFloatsHalveTheFile) {
  const Recipe r = parseRecipe(kMarble, "m.toml", {"grids.density.threshold=-1"});
  const auto dir = std::filesystem::temp_directory_path() / "vdbake_half";
  std::filesystem::create_directories(dir);
  BakeOptions full, half;
  half.half = true;
  const auto fullRes = bake(r, full), halfRes = bake(r, half);
  openvdb::GridPtrVec onlyDensity = {floatGrid(fullRes, "density")->deepCopyGrid()};
  openvdb::GridPtrVec onlyDensityHalf = {floatGrid(halfRes, "density")->deepCopyGrid()};
  writeVdb((dir / "full.vdb").string(), onlyDensity, openvdb::MetaMap());
  writeVdb((dir / "half.vdb").string(), onlyDensityHalf, openvdb::MetaMap());
  const double ratio = double(std::filesystem::file_size(dir / "half.vdb")) / std::filesystem::file_size(dir / "full.vdb");
  EXPECT_LT(ratio, 0.7);
  const auto back = openvdb::gridPtrCast<openvdb::FloatGrid>(readVdb((dir / "half.vdb").string()).grids[0]);
  auto acc = floatGrid(fullRes, "density")->getConstAccessor();
  for (auto it = back->cbeginValueOn(); it; ++it) ASSERT_NEAR(*it, acc.getValue(it.getCoord()), 1e-3);
  std::filesystem::remove_all(dir);
}

TEST_F(Bake, FailedWriteKeepsTheEarlierFile) {
  const auto dir = std::filesystem::temp_directory_path() / "vdbake_atomic";
  std::filesystem::create_directories(dir);
  const std::string target = (dir / "a.vdb").string();
  { std::ofstream(target) << "good"; }
  {
    AtomicFile f(target);
    std::ofstream(f.tempPath()) << "half-written";
    // Destroyed without commit, as when a write throws.
  }
  std::ifstream in(target);
  std::string content;
  in >> content;
  EXPECT_EQ(content, "good");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()), 1);
  EXPECT_THROW(writeVdb((dir / "no" / "such" / "dir.vdb").string(), {}, openvdb::MetaMap()), std::runtime_error);
  std::filesystem::remove_all(dir);
}

TEST_F(Bake, SeamlessLoopFrameAfterTheLastIsTheFirst) {
  const char* recipe = R"toml(
[animation]
frames = [1, 6]
fps = 12
loop = true
[domain]
min = [-1, -1, -1]
max = [1, 1, 1]
resolution = 24
[fields.n]
type = "fbm"
velocity = [0, 0, 0.7]
[grids.density]
field = "n"
)toml";
  const Recipe looped = parseRecipe(recipe, "l.toml", {});
  const Recipe plain = parseRecipe(recipe, "l.toml", {"animation.loop=false"});
  auto at = [](const Recipe& r, int64_t frame) {
    BakeOptions o;
    o.frame = frame;
    return bake(r, o);
  };
  const auto first = floatGrid(at(looped, 1), "density");
  const auto second = floatGrid(at(looped, 2), "density");
  const auto wrapped = floatGrid(at(looped, 7), "density");
  EXPECT_TRUE(sameVoxels(*first, *wrapped));
  EXPECT_FALSE(sameVoxels(*first, *second));  // it does move
  // Without the loop the pattern just keeps moving.
  EXPECT_FALSE(sameVoxels(*floatGrid(at(plain, 1), "density"), *floatGrid(at(plain, 7), "density")));
  // Neighbouring frames differ by a small step everywhere, across the wrap as at any frame.
  auto maxStep = [](const openvdb::FloatGrid& a, const openvdb::FloatGrid& b) {
    float worst = 0;
    auto acc = b.getConstAccessor();
    for (auto it = a.cbeginValueOn(); it; ++it) worst = std::max(worst, std::fabs(*it - acc.getValue(it.getCoord())));
    return worst;
  };
  const float step12 = maxStep(*first, *second);
  const float step67 = maxStep(*floatGrid(at(looped, 6), "density"), *wrapped);
  EXPECT_LT(step67, 3.0f * step12);
}

/// Voxel-for-voxel equality of two bakes' grids.
void expectSameGrids(const BakeResult& a, const BakeResult& b, const std::string& what) {
  ASSERT_EQ(a.grids.size(), b.grids.size()) << what;
  for (size_t g = 0; g < a.grids.size(); ++g) {
    if (auto fa = openvdb::gridConstPtrCast<openvdb::FloatGrid>(a.grids[g])) {
      EXPECT_TRUE(sameVoxels(*fa, *openvdb::gridConstPtrCast<openvdb::FloatGrid>(b.grids[g]))) << what << " " << fa->getName();
    } else {
      auto va = openvdb::gridConstPtrCast<openvdb::Vec3SGrid>(a.grids[g]);
      EXPECT_TRUE(sameVoxels(*va, *openvdb::gridConstPtrCast<openvdb::Vec3SGrid>(b.grids[g]))) << what << " " << va->getName();
    }
  }
}

TEST_F(Bake, ProvenConstantNodesBecomeTilesBeforeEvaluation) {
  // A ball whose core saturates the clamp at exactly 1: the bounds prove the core constant, so
  // it is planned as tiles and never evaluated; the shell and the outside are evaluated/culled.
  const char* ball = R"toml(
[domain]
min = [0, 0, 0]
max = [1, 1, 1]
resolution = 160
[fields.n]
type = "fbm"
frequency = 3.0
octaves = 3
[fields.ball]
type = "expr"
expr = "clamp(8 * (0.4 + 0.03 * n - length(vec3(x - 0.5, y - 0.5, z - 0.5))), 0, 1)"
[grids.density]
field = "ball"
threshold = 0.01
[grids.color]
field = "ball"
mask = "density"
ramp = [[0.0, "#000000"], [1.0, "#ff8000"]]
[quality]
supersample = 1
)toml";
  for (const char* set : {"quality.supersample=1", "quality.supersample=2", "quality.supersample=3"}) {
    const Recipe r = parseRecipe(ball, "ball.toml", {set});
    BakeOptions dense;
    dense.cull = false;
    const BakeResult culled = bake(r, {}), all = bake(r, dense);
    expectSameGrids(culled, all, set);
    uint64_t tiles = 0;
    for (uint64_t t : culled.stats.cull.tiles) tiles += t;
    if (r.quality.supersample == 3) {
      EXPECT_EQ(tiles, 0u) << "a 27-sample average need not reproduce the constant exactly";
    } else {
      EXPECT_GT(tiles, 0u) << set;
      // Tiles are not evaluated: fewer leaves than culling alone would leave.
      EXPECT_LT(culled.stats.leavesEvaluated + tiles, culled.stats.cull.leavesTotal) << set;
      EXPECT_GT(floatGrid(culled, "density")->tree().activeTileCount(), 0u);
    }
  }
}

TEST_F(Bake, TilesNeverTrustTheDoubleReferenceOverTheFloatKernels) {
  // fBm at frequency 0 is one value everywhere, but the float kernels' value is not the double
  // reference's: its bounds carry the float tolerance, so no tile holds the reference value,
  // and a single-voxel region under band limiting bounds the octaves really evaluated.
  const Recipe r = parseRecipe(R"toml(
[domain]
min = [0, 0, 0]
max = [1, 1, 1]
resolution = 64
[fields.flat]
type = "fbm"
frequency = [0.0, 0.0, 0.0]
shift = [0.3, 0.1, 0.7]
[grids.density]
field = "flat"
)toml", "flat.toml", {});
  BakeOptions dense;
  dense.cull = false;
  const BakeResult culled = bake(r, {}), all = bake(r, dense);
  expectSameGrids(culled, all, "frequency 0");
  for (uint64_t t : culled.stats.cull.tiles) EXPECT_EQ(t, 0u);
  Quality draft;
  ASSERT_TRUE(qualityPreset("draft", &draft));
  const Recipe bumps = parseRecipe(kMarble, "m.toml", {});
  BakeOptions one, oneDense;
  one.quality = oneDense.quality = draft;
  one.region = oneDense.region = VoxelRange{{20, 21, 22}, {20, 21, 22}};
  oneDense.cull = false;
  expectSameGrids(bake(bumps, one), bake(bumps, oneDense), "one voxel, band limited");
}

TEST_F(Bake, CulledBakeEqualsDenseBakeForEveryBundledRecipe) {
  size_t recipes = 0;
  uint64_t culled = 0;
  for (const auto& dir : {std::string(VDBAKE_SOURCE_DIR) + "/recipes", std::string(VDBAKE_SOURCE_DIR) + "/recipes/gallery",
                          std::string(VDBAKE_SOURCE_DIR) + "/recipes/bench"}) {
    if (!std::filesystem::is_directory(dir)) continue;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (entry.path().extension() != ".toml") continue;
      // Coarse, so the suite stays fast; culling decisions happen at every resolution alike.
      const Recipe r = loadRecipe(entry.path().string(), {"domain.resolution=48"});
      BakeOptions dense, culledOptions;
      dense.cull = false;
      dense.frame = culledOptions.frame = r.animation.first;
      const BakeResult a = bake(r, culledOptions), b = bake(r, dense);
      expectSameGrids(a, b, entry.path().filename().string());
      // Culling skips only empty leaves: the leaves holding an active voxel are the dense bake's
      // (evaluated or tiles), and at most what was evaluated or tiled.
      EXPECT_EQ(a.stats.cull.leavesActive, b.stats.cull.leavesActive) << entry.path().filename().string();
      EXPECT_LE(b.stats.cull.leavesActive, b.stats.cull.leavesKept) << entry.path().filename().string();
      culled += a.stats.cull.leavesTotal - a.stats.cull.leavesKept;
      ++recipes;
    }
  }
  EXPECT_GE(recipes, 6u);
  EXPECT_GT(culled, 0u);  // the comparison means something: some recipe did cull
}

TEST_F(Bake, RegionHasTheFullBakesVoxelsThere) {
  const Recipe r = parseRecipe(kMarble, "m.toml", {});
  // Box faces between voxel centres, so rounding of a centre on a face cannot decide.
  const double lo[3] = {-0.31, 0.01, 0.21}, hi[3] = {0.45, 0.91, 0.31};
  BakeOptions part;
  part.region = voxelsInBox(r.domain, lo, hi);
  const auto full = floatGrid(bake(r, {}), "density");
  const auto region = floatGrid(bake(r, part), "density");
  ASSERT_GT(region->activeVoxelCount(), 0u);
  // Every voxel of the region bake is the full bake's; every active full-bake voxel whose
  // centre lies in the box is in the region bake.
  auto fullAcc = full->getConstAccessor();
  for (auto it = region->cbeginValueOn(); it; ++it) {
    ASSERT_TRUE(fullAcc.isValueOn(it.getCoord()));
    ASSERT_EQ(fullAcc.getValue(it.getCoord()), *it);
  }
  auto regionAcc = region->getConstAccessor();
  uint64_t inside = 0;
  for (auto it = full->cbeginValueOn(); it; ++it) {
    const openvdb::Vec3d w = full->indexToWorld(it.getCoord());
    bool in = true;
    for (int a = 0; a < 3; ++a) in = in && w[a] >= lo[a] && w[a] <= hi[a];
    if (!in) continue;
    ++inside;
    ASSERT_TRUE(regionAcc.isValueOn(it.getCoord()));
  }
  EXPECT_EQ(inside, region->activeVoxelCount());
}

TEST_F(Bake, SupersamplingAveragesTheVoxelsCell) {
  const char* recipe = R"toml(
[domain]
min = [0, 0, 0]
max = [1, 1, 1]
resolution = 16
[fields.ramp]
type = "expr"
expr = "x + 2 * y"
[fields.edge]
type = "stripes"
width = 0.1
[grids.density]
field = "ramp"
[grids.temperature]
field = "edge"
mask = "density"
)toml";
  const Recipe r = parseRecipe(recipe, "s.toml", {});
  BakeOptions point, super;
  Quality q;
  qualityPreset("reference", &q);
  super.quality = q;
  const auto a = bake(r, point), b = bake(r, super);
  // A linear field's cell average is its centre value.
  auto pa = floatGrid(a, "density"), pb = floatGrid(b, "density");
  auto acc = pb->getConstAccessor();
  for (auto it = pa->cbeginValueOn(); it; ++it) ASSERT_NEAR(*it, acc.getValue(it.getCoord()), 1e-6);
  // Hard stripes: voxels a stripe edge crosses get the covered fraction (4^3 samples), not 0 or 1.
  size_t partial = 0;
  for (auto it = floatGrid(b, "temperature")->cbeginValueOn(); it; ++it) partial += *it > 0.01f && *it < 0.99f;
  EXPECT_GT(partial, 100u);
  for (auto it = floatGrid(a, "temperature")->cbeginValueOn(); it; ++it) ASSERT_TRUE(*it == 0.0f || *it == 1.0f);
}

TEST_F(Bake, SliceSamplesTheGridPlane) {
  const Recipe r = parseRecipe(kMarble, "m.toml", {});
  const BakeResult res = bake(r, {});
  const SliceImage img = sliceGrids(res.grids, domainIndexBox(r.domain), 2, 0.1);
  EXPECT_EQ(img.width, 50);
  EXPECT_EQ(img.height, 50);
  ASSERT_EQ(img.channels.size(), 4u);
  const auto d = floatGrid(res, "density");
  // z = 0.1 is voxel k = round((0.1 - (-1)) / 0.04 - 0.5) = 27; top row is y = 49.
  const size_t yChannel = img.channels[0] == "Y" ? 0 : 3;
  EXPECT_EQ(img.data[yChannel][0 * 50 + 7], d->tree().getValue(openvdb::Coord(7, 49, 27)));
  EXPECT_EQ(img.data[yChannel][10 * 50 + 3], d->tree().getValue(openvdb::Coord(3, 39, 27)));
}

TEST_F(Bake, SliceOfFireAloneAlsoHasY) {
  // Blender shows only Y / RGB layers of an EXR: flame without density gets a Y copy.
  const Recipe r = parseRecipe(R"toml(
[domain]
min = [-1, -1, -1]
max = [1, 1, 1]
resolution = 16
[fields.fire]
type = "expr"
expr = "0.5 + 0.5 * x"
[fields.heat]
type = "expr"
expr = "0.25 + 0.25 * y"
[grids.flame]
field = "fire"
[grids.temperature]
field = "heat"
)toml", "f.toml", {});
  const BakeResult res = bake(r, {});
  const SliceImage img = sliceGrids(res.grids, domainIndexBox(r.domain), 2, 0.0);
  ASSERT_EQ(img.channels, (std::vector<std::string>{"flame", "temperature", "Y"}));
  EXPECT_EQ(img.data[2], img.data[0]);
  // With density, Y stays density's and nothing is added.
  const Recipe m = parseRecipe(kMarble, "m.toml", {});
  const SliceImage mi = sliceGrids(bake(m, {}).grids, domainIndexBox(m.domain), 2, 0.0);
  EXPECT_EQ(std::count(mi.channels.begin(), mi.channels.end(), "Y"), 1);
}

// Two vector grids in one slice (color and velocity both preview as R G B): the second goes into
// an EXR layer of its own name, so neither hides the other, and the colour stays the image's RGB.
TEST_F(Bake, SliceChannelsOfTwoVectorGridsDoNotCollide) {
  const Recipe r = parseRecipe(R"toml(
[domain]
min = [-1, -1, -1]
max = [1, 1, 1]
resolution = 8
[fields.c]
type = "expr"
expr = "0.5 + 0.25 * x"
[fields.v]
type = "expr"
expr = "-2 * y"
[grids.color]
field = "c"
ramp = "blackbody"
[grids.velocity]
fields = ["v", "v", "v"]
)toml", "cv.toml", {});
  const BakeResult res = bake(r, {});
  const SliceImage img = sliceGrids(res.grids, domainIndexBox(r.domain), 2, 0.0);
  ASSERT_EQ(img.channels, (std::vector<std::string>{"R", "G", "B", "velocity.R", "velocity.G", "velocity.B"}));
  const auto minmax = std::minmax_element(img.data[3].begin(), img.data[3].end());
  EXPECT_LT(*minmax.first, 0.0f);  // the velocity's own values, not the colour's [0, 1]
  EXPECT_GT(*minmax.second, 1.0f);
}

// A bake of every grid of the grid-type table writes what the table says: value type, grid class
// and vector type in OpenVDB's own names (so a misspelt name in the table, which OpenVDB would
// read as "unknown", fails here), and slices with the type's channels.
TEST_F(Bake, GridsAreWhatTheGridTypeTableSays) {
  std::string text = "[domain]\nmin = [-1, -1, -1]\nmax = [1, 1, 1]\nresolution = 8\n[fields.c]\ntype = \"expr\"\n"
                     "expr = \"0.5 + 0.25 * x\"\n";
  for (const GridType& t : gridTypes()) {
    text += "[grids." + t.name + "]\n";
    text += t.kind == GridKind::kVector ? "fields = [\"c\", \"c\", \"c\"]\n" : "field = \"c\"\n";
    if (t.kind == GridKind::kColor) text += "ramp = \"blackbody\"\n";
  }
  const Recipe r = parseRecipe(text, "all.toml", {});
  const BakeResult res = bake(r, {});
  ASSERT_EQ(res.grids.size(), gridTypes().size());
  for (size_t i = 0; i < res.grids.size(); ++i) {
    const openvdb::GridBase& g = *res.grids[i];
    ASSERT_NE(findGridType(g.getName()), nullptr) << g.getName();
    const GridType& t = *findGridType(g.getName());
    SCOPED_TRACE(t.name);
    EXPECT_EQ(g.valueType(), t.valueType);
    EXPECT_EQ(openvdb::GridBase::gridClassToString(g.getGridClass()), t.gridClass.empty() ? "unknown" : t.gridClass);
    EXPECT_EQ(openvdb::GridBase::vecTypeToString(g.getVectorType()), t.vectorType.empty() ? "invariant" : t.vectorType);
    EXPECT_EQ(gridValueBytes(t.kind), t.valueType == "float" ? sizeof(float) : sizeof(openvdb::Vec3s));
    const SliceImage img = sliceGrids({res.grids[i]}, domainIndexBox(r.domain), 2, 0.0);
    std::vector<std::string> expected = t.previewChannels;
    if (std::find(expected.begin(), expected.end(), "Y") == expected.end() && t.kind == GridKind::kScalar)
      expected.push_back("Y");  // a float grid alone also shows as Y
    EXPECT_EQ(img.channels, expected);
  }
}

}  // namespace
}  // namespace vdbake
