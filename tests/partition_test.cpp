// Farm parts: the partition's properties, and each part baked alone equals the single bake
// inside its box (voxels and active states), under every lever; the parts merged in memory
// equal the single bake tile for tile.

#include <gtest/gtest.h>

#include <openvdb/tools/Prune.h>

#include "bake/baker.h"
#include "bake/memory_estimate.h"
#include "bake/partition.h"
#include "io/grid_compare.h"
#include "scene/scene_kinds.h"

namespace vdbake {
namespace {

[[maybe_unused]] const bool kSceneKinds = (scene::registerSceneKinds(), true);

Domain cube(int64_t x, int64_t y, int64_t z) {
  Domain d;
  d.dims[0] = x;
  d.dims[1] = y;
  d.dims[2] = z;
  d.voxelSize = 1;
  return d;
}

/// Every voxel of the domain is in exactly one part, and inner boundaries are leaf-aligned.
void expectTiles(const Domain& d, const Partition& p) {
  ASSERT_EQ(p.parts.size(), static_cast<size_t>(p.count));
  uint64_t covered = 0;
  for (size_t i = 0; i < p.parts.size(); ++i) {
    const VoxelRange& r = p.parts[i];
    covered += rangeVoxels(r);
    for (int a = 0; a < 3; ++a) {
      EXPECT_LE(r.lo[a], r.hi[a]);
      EXPECT_EQ(r.lo[a] % p.alignment, 0);
      EXPECT_TRUE(r.hi[a] + 1 == d.dims[a] || (r.hi[a] + 1) % p.alignment == 0);
    }
    for (size_t j = 0; j < i; ++j) {
      bool overlap = true;
      for (int a = 0; a < 3; ++a) overlap = overlap && r.lo[a] <= p.parts[j].hi[a] && p.parts[j].lo[a] <= r.hi[a];
      EXPECT_FALSE(overlap) << "parts " << i + 1 << " and " << j + 1;
    }
  }
  EXPECT_EQ(covered, d.voxelCount());
}

TEST(Partition, FlameSplitsIntoFourLeafAlignedParts) {
  std::string why;
  const Domain flame = cube(60, 60, 80);
  for (int n : {1, 2, 3, 4, 5, 7, 8, 16, 100}) {
    const auto p = partitionDomain(flame, n, &why);
    ASSERT_TRUE(p) << n << ": " << why;
    expectTiles(flame, *p);
    EXPECT_EQ(p->alignment % 8, 0);
  }
  const auto four = partitionDomain(flame, 4, &why);
  EXPECT_EQ(four->alignment, 32);  // 64 leaves only 1 x 1 x 2 units: too few for four
  EXPECT_LE(static_cast<double>(four->largestVoxels()), 1.25 * static_cast<double>(flame.voxelCount()) / 4);
}

TEST(Partition, CoarserAlignmentWhereTheDomainAllows) {
  std::string why;
  const Domain big = cube(512, 512, 512);
  const auto p = partitionDomain(big, 4, &why);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->alignment, 128);
  EXPECT_EQ(p->largestVoxels(), big.voxelCount() / 4);
  expectTiles(big, *p);
  const auto huge = partitionDomain(cube(8192, 8192, 8192), 8, &why);
  ASSERT_TRUE(huge);
  EXPECT_EQ(huge->alignment, 4096);
}

TEST(Partition, PureFunctionOfDomainAndCount) {
  std::string why;
  const Domain d = cube(200, 90, 333);
  for (int n : {2, 6, 12, 30}) {
    const auto a = partitionDomain(d, n, &why);
    const auto b = partitionDomain(d, n, &why);
    ASSERT_TRUE(a && b);
    expectTiles(d, *a);
    for (size_t i = 0; i < a->parts.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(a->parts[i].lo[k], b->parts[i].lo[k]);
        EXPECT_EQ(a->parts[i].hi[k], b->parts[i].hi[k]);
      }
  }
}

TEST(Partition, RefusesMorePartsThanLeaves) {
  std::string why;
  EXPECT_FALSE(partitionDomain(cube(16, 16, 16), 9, &why));  // 2 x 2 x 2 leaves
  EXPECT_NE(why.find("cannot be split into 9"), std::string::npos) << why;
  EXPECT_TRUE(partitionDomain(cube(16, 16, 16), 8, &why));
  EXPECT_FALSE(partitionDomain(cube(16, 16, 16), 0, &why));
}

TEST(Partition, SuffixNamesPartAndCount) {
  EXPECT_EQ(partSuffix(3, 4), ".part03of04");
  EXPECT_EQ(partSuffix(7, 120), ".part007of120");
}

TEST(Partition, PartMemoryIsItsShareOfTheLeaves) {
  Recipe r = loadRecipe(VDBAKE_SOURCE_DIR "/recipes/flame.toml", {});
  std::string why;
  const auto p = partitionDomain(r.domain, 4, &why);
  uint64_t sum = 0;
  for (const VoxelRange& part : p->parts) {
    const uint64_t bytes = estimateBakeBytes(r, part);
    EXPECT_LT(bytes, estimateBakeBytes(r));
    sum += bytes;
  }
  // Leaf-aligned parts share no leaf, so the parts' estimates add up to the whole one.
  EXPECT_NEAR(static_cast<double>(sum), static_cast<double>(estimateBakeBytes(r)), 4.0 * p->parts.size());
  EXPECT_EQ(estimateBakeBytes(r, VoxelRange::whole(r.domain)), estimateBakeBytes(r));
}

/// The comparison the merge tests rely on sees a changed voxel, an inactive value, a tile and a class.
TEST(GridCompare, SeesEveryKindOfDifference) {
  openvdb::initialize();
  const Recipe r = loadRecipe(VDBAKE_SOURCE_DIR "/recipes/flame.toml", {"domain.voxel_size=0.04"});
  BakeOptions options;
  options.frame = 1;
  const BakeResult a = bake(r, options);
  const auto copy = [&a] {
    openvdb::GridPtrVec c;
    for (const auto& g : a.grids) c.push_back(g->deepCopyGrid());
    return c;
  };
  EXPECT_EQ(compareGridSets(a.grids, copy()), "");
  auto grid = [](openvdb::GridPtrVec& v) { return openvdb::gridPtrCast<openvdb::FloatGrid>(v[0]); };
  auto voxel = copy();
  auto leaf = grid(voxel)->tree().beginLeaf();
  const openvdb::Coord c = leaf->beginValueOn().getCoord();
  leaf->setValueOn(c, leaf->getValue(c) + 1e-6f);
  EXPECT_NE(compareGridSets(a.grids, voxel).find("values differ"), std::string::npos);
  auto hidden = copy();
  auto hiddenLeaf = grid(hidden)->tree().beginLeaf();
  if (auto off = hiddenLeaf->beginValueOff()) {
    hiddenLeaf->setValueOff(off.getCoord(), 0.5f);
    EXPECT_NE(compareGridSets(a.grids, hidden), "");
  }
  auto tile = copy();
  grid(tile)->tree().addTile(1, openvdb::Coord(-64, -64, -64), 0.25f, true);
  EXPECT_NE(compareGridSets(a.grids, tile), "");
  auto cls = copy();
  cls[0]->setGridClass(openvdb::GRID_LEVEL_SET);
  EXPECT_NE(compareGridSets(a.grids, cls).find("classes"), std::string::npos);
}

template <typename GridT>
void mergeInto(openvdb::GridBase& into, openvdb::GridBase& from) {
  if (auto* a = dynamic_cast<GridT*>(&into)) static_cast<GridT&>(*a).tree().merge(dynamic_cast<GridT&>(from).tree(),
                                                                                  openvdb::MERGE_ACTIVE_STATES);
}
template <typename GridT>
void pruneGrid(openvdb::GridBase& g) {
  if (auto* a = dynamic_cast<GridT*>(&g)) openvdb::tools::prune(a->tree());
}

struct Lever {
  const char* recipe;
  std::vector<std::string> sets;
  int parts;
  int64_t frame;
  bool cull;
  const char* preset;  ///< quality preset, or null for the recipe's
  int supersample = 0;  ///< > 0: this many samples per axis instead
};

class PartBake : public ::testing::TestWithParam<Lever> {
 protected:
  static void SetUpTestSuite() { openvdb::initialize(); }
};

TEST_P(PartBake, EachPartIsTheSingleBakeInItsBoxAndTheyMergeToIt) {
  const Lever& lever = GetParam();
  const Recipe r = loadRecipe(std::string(VDBAKE_SOURCE_DIR "/recipes/") + lever.recipe, lever.sets);
  BakeOptions options;
  options.threads = 2;
  options.frame = lever.frame;
  options.cull = lever.cull;
  if (lever.preset) {
    Quality q;
    ASSERT_TRUE(qualityPreset(lever.preset, &q));
    options.quality = q;
  }
  if (lever.supersample) {
    Quality q = options.quality ? *options.quality : r.quality;
    q.supersample = lever.supersample;
    options.quality = q;
  }
  const BakeResult whole = bake(r, options);
  std::string why;
  const auto partition = partitionDomain(r.domain, lever.parts, &why);
  ASSERT_TRUE(partition) << why;
  openvdb::GridPtrVec merged;
  for (size_t i = 0; i < partition->parts.size(); ++i) {
    const VoxelRange& box = partition->parts[i];
    BakeOptions partOptions = options;
    partOptions.region = box;
    BakeResult part = bake(r, partOptions);
    const openvdb::CoordBBox bbox(openvdb::Coord(int(box.lo[0]), int(box.lo[1]), int(box.lo[2])),
                                  openvdb::Coord(int(box.hi[0]), int(box.hi[1]), int(box.hi[2])));
    EXPECT_EQ(compareInBox(part.grids, whole.grids, bbox), "") << "part " << i + 1;
    if (merged.empty()) {
      merged = part.grids;
      continue;
    }
    for (size_t g = 0; g < merged.size(); ++g) {
      mergeInto<openvdb::FloatGrid>(*merged[g], *part.grids[g]);
      mergeInto<openvdb::Vec3SGrid>(*merged[g], *part.grids[g]);
    }
  }
  for (auto& g : merged) {
    pruneGrid<openvdb::FloatGrid>(*g);
    pruneGrid<openvdb::Vec3SGrid>(*g);
  }
  EXPECT_EQ(compareGridSets(merged, whole.grids), "");
}

INSTANTIATE_TEST_SUITE_P(
    Levers, PartBake,
    ::testing::Values(Lever{"flame.toml", {}, 4, 5, true, nullptr},                      // seamless loop
                      Lever{"flame.toml", {}, 7, 1, true, "final"},                      // 2^3, band limit
                      Lever{"clouds.toml", {"domain.voxel_size=0.03"}, 8, 0, true, nullptr},  // tiles
                      Lever{"clouds.toml", {"domain.voxel_size=0.03"}, 3, 0, false, nullptr},  // dense
                      Lever{"clouds.toml", {"domain.voxel_size=0.04"}, 4, 0, true, nullptr, 3},  // no tiles
                      Lever{"curl.toml", {"domain.voxel_size=0.04"}, 5, 0, true, "draft"},
                      Lever{"marble_bust.toml", {}, 4, 0, true, nullptr},
                      Lever{"bench/sparse.toml", {}, 8, 0, true, nullptr}));

}  // namespace
}  // namespace vdbake
