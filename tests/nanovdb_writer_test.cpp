// The NanoVDB writer (io/nanovdb_writer.h) read back by NanoVDB itself: every grid, the same
// active voxels, values equal to the .vdb's (as the .vdb stores them: half bakes too), the
// fixed-point codecs within half a quantum of each leaf's range, fpN within its tolerance and
// its budget; a grid type NanoVDB cannot hold writes nothing. Its own binary: NanoVDB's headers
// are heavy, and only this test needs them to read.
#include <cmath>
#include <filesystem>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include <nanovdb/util/IO.h>

#include "bake/baker.h"
#include "io/atomic_file.h"
#include "io/nanovdb_budget.h"
#include "io/nanovdb_writer.h"
#include "io/vdb_file.h"
#include "recipe/recipe.h"

namespace vdbake {
namespace {

namespace fs = std::filesystem;

// Density, a color and a velocity: the three kinds of grid a bake writes, 48^3 voxels.
const char* kRecipe = R"toml(
name = "swirl"
seed = 3
[domain]
min = [-1, -1, -1]
max = [1, 1, 1]
voxel_size = 0.04
[fields.n]
type = "fbm"
frequency = 2.0
octaves = 4
[fields.d]
type = "expr"
expr = "0.5 + 0.5 * n - 0.3 * length(p)"
[fields.vy]
type = "expr"
expr = "n * 2 - 1"
[grids.density]
field = "d"
threshold = 0.3
[grids.color]
field = "n"
ramp = [[0.0, "#203040"], [1.0, "#f0e0d0"]]
[grids.velocity]
fields = ["n", "vy", "d"]
)toml";

struct NanoWrite : ::testing::Test {
  fs::path dir;
  void SetUp() override {
    openvdb::initialize();
    dir = fs::temp_directory_path() / ("vdbake_nanovdb_" + std::to_string(::getpid()));
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }

  /// Bakes the recipe, writes the .vdb and reads it back: the grids as the file holds them.
  openvdb::GridPtrVec bakeAndReadBack(bool half, openvdb::GridPtrVec* inMemory = nullptr) {
    const Recipe r = parseRecipe(kRecipe, "swirl.toml", {});
    BakeOptions o;
    o.half = half;
    const BakeResult res = bake(r, o);
    if (inMemory) *inMemory = res.grids;
    const std::string vdb = (dir / (half ? "half.vdb" : "full.vdb")).string();
    writeVdb(vdb, res.grids, openvdb::MetaMap());
    return readVdb(vdb).grids;
  }

  NanoWriteReport write(const std::string& name, const openvdb::GridPtrVec& grids, const NanoWriteOptions& o) {
    AtomicFile out((dir / name).string());
    NanoWriteReport r = writeNanoVdb(out, grids, o);
    out.commit();
    return r;
  }

  std::vector<nanovdb::GridHandle<>> readBack(const std::string& name) {
    return nanovdb::io::readGrids((dir / name).string());
  }
};

const openvdb::GridBase::Ptr& gridNamed(const openvdb::GridPtrVec& grids, const std::string& name) {
  for (const auto& g : grids)
    if (g->getName() == name) return g;
  throw std::runtime_error("no grid " + name);
}

/// For every active voxel of `vdb`: the NanoVDB value within `bound(leaf range)` of it, and
/// active there; the active counts equal. Returns the largest error seen.
template <typename NanoBuildT, typename BoundT>
double checkFloatGrid(const openvdb::FloatGrid& vdb, const nanovdb::GridHandle<>& h, BoundT bound) {
  const auto* nano = h.grid<NanoBuildT>();
  EXPECT_NE(nano, nullptr) << vdb.getName();
  if (!nano) return HUGE_VAL;
  EXPECT_EQ(nano->activeVoxelCount(), vdb.activeVoxelCount()) << vdb.getName();
  EXPECT_EQ(std::string(nano->gridName()), vdb.getName());
  auto acc = nano->getAccessor();
  double worst = 0;
  for (auto leaf = vdb.tree().cbeginLeaf(); leaf; ++leaf) {
    float lo = HUGE_VALF, hi = -HUGE_VALF;  // the codecs quantize over all 512 values of a leaf
    for (openvdb::Index i = 0; i < 512; ++i) {
      lo = std::min(lo, leaf->getValue(i));
      hi = std::max(hi, leaf->getValue(i));
    }
    const double allowed = bound(static_cast<double>(hi) - lo);
    for (auto v = leaf->cbeginValueOn(); v; ++v) {
      const auto c = v.getCoord();
      const nanovdb::Coord n(c.x(), c.y(), c.z());
      EXPECT_TRUE(acc.isActive(n));
      const double e = std::fabs(static_cast<double>(acc.getValue(n)) - *v);
      worst = std::max(worst, e);
      if (e > allowed) {
        ADD_FAILURE() << vdb.getName() << " at " << c << ": error " << e << " > " << allowed;
        return worst;
      }
    }
  }
  for (auto t = vdb.tree().cbeginValueOn(); t; ++t) {
    if (t.isVoxelValue()) continue;
    const auto c = t.getCoord();
    EXPECT_EQ(acc.getValue(nanovdb::Coord(c.x(), c.y(), c.z())), *t) << "tile at " << c;
  }
  return worst;
}

void checkVectorGridExact(const openvdb::Vec3SGrid& vdb, const nanovdb::GridHandle<>& h) {
  const auto* nano = h.grid<nanovdb::Vec3f>();
  ASSERT_NE(nano, nullptr) << vdb.getName() << " is not a Vec3f grid";
  EXPECT_EQ(nano->activeVoxelCount(), vdb.activeVoxelCount());
  auto acc = nano->getAccessor();
  for (auto v = vdb.cbeginValueOn(); v; ++v) {
    const auto c = v.getCoord();
    const nanovdb::Coord n(c.x(), c.y(), c.z());
    ASSERT_TRUE(acc.isActive(n));
    const nanovdb::Vec3f got = acc.getValue(n);
    for (int i = 0; i < 3; ++i) ASSERT_EQ(got[i], (*v)[i]) << vdb.getName() << " at " << c;
  }
}

const NanoGridReport& reportOf(const NanoWriteReport& r, const std::string& grid) {
  for (const auto& g : r.grids)
    if (g.grid == grid) return g;
  throw std::runtime_error("no report of " + grid);
}

const nanovdb::GridHandle<>& handleNamed(const std::vector<nanovdb::GridHandle<>>& hs, const std::string& name) {
  for (const auto& h : hs)
    if (h.gridMetaData()->shortGridName() == name) return h;
  throw std::runtime_error("no NanoVDB grid " + name);
}

TEST_F(NanoWrite, FloatIsTheVdbExactlyAndEveryGridIsThere) {
  for (bool half : {false, true}) {
    openvdb::GridPtrVec inMemory;
    const openvdb::GridPtrVec file = bakeAndReadBack(half, &inMemory);
    const std::string name = half ? "half.nvdb" : "full.nvdb";
    // Written from the bake in memory: a half bake's values must still be the file's.
    const NanoWriteReport r = write(name, inMemory, {});
    EXPECT_EQ(r.bytes, fs::file_size(dir / name));
    const auto handles = readBack(name);
    ASSERT_EQ(handles.size(), 3u);
    for (const auto& g : r.grids) EXPECT_EQ(g.maxError, 0.0) << g.grid;
    const auto& density = *openvdb::gridPtrCast<openvdb::FloatGrid>(gridNamed(file, "density"));
    ASSERT_GT(density.activeVoxelCount(), 1000u);
    EXPECT_EQ(checkFloatGrid<float>(density, handleNamed(handles, "density"), [](double) { return 0.0; }), 0.0);
    checkVectorGridExact(*openvdb::gridPtrCast<openvdb::Vec3SGrid>(gridNamed(file, "color")), handleNamed(handles, "color"));
    checkVectorGridExact(*openvdb::gridPtrCast<openvdb::Vec3SGrid>(gridNamed(file, "velocity")),
                         handleNamed(handles, "velocity"));
  }
}

TEST_F(NanoWrite, FixedPointCodecsStayWithinHalfAQuantumOfTheLeafRange) {
  const openvdb::GridPtrVec file = bakeAndReadBack(false);
  const auto& density = *openvdb::gridPtrCast<openvdb::FloatGrid>(gridNamed(file, "density"));
  struct Case {
    NanoCodec codec;
    double levels;
  };
  uint64_t lastBytes = UINT64_MAX;
  for (const Case c : {Case{NanoCodec::kFp16, 65535}, Case{NanoCodec::kFp8, 255}, Case{NanoCodec::kFp4, 15}}) {
    NanoWriteOptions o;
    o.codec = c.codec;
    const std::string name = std::string(nanoCodecName(c.codec)) + ".nvdb";
    const NanoWriteReport r = write(name, file, o);
    const auto handles = readBack(name);
    // Rounding to nearest: half a quantum, plus float rounding in the encode and decode.
    auto bound = [&](double range) { return range / c.levels * 0.5 * (1 + 1e-5) + 1e-7; };
    double worst = 0;
    switch (c.codec) {
      case NanoCodec::kFp16: worst = checkFloatGrid<nanovdb::Fp16>(density, handleNamed(handles, "density"), bound); break;
      case NanoCodec::kFp8: worst = checkFloatGrid<nanovdb::Fp8>(density, handleNamed(handles, "density"), bound); break;
      default: worst = checkFloatGrid<nanovdb::Fp4>(density, handleNamed(handles, "density"), bound); break;
    }
    EXPECT_GT(worst, 0.0) << name << " quantized nothing";
    EXPECT_EQ(reportOf(r, "density").stored, nanoCodecName(c.codec));
    EXPECT_NEAR(reportOf(r, "density").maxError, worst, 1e-12) << "the report measures what NanoVDB reads";
    // Vectors stay float, exactly.
    checkVectorGridExact(*openvdb::gridPtrCast<openvdb::Vec3SGrid>(gridNamed(file, "color")), handleNamed(handles, "color"));
    EXPECT_LT(r.bytes, lastBytes) << name << " is no smaller than the wider codec";
    lastBytes = r.bytes;
  }
}

TEST_F(NanoWrite, FpNKeepsTheAddedRmseWithinItsBudget) {
  const openvdb::GridPtrVec file = bakeAndReadBack(false);
  const auto& density = *openvdb::gridPtrCast<openvdb::FloatGrid>(gridNamed(file, "density"));
  const uint64_t domain = 50ull * 50 * 50;
  for (double budget : {1e-2, 1e-3, 1e-4}) {
    NanoWriteOptions o;
    o.codec = NanoCodec::kFpN;
    o.budgets = {{"density", budget}};
    o.domainVoxels = domain;
    const NanoWriteReport r = write("fpn.nvdb", file, o);
    const NanoGridReport& d = reportOf(r, "density");
    EXPECT_EQ(d.stored, "fpN") << budget;
    EXPECT_LE(d.rmse, budget);
    const auto handles = readBack("fpn.nvdb");
    // Every voxel within the chosen tolerance (16 bits were enough at these budgets), and the
    // RMSE over the domain, recomputed from what NanoVDB reads, is the report's.
    const double worst = checkFloatGrid<nanovdb::FpN>(density, handleNamed(handles, "density"),
                                                      [&](double) { return d.tolerance * (1 + 1e-6); });
    EXPECT_GT(worst, 0.0);
    const auto* nano = handleNamed(handles, "density").grid<nanovdb::FpN>();
    auto acc = nano->getAccessor();
    double squares = 0;
    for (auto v = density.cbeginValueOn(); v; ++v) {
      const auto c = v.getCoord();
      const double e = acc.getValue(nanovdb::Coord(c.x(), c.y(), c.z())) - *v;
      squares += e * e * static_cast<double>(v.getVoxelCount());
    }
    EXPECT_NEAR(std::sqrt(squares / static_cast<double>(domain)), d.rmse, d.rmse * 1e-9 + 1e-15);
  }
  // A grid without a budget, and every vector grid, is stored as float.
  NanoWriteOptions o;
  o.codec = NanoCodec::kFpN;
  const NanoWriteReport r = write("nobudget.nvdb", file, o);
  for (const auto& g : r.grids) EXPECT_EQ(g.maxError, 0.0) << g.grid << " " << g.stored;
  EXPECT_EQ(reportOf(r, "density").stored, "float");
}

TEST_F(NanoWrite, BudgetComesFromTheBakesTargetAndExpectedError) {
  openvdb::MetaMap m;
  m.insertMeta("vdbake:target_error", openvdb::StringMetadata("density=0.001,flame=0.01"));
  m.insertMeta("vdbake:expected_error", openvdb::StringMetadata("density RMSE <= 0.0006 (probe), flame RMSE <= 0.01 (probe)"));
  m.insertMeta(meta::kDomainMin, openvdb::Vec3DMetadata(openvdb::Vec3d(-1, -1, 0)));
  m.insertMeta(meta::kDomainMax, openvdb::Vec3DMetadata(openvdb::Vec3d(1, 1, 0.5)));
  m.insertMeta(meta::kVoxelSize, openvdb::DoubleMetadata(0.25));
  const NanoBudgets b = nanoBudgetsOf(m);
  EXPECT_EQ(b.domainVoxels, 8u * 8 * 2);
  ASSERT_EQ(b.grids.size(), 2u);
  EXPECT_EQ(b.grids[0].grid, "density");
  EXPECT_NEAR(b.grids[0].added, 0.0008, 1e-15);  // sqrt(0.001^2 - 0.0006^2)
  EXPECT_EQ(b.grids[0].samplingKey, "vdbake:expected_error");
  EXPECT_EQ(b.grids[1].added, 0.0);  // the sampling spent it all
  EXPECT_TRUE(nanoBudgetsOf(openvdb::MetaMap()).grids.empty());
  // A measured error (bake --verify) above the probe's bound is the one spent.
  m.insertMeta("vdbake:measured_error", openvdb::StringMetadata("density RMSE 0.0008 <= 0.001 (verify, 8 boxes of 16^3)"));
  const NanoBudgets measured = nanoBudgetsOf(m);
  EXPECT_NEAR(measured.grids[0].added, 0.0006, 1e-15);
  EXPECT_EQ(measured.grids[0].samplingKey, "vdbake:measured_error");
}

TEST_F(NanoWrite, AGridTypeNanoVdbCannotHoldWritesNothing) {
  openvdb::GridPtrVec grids = bakeAndReadBack(false);
  auto odd = openvdb::Vec3IGrid::create();
  odd->setName("ids");
  odd->tree().setValue(openvdb::Coord(1, 2, 3), openvdb::Vec3i(1, 2, 3));
  grids.push_back(odd);
  const fs::path target = dir / "odd.nvdb";
  try {
    AtomicFile out(target.string());
    writeNanoVdb(out, grids, {});
    FAIL() << "wrote a vec3i grid";
  } catch (const NanoVdbInputError& e) {
    EXPECT_NE(std::string(e.what()).find("grid 'ids' is vec3i"), std::string::npos) << e.what();
  }
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().extension(), ".vdb") << e.path();
}

TEST_F(NanoWrite, CodecNames) {
  for (const char* n : {"float", "fp16", "fp8", "fp4", "fpN"}) {
    ASSERT_TRUE(nanoCodecNamed(n)) << n;
    EXPECT_STREQ(nanoCodecName(*nanoCodecNamed(n)), n);
  }
  EXPECT_FALSE(nanoCodecNamed("fp32"));
  EXPECT_FALSE(nanoCodecNamed("FP16"));
}

}  // namespace
}  // namespace vdbake
