// The parallel leaf writer (io/parallel_leaf_writer.h) writes the bytes a plain
// openvdb::io::File::write writes, for every grid kind a bake produces.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <typeinfo>
#include <utility>

#include <gtest/gtest.h>

#include "io/parallel_leaf_writer.h"
#include "io/vdb_file.h"

namespace vdbake {
namespace {

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string uniqueTag(const std::string& path) {
  openvdb::io::File f(path);
  f.open(false);
  std::string tag = f.getUniqueTag();
  f.close();
  return tag;
}

// A value that varies per voxel in a way Blosc cannot flatten, with a few inactive voxels of
// two distinct values so the active-mask compression writes its selection mask too.
float valueAt(const openvdb::Coord& c) {
  const unsigned h = (static_cast<unsigned>(c.x()) * 73856093u) ^ (static_cast<unsigned>(c.y()) * 19349663u) ^
                     (static_cast<unsigned>(c.z()) * 83492791u);
  return static_cast<float>(h % 100000) * 1e-4f - 3.0f;
}

template <typename GridT, typename Make>
typename GridT::Ptr makeGrid(const std::string& name, Make value) {
  auto grid = GridT::create(value(openvdb::Coord(0)) * 0);
  grid->setName(name);
  grid->setTransform(openvdb::math::Transform::createLinearTransform(0.25));
  auto acc = grid->getAccessor();
  // 80³ voxels: 1000 leaves, several of the writer's chunks (a chunk is 128 float leaves); most
  // hold two distinct inactive values, which OpenVDB's own leaf writer writes.
  for (int x = -40; x < 40; ++x)
    for (int y = -40; y < 40; ++y)
      for (int z = -40; z < 40; ++z) {
        const openvdb::Coord c(x, y, z);
        if ((x + 2 * y + 3 * z) % 97 == 0) {
          acc.setValueOff(c, (x & 1) ? value(c) * 0 + value(openvdb::Coord(1)) : value(c) * 0);
        } else {
          acc.setValue(c, value(c));
        }
      }
  // Leaves the fast float path writes (io/fast_leaf_buffers.h): 64 fully active ones, and
  // partial ones whose inactive voxels all hold the background.
  for (int x = 200; x < 232; ++x)
    for (int y = 0; y < 32; ++y)
      for (int z = 0; z < 32; ++z) {
        acc.setValue(openvdb::Coord(x, y, z), value(openvdb::Coord(x, y, z)));
        if ((x * 7 + y * 3 + z) % 5 != 0) acc.setValue(openvdb::Coord(x, y + 64, z), value(openvdb::Coord(z, x, y)));
      }
  // Tiles next to the leaves: a 128³ active tile and a 16³ one at the second level.
  grid->tree().addTile(2, openvdb::Coord(4096, 0, 0), value(openvdb::Coord(7)), true);
  grid->tree().addTile(1, openvdb::Coord(0, 4096, 0), value(openvdb::Coord(9)), true);
  return grid;
}

class ParallelLeafWriter : public ::testing::Test {
 protected:
  void SetUp() override {
    openvdb::initialize();
    dir = std::filesystem::temp_directory_path() / ("vdbake_parallel_leaves_" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }

  openvdb::GridPtrVec grids() const {
    auto density = makeGrid<openvdb::FloatGrid>("density", [](const openvdb::Coord& c) { return valueAt(c); });
    auto half = makeGrid<openvdb::FloatGrid>("half", [](const openvdb::Coord& c) { return valueAt(c) * 0.5f; });
    half->setSaveFloatAsHalf(true);
    auto color = makeGrid<openvdb::Vec3SGrid>("color", [](const openvdb::Coord& c) {
      return openvdb::Vec3s(valueAt(c), valueAt(c.offsetBy(1)), valueAt(c.offsetBy(2)));
    });
    auto empty = openvdb::FloatGrid::create(0.0f);
    empty->setName("empty");
    auto tilesOnly = openvdb::FloatGrid::create(0.0f);
    tilesOnly->setName("tiles");
    tilesOnly->tree().addTile(2, openvdb::Coord(0), 1.5f, true);
    return {density, half, color, empty, tilesOnly};
  }

  std::filesystem::path dir;
};

TEST_F(ParallelLeafWriter, WritesTheBytesOfAPlainFileWrite) {
  const openvdb::GridPtrVec in = grids();
  openvdb::MetaMap meta;
  meta.insertMeta(meta::kRecipe, openvdb::StringMetadata("kind = \"fbm\"\n"));
  meta.insertMeta(meta::kSeed, openvdb::Int32Metadata(7));

  // Blosc, and the active mask alone (what `auto` writes when Blosc does not pay).
  const std::pair<VdbCompression, uint32_t> compressions[] = {
      {VdbCompression::kBlosc, openvdb::io::COMPRESS_BLOSC | openvdb::io::COMPRESS_ACTIVE_MASK},
      {VdbCompression::kNone, openvdb::io::COMPRESS_ACTIVE_MASK}};
  for (const auto& [ourCompression, flags] : compressions) {
    SCOPED_TRACE(compressionName(ourCompression));
    const std::string ours = (dir / "ours.vdb").string();
    const std::string plain = (dir / "plain.vdb").string();
    VdbWriteOptions options;
    options.compression = ourCompression;
    writeVdb(ours, in, meta, options);
    openvdb::io::File file(plain);
    file.setCompression(flags);
    file.write(in, meta);
    file.close();

    // Every archive header carries a fresh random UUID; all other bytes must agree.
    std::string a = readAll(ours);
    const std::string b = readAll(plain);
    const std::string tagA = uniqueTag(ours), tagB = uniqueTag(plain);
    ASSERT_EQ(tagA.size(), 36u);
    const size_t at = a.find(tagA);
    ASSERT_NE(at, std::string::npos);
    ASSERT_EQ(at, b.find(tagB));
    a.replace(at, tagA.size(), tagB);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_TRUE(a == b) << "first difference at byte " << std::mismatch(a.begin(), a.end(), b.begin()).first - a.begin();

    // And it reads back as the same grids.
    const VdbContents back = readVdb(ours);
    ASSERT_EQ(back.grids.size(), in.size());
    openvdb::FloatGrid::Ptr density, half;
    for (const auto& g : back.grids) {
      if (g->getName() == "density") density = openvdb::gridPtrCast<openvdb::FloatGrid>(g);
      if (g->getName() == "half") half = openvdb::gridPtrCast<openvdb::FloatGrid>(g);
    }
    ASSERT_TRUE(density && half);
    EXPECT_EQ(density->activeVoxelCount(), in[0]->activeVoxelCount());
    for (const openvdb::Coord c : {openvdb::Coord(3, -5, 11), openvdb::Coord(201, 7, 30)})
      EXPECT_EQ(density->tree().getValue(c), valueAt(c));
    // (210, 6 + 64, 3) of the partial block holds the value of (3, 210, 6), stored as half.
    const float stored = openvdb::math::half(valueAt(openvdb::Coord(3, 210, 6)) * 0.5f);
    EXPECT_EQ(half->tree().getValue(openvdb::Coord(210, 70, 3)), stored);
  }
}

TEST_F(ParallelLeafWriter, AutoKeepsBloscOnlyWhereItPays) {
  namespace io = openvdb::io;
  // Hashed values do not compress; a constant field does.
  const openvdb::GridPtrVec noisy = grids();
  EXPECT_EQ(archiveCompression(noisy, VdbCompression::kAuto), io::COMPRESS_ACTIVE_MASK);
  auto flat = makeGrid<openvdb::FloatGrid>("flat", [](const openvdb::Coord&) { return 0.75f; });
  EXPECT_EQ(archiveCompression({flat}, VdbCompression::kAuto), io::COMPRESS_BLOSC | io::COMPRESS_ACTIVE_MASK);
  EXPECT_EQ(archiveCompression(noisy, VdbCompression::kBlosc), io::COMPRESS_BLOSC | io::COMPRESS_ACTIVE_MASK);
  EXPECT_EQ(archiveCompression({flat}, VdbCompression::kNone), io::COMPRESS_ACTIVE_MASK);
  // Tiles only: the tile tables are the file, and Blosc shrinks them.
  auto tiles = openvdb::FloatGrid::create(0.0f);
  tiles->tree().addTile(2, openvdb::Coord(0), 1.5f, true);
  EXPECT_EQ(archiveCompression({tiles}, VdbCompression::kAuto), io::COMPRESS_BLOSC | io::COMPRESS_ACTIVE_MASK);
  // The file says which: a reader needs nothing from us to open either.
  writeVdb((dir / "flat.vdb").string(), {flat}, openvdb::MetaMap());
  EXPECT_EQ(readVdb((dir / "flat.vdb").string()).grids.size(), 1u);
}

TEST_F(ParallelLeafWriter, WrapsTheBakeGridKindsAndSharesTheirTrees) {
  const openvdb::GridPtrVec in = grids();
  const openvdb::GridPtrVec out = withParallelLeafWrites(in);
  ASSERT_EQ(out.size(), in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    EXPECT_NE(typeid(*out[i]), typeid(*in[i])) << in[i]->getName();  // the parallel writer runs
    EXPECT_EQ(out[i]->baseTreePtr(), in[i]->baseTreePtr());          // no copy, instancing kept
    EXPECT_EQ(out[i]->type(), in[i]->type());
    EXPECT_EQ(out[i]->saveFloatAsHalf(), in[i]->saveFloatAsHalf());
  }
  auto mask = openvdb::MaskGrid::create();
  EXPECT_EQ(withParallelLeafWrites({mask})[0], mask);  // other kinds keep OpenVDB's writer
}

TEST_F(ParallelLeafWriter, FileReadsInVdbPrint) {
  if (std::system("command -v vdb_print >/dev/null 2>&1") != 0) GTEST_SKIP() << "vdb_print not installed (scripts/deps test)";
  const std::string ours = (dir / "print.vdb").string();
  writeVdb(ours, grids(), openvdb::MetaMap());
  const std::string cmd = "vdb_print -l '" + ours + "' > '" + (dir / "print.txt").string() + "' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << readAll((dir / "print.txt").string());
  const std::string listing = readAll((dir / "print.txt").string());
  for (const char* name : {"density", "half", "color", "empty", "tiles"}) EXPECT_NE(listing.find(name), std::string::npos) << name;
}

}  // namespace
}  // namespace vdbake
