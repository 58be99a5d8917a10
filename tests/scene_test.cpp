// The scene masks: a mesh's distance field has the right sign and distances, the masks fade
// softly, a level set survives a round trip through a file, the bounds hold in random and
// adversarial boxes (also for grids that are no true distance), bad inputs are located errors,
// the recipe hash follows the files' contents, and masked bakes cull without changing a voxel.

#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "bake/baker.h"
#include "recipe/hash.h"
#include "recipe/recipe.h"
#include "scene/grid_range.h"
#include "scene/mesh_sdf.h"
#include "scene/scene_kinds.h"
#include "scene/sdf_mask.h"
#include "util/suggest.h"

namespace vdbake::scene {
namespace {

namespace fs = std::filesystem;

class Scene : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    openvdb::initialize();
    registerSceneKinds();
  }
  void SetUp() override {
    mDir = fs::temp_directory_path() / ("vdbake_scene_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(mDir);
    fs::create_directories(mDir);
  }
  void TearDown() override { fs::remove_all(mDir); }
  std::string file(const std::string& name, const std::string& text) const {
    const std::string p = (mDir / name).string();
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  fs::path mDir;
};

/// An axis-aligned cube [-h, h]^3 as 6 quads.
std::string cubeObj(double h) {
  std::string s;
  for (int i = 0; i < 8; ++i)
    s += "v " + std::to_string((i & 1) ? h : -h) + " " + std::to_string((i & 2) ? h : -h) + " " + std::to_string((i & 4) ? h : -h) + "\n";
  return s + "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
}

/// The exact signed distance of that cube.
double cubeDistance(double h, double x, double y, double z) {
  const double q[3] = {std::fabs(x) - h, std::fabs(y) - h, std::fabs(z) - h};
  double outside = 0, inside = -1e300;
  for (double d : q) {
    outside += std::max(d, 0.0) * std::max(d, 0.0);
    inside = std::max(inside, d);
  }
  return std::sqrt(outside) + std::min(inside, 0.0);
}

field::BuildContext context(double voxelSize, const std::string& baseDir = "") {
  field::BuildContext ctx;
  ctx.voxelSize = voxelSize;
  ctx.domainMin = {-1, -1, -1};
  ctx.baseDir = baseDir;
  return ctx;
}

/// A node of `kind` with its defaults and `set`.
field::FieldNodePtr makeNode(const std::string& kind, const std::vector<std::pair<std::string, field::ParamValue>>& set,
                             const field::BuildContext& ctx) {
  const field::NodeKind* k = field::findKind(kind);
  EXPECT_NE(k, nullptr) << kind;
  field::ParamValues v;
  for (const auto& p : k->params)
    if (!p.optional && !p.required) v.set(p.name, p.defaultValue);
  for (const auto& [n, value] : set) v.set(n, value);
  return k->factory(v, ctx);
}

const SdfMaskNode& asMask(const field::FieldNodePtr& n) { return dynamic_cast<const SdfMaskNode&>(*n); }

/// Evaluates a node at up to 512 points.
std::vector<double> evaluateAt(const field::FieldNode& node, const std::vector<std::array<double, 3>>& pts) {
  field::BlockPositions p;
  for (size_t i = 0; i < field::kBlockSize; ++i) {
    const auto& q = pts[std::min(i, pts.size() - 1)];
    p.x[i] = q[0];
    p.y[i] = q[1];
    p.z[i] = q[2];
  }
  std::vector<double> out(field::kBlockSize);
  node.evaluate(field::BlockContext(p, field::EvalSettings{}, nullptr), out.data());
  out.resize(pts.size());
  return out;
}

TEST_F(Scene, KindsJoinTheRegistryAndDidYouMean) {
  ASSERT_NE(field::findKind("mesh"), nullptr);
  ASSERT_NE(field::findKind("level_set"), nullptr);
  EXPECT_EQ(didYouMean("levelset", field::kindNames()), " (did you mean `level_set`?)");
  registerSceneKinds();  // again: a no-op, not a second copy
  size_t meshes = 0;
  for (const auto& k : field::registry()) meshes += k.name == "mesh";
  EXPECT_EQ(meshes, 1u);
}

TEST_F(Scene, CubeMeshDistancesAndSign) {
  const std::string obj = file("cube.obj", cubeObj(0.5));
  const auto node = makeNode("mesh", {{"file", obj}, {"falloff", 0.1}}, context(0.02));
  const SdfMaskNode& m = asMask(node);
  // Band: ceil(0.1 / 0.02) + 2 = 7 voxels = 0.14 on each side.
  const struct { double p[3], d; } known[] = {
      {{0.6, 0, 0}, 0.1}, {{0.4, 0.1, -0.2}, -0.1}, {{0, 0, 0.55}, 0.05}, {{-0.55, 0.55, 0}, std::sqrt(2) * 0.05},
      {{0.2, -0.47, 0.1}, -0.03}, {{0, 0, 0}, -0.14}, {{2, 0, 0}, 0.14}, {{0.7, 0.7, 0.7}, 0.14}};
  for (const auto& k : known) EXPECT_NEAR(m.distance(k.p[0], k.p[1], k.p[2]), k.d, 0.01) << k.p[0] << " " << k.p[1] << " " << k.p[2];
  // Sign everywhere a voxel and a half from the surface.
  int checked = 0;
  for (double x = -0.9; x <= 0.9; x += 0.037)
    for (double y = -0.9; y <= 0.9; y += 0.041)
      for (double z = -0.9; z <= 0.9; z += 0.043) {
        const double truth = cubeDistance(0.5, x, y, z);
        if (std::fabs(truth) < 0.03) continue;
        ASSERT_EQ(m.distance(x, y, z) < 0, truth < 0) << x << " " << y << " " << z;
        ++checked;
      }
  EXPECT_GT(checked, 50000);
}

TEST_F(Scene, NanPositionsReadAsFarOutside) {
  // NaN passes std::clamp and a NaN index cast to int is undefined: the mask reads it as far away,
  // where it is its background (0 outside the shape, 1 when inverted).
  const std::string obj = file("cube.obj", cubeObj(0.5));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<std::array<double, 3>> pts = {{nan, 0, 0}, {0, nan, 0}, {0, 0, nan}, {nan, nan, nan}, {0, 0, 0}};
  const auto plain = evaluateAt(*makeNode("mesh", {{"file", obj}, {"falloff", 0.1}}, context(0.02)), pts);
  const auto inverted = evaluateAt(*makeNode("mesh", {{"file", obj}, {"falloff", 0.1}, {"invert", true}}, context(0.02)), pts);
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    EXPECT_EQ(plain[i], 0.0) << i;
    EXPECT_EQ(inverted[i], 1.0) << i;
  }
  EXPECT_EQ(plain.back(), 1.0);  // the centre is inside
}

TEST_F(Scene, TetrahedronPlyInsideIsNegativeOutsidePositive) {
  const std::string ply = file("tet.ply",
                               "ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
                               "element face 4\nproperty list uchar uint vertex_indices\nend_header\n"
                               "0 0 0\n0.9 0 0\n0 0.9 0\n0 0 0.9\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  const auto node = makeNode("mesh", {{"file", ply}, {"falloff", 0.0}}, context(0.01));
  const SdfMaskNode& m = asMask(node);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.2, 1.1);
  int inside = 0, outside = 0;
  for (int i = 0; i < 20000; ++i) {
    const double x = u(rng), y = u(rng), z = u(rng);
    // Signed distances to the four face planes; inside the tetrahedron all are negative.
    const double planes[4] = {-x, -y, -z, (x + y + z - 0.9) / std::sqrt(3.0)};
    const double worst = *std::max_element(planes, planes + 4);
    if (std::fabs(worst) < 0.02) continue;  // two voxels: the sign is only promised beyond
    const double d = m.distance(x, y, z);
    if (worst < 0) {
      EXPECT_LT(d, 0) << x << " " << y << " " << z;
      EXPECT_NEAR(d, std::max(worst, -0.03), 0.006);  // inside: the nearest face plane (band 3 voxels)
      ++inside;
    } else {
      EXPECT_GT(d, 0) << x << " " << y << " " << z;
      ++outside;
    }
  }
  EXPECT_GT(inside, 300);
  EXPECT_GT(outside, 3000);
}

TEST_F(Scene, FalloffIsSoftAndOffsetInvertMoveIt) {
  const std::string obj = file("cube.obj", cubeObj(0.5));
  const auto soft = makeNode("mesh", {{"file", obj}, {"falloff", 0.1}}, context(0.02));
  const auto grown = makeNode("mesh", {{"file", obj}, {"falloff", 0.1}, {"offset", 0.05}}, context(0.02));
  const auto inverted = makeNode("mesh", {{"file", obj}, {"falloff", 0.1}, {"invert", true}}, context(0.02));
  std::vector<std::array<double, 3>> ray;
  for (int i = 0; i <= 100; ++i) ray.push_back({0.3 + 0.005 * i, 0.013, -0.021});  // x from 0.3 to 0.8
  const auto a = evaluateAt(*soft, ray), b = evaluateAt(*grown, ray), c = evaluateAt(*inverted, ray);
  for (size_t i = 0; i < ray.size(); ++i) {
    const double d = ray[i][0] - 0.5;
    if (d <= -0.005) {
      EXPECT_EQ(a[i], 1.0) << d;
    }
    if (d >= 0.005 && d <= 0.095) {
      EXPECT_GT(a[i], 0.0) << d;
      EXPECT_LT(a[i], 1.0) << d;
      const double t = d / 0.1;
      EXPECT_NEAR(a[i], 1 - t * t * (3 - 2 * t), 1e-4) << d;  // near a face the distance interpolates exactly
    }
    if (d >= 0.105) {
      EXPECT_EQ(a[i], 0.0) << d;
    }
    if (i > 0) {
      EXPECT_LE(a[i], a[i - 1]) << d;
    }
    if (d <= 0.045) {
      EXPECT_EQ(b[i], 1.0) << d;  // the surface moved out by 0.05
    }
    if (d >= 0.055 && d <= 0.145) {
      EXPECT_GT(b[i], 0.0) << d;
    }
    EXPECT_DOUBLE_EQ(a[i] + c[i], 1.0);
  }
}

TEST_F(Scene, MeshSdfIsTheSameAtAnyThreadCount) {
  MeshSdfOptions o;
  o.voxelSize = 0.015;
  o.halfWidth = 4;
  const Mesh mesh = readMesh(std::string(VDBAKE_SOURCE_DIR) + "/recipes/assets/bust.obj");
  openvdb::FloatGrid::Ptr a, b;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    a = meshToSdf(mesh, o);
  }
  b = meshToSdf(mesh, o);
  ASSERT_EQ(a->activeVoxelCount(), b->activeVoxelCount());
  auto acc = b->getConstAccessor();
  for (auto it = a->cbeginValueOn(); it; ++it) ASSERT_EQ(acc.getValue(it.getCoord()), *it);
}

TEST_F(Scene, LevelSetRoundTripThroughAFile) {
  const std::string obj = file("cube.obj", cubeObj(0.4));
  MeshSdfOptions o;
  o.voxelSize = 0.02;
  o.origin = {-0.99, -0.99, -0.99};  // as the mesh node aligns it to a domain at -1
  o.halfWidth = 7;
  openvdb::FloatGrid::Ptr sdf = meshToSdf(readMesh(obj), o);
  sdf->setName("surface");
  auto fog = openvdb::FloatGrid::create(0.0f);
  fog->setName("density");
  fog->tree().setValue(openvdb::Coord(1, 2, 3), 0.5f);
  openvdb::DoubleGrid::Ptr asDouble = openvdb::DoubleGrid::create(std::make_shared<openvdb::DoubleTree>(sdf->tree()));
  asDouble->setTransform(sdf->transform().copy());
  asDouble->setName("surface64");
  const std::string vdb = (mDir / "cube.vdb").string();
  openvdb::io::File(vdb).write({fog, sdf, asDouble});

  const auto fromMesh = makeNode("mesh", {{"file", obj}, {"falloff", 0.1}}, context(0.02));
  const auto fromFile = makeNode("level_set", {{"file", vdb}, {"falloff", 0.1}}, context(0.02));  // first level set
  const auto named = makeNode("level_set", {{"file", vdb}, {"grid", std::string("surface64")}, {"falloff", 0.1}}, context(0.02));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.7, 0.7);
  std::vector<std::array<double, 3>> pts;
  for (int i = 0; i < 512; ++i) pts.push_back({u(rng), u(rng), u(rng)});
  const auto a = evaluateAt(*fromMesh, pts), b = evaluateAt(*fromFile, pts), c = evaluateAt(*named, pts);
  int soft = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    EXPECT_EQ(a[i], b[i]);  // the same floats, sampled the same way
    EXPECT_EQ(a[i], c[i]);  // double -> float is exact for values that were floats
    soft += a[i] > 0 && a[i] < 1;
  }
  EXPECT_GT(soft, 20);  // the points do cross the ramp
}

/// Samples (corners, centre, random) inside a box never leave the node's interval for it.
void expectBoundsHold(const field::FieldNode& node, const std::vector<std::array<double, 6>>& boxes, const std::string& what) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0, 1);
  for (size_t k = 0; k < boxes.size(); ++k) {
    const auto& b = boxes[k];
    field::BoundsContext ctx{{b[0], b[1], b[2]}, {b[3], b[4], b[5]}};
    const field::Interval r = node.bounds(ctx);
    std::vector<std::array<double, 3>> pts;
    for (size_t i = 0; i < field::kBlockSize; ++i) {
      std::array<double, 3> p;
      for (int a = 0; a < 3; ++a) {
        const double t = i < 8 ? ((i >> a) & 1) : i == 8 ? 0.5 : u(rng);
        p[a] = b[a] + t * (b[a + 3] - b[a]);
      }
      pts.push_back(p);
    }
    const auto v = evaluateAt(node, pts);
    for (size_t i = 0; i < v.size(); ++i) {
      ASSERT_GE(v[i], r.lo) << what << " box " << k << " point " << i;
      ASSERT_LE(v[i], r.hi) << what << " box " << k << " point " << i;
    }
  }
}

/// Random boxes around the unit cube's surface, boxes with faces on voxel centres and cell
/// boundaries (where a sample's cell changes), slivers, huge and far boxes.
std::vector<std::array<double, 6>> testBoxes(double voxel, double origin) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> c(-0.9, 0.9), s(0, 1);
  std::vector<std::array<double, 6>> boxes;
  const double sizes[] = {1e-6, 0.005, 0.03, 0.1, 0.4, 3};
  for (int i = 0; i < 400; ++i) {
    std::array<double, 6> b;
    const double size = sizes[i % 6];
    for (int a = 0; a < 3; ++a) {
      const double m = c(rng);
      b[a] = m - size * s(rng);
      b[a + 3] = m + size * s(rng);
    }
    boxes.push_back(b);
  }
  for (int i = 0; i < 200; ++i) {  // faces exactly on voxel centres (k) or cell faces (k + 1/2)
    std::array<double, 6> b;
    for (int a = 0; a < 3; ++a) {
      const int k0 = static_cast<int>(rng() % 90), k1 = k0 + static_cast<int>(rng() % 4);
      const double half = (i & 1) ? 0.5 : 0.0;
      b[a] = origin + (k0 + half) * voxel;
      b[a + 3] = origin + (k1 + half) * voxel;
    }
    boxes.push_back(b);
  }
  boxes.push_back({-50, -50, -50, 50, 50, 50});
  boxes.push_back({1e9, 1e9, 1e9, 1e9 + 1, 1e9 + 1, 1e9 + 1});
  boxes.push_back({-1e12, -0.1, -0.1, 1e12, 0.1, 0.1});
  return boxes;
}

TEST_F(Scene, MaskBoundsHoldInRandomAndAdversarialBoxes) {
  const std::string obj = file("cube.obj", cubeObj(0.5));
  const auto boxes = testBoxes(0.02, -0.99);
  const std::vector<std::pair<std::string, std::vector<std::pair<std::string, field::ParamValue>>>> variants = {
      {"soft", {{"falloff", 0.1}}},
      {"hard", {{"falloff", 0.0}}},
      {"grown", {{"falloff", 0.03}, {"offset", 0.04}}},
      {"eroded inverted", {{"falloff", 0.05}, {"offset", -0.1}, {"invert", true}}},
      {"coarse", {{"falloff", 0.07}, {"voxel_size", 0.0731}}},
  };
  for (const auto& [what, set] : variants) {
    auto all = set;
    all.emplace_back("file", obj);
    expectBoundsHold(*makeNode("mesh", all, context(0.02)), boxes, what);
  }
  // Tight where the answer is known: culling depends on it.
  const auto m = makeNode("mesh", {{"file", obj}, {"falloff", 0.1}}, context(0.02));
  EXPECT_EQ(m->bounds({{-0.2, -0.2, -0.2}, {0.2, 0.2, 0.2}}).lo, 1.0);
  EXPECT_EQ(m->bounds({{0.7, -0.2, -0.2}, {0.9, 0.2, 0.2}}).hi, 0.0);
  EXPECT_EQ(m->bounds({{3, 3, 3}, {40, 40, 40}}).hi, 0.0);
}

TEST_F(Scene, BoundsHoldForGridsThatAreNoDistanceAndForRotatedTransforms) {
  // Random values: far from 1-Lipschitz, so a distance-at-the-centre bound would fail here.
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<float> u(-0.3f, 0.3f);
  auto noisy = openvdb::FloatGrid::create(0.3f);
  noisy->setGridClass(openvdb::GRID_LEVEL_SET);
  auto acc = noisy->getAccessor();
  for (int x = -30; x < 30; ++x)
    for (int y = -30; y < 30; ++y)
      for (int z = -30; z < 30; ++z)
        if ((x * 7 + y * 3 + z) % 5 != 0) acc.setValue(openvdb::Coord(x, y, z), u(rng));
  // Tiles at every level (addTile's level: 1 an 8^3 tile, 2 a 128^3 one, 3 a 4096^3 root tile).
  noisy->tree().addTile(2, openvdb::Coord(128, 0, 0), -0.3f, false);
  noisy->tree().addTile(3, openvdb::Coord(0, 4096, 0), -0.2f, false);
  noisy->tree().addTile(1, openvdb::Coord(200, 8, 8), 0.05f, true);
  auto xf = openvdb::math::Transform::createLinearTransform(0.02);
  xf->postRotate(0.4, openvdb::math::Z_AXIS);
  xf->postRotate(-0.3, openvdb::math::X_AXIS);
  xf->postTranslate(openvdb::Vec3d(0.01, -0.03, 0.02));
  noisy->setTransform(xf);
  noisy->setName("noise");
  const std::string vdb = (mDir / "noise.vdb").string();
  openvdb::io::File(vdb).write({noisy});
  for (double falloff : {0.0, 0.2}) {
    const auto n = makeNode("level_set", {{"file", vdb}, {"falloff", falloff}, {"offset", 0.05}}, context(0.02));
    expectBoundsHold(*n, testBoxes(0.02, 0.0), "noise falloff " + std::to_string(falloff));
  }
}

TEST(GridRange, EqualsBruteForceOverRandomBoxes) {
  std::mt19937_64 rng(29);
  auto g = openvdb::FloatGrid::create(2.0f);
  auto acc = g->getAccessor();
  std::uniform_int_distribution<int> c(-60, 60);
  std::uniform_real_distribution<float> v(-1, 1);
  for (int i = 0; i < 3000; ++i) acc.setValue(openvdb::Coord(c(rng), c(rng), c(rng)), v(rng));
  g->tree().addTile(2, openvdb::Coord(-256, 0, 0), -5.0f, false);  // 128^3
  g->tree().addTile(1, openvdb::Coord(64, 64, 64), 7.0f, false);   // 8^3
  g->tree().addTile(3, openvdb::Coord(4096, 0, 0), -9.0f, true);   // 4096^3, at the root
  const GridRange range(*g);
  std::uniform_int_distribution<int> start(-300, 300), size(0, 40);
  for (int i = 0; i < 400; ++i) {
    openvdb::Coord lo(start(rng), start(rng), start(rng));
    if (i % 10 == 0) lo = openvdb::Coord(4090, c(rng), c(rng));  // straddles the 4096^3 tile
    const openvdb::Coord hi = lo + openvdb::Coord(size(rng), size(rng), size(rng));
    ValueRange brute;
    for (int x = lo[0]; x <= hi[0]; ++x)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int z = lo[2]; z <= hi[2]; ++z) brute.add(acc.getValue(openvdb::Coord(x, y, z)));
    const ValueRange r = range.over(openvdb::CoordBBox(lo, hi));
    ASSERT_EQ(r.lo, brute.lo) << lo << hi;
    ASSERT_EQ(r.hi, brute.hi) << lo << hi;
  }
  // The whole index space: every value the grid holds, background included.
  const ValueRange all = range.over(openvdb::CoordBBox(openvdb::Coord(-(1 << 30)), openvdb::Coord(1 << 30)));
  EXPECT_EQ(all.lo, -9.0f);
  EXPECT_EQ(all.hi, 7.0f);
}

// Boxes wider than 2^31 voxels (the SDF masks query up to +-2^30, and any int32 box is allowed):
// the count of voxels the grid covers must not wrap, or the background drops out of the range.
// Under UBSan the old int count (CoordBBox::dim) and loop counters stepping past INT32_MAX trip.
TEST(GridRange, HugeBoxesKeepTheBackground) {
  constexpr int kMax = std::numeric_limits<int>::max(), kMin = std::numeric_limits<int>::min();
  auto g = openvdb::FloatGrid::create(100.0f);  // a background no voxel holds
  auto acc = g->getAccessor();
  acc.setValue(openvdb::Coord(0, 0, 0), -1.0f);
  acc.setValue(openvdb::Coord(kMax - 1), 1.0f);              // in the very last 4096^3 node
  g->tree().addTile(3, openvdb::Coord(-8192, 0, 0), -2.0f, false);  // a root tile
  const GridRange range(*g);
  auto expectRange = [&](const openvdb::CoordBBox& box, float lo, float hi) {
    const ValueRange r = range.over(box);
    EXPECT_EQ(r.lo, lo) << box;
    EXPECT_EQ(r.hi, hi) << box;
  };
  const openvdb::Coord far(1 << 30);
  expectRange(openvdb::CoordBBox(-far, far), -2.0f, 100.0f);                       // 2^31 + 1 wide
  expectRange(openvdb::CoordBBox(-far, far.offsetBy(1)), -2.0f, 100.0f);           // SdfMaskNode's widest
  expectRange(openvdb::CoordBBox(openvdb::Coord(kMin), openvdb::Coord(kMax)), -2.0f, 100.0f);  // 2^32 wide
  // Ends at INT32_MAX and cuts the last node: its entries and voxels are walked up to the edge.
  expectRange(openvdb::CoordBBox(openvdb::Coord(kMax - 300), openvdb::Coord(kMax)), 1.0f, 100.0f);
  expectRange(openvdb::CoordBBox(openvdb::Coord(kMax - 1), openvdb::Coord(kMax - 1)), 1.0f, 1.0f);
  // Only the grid's own values where entries cover the box: the root tile, exactly.
  expectRange(openvdb::CoordBBox(openvdb::Coord(-8192, 0, 0), openvdb::Coord(-4097, 4095, 4095)), -2.0f, -2.0f);
}

/// The error a recipe gives, or "".
std::string recipeError(const std::string& path, const std::vector<std::string>& overrides = {}) {
  try {
    loadRecipe(path, overrides);
  } catch (const RecipeError& e) {
    return e.what();
  }
  return "";
}

std::string maskRecipe(const std::string& fieldToml) {
  // The field table starts on line 6, its parameters on line 8.
  return "[domain]\nmin = [-1, -1, -1]\nmax = [1, 1, 1]\nvoxel_size = 0.05\n\n[fields.m]\n" + fieldToml +
         "\n[grids.density]\nfield = \"m\"\nthreshold = 0.5\n";
}

TEST_F(Scene, BadInputsAreLocatedRecipeErrors) {
  file("cube.obj", cubeObj(0.5));
  file("broken.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n");
  file("text.vdb", "not a vdb at all\n");
  auto fog = openvdb::FloatGrid::create(0.0f);
  fog->setName("density");
  fog->setGridClass(openvdb::GRID_FOG_VOLUME);
  auto vec = openvdb::Vec3SGrid::create();
  vec->setName("velocity");
  auto ls = openvdb::FloatGrid::create(0.1f);
  ls->setName("surface");
  ls->setGridClass(openvdb::GRID_LEVEL_SET);
  ls->tree().setValue(openvdb::Coord(0), 0.0f);
  openvdb::io::File((mDir / "fog.vdb").string()).write({fog, vec});
  openvdb::io::File((mDir / "ls.vdb").string()).write({ls});
  struct Case {
    std::string field, expected;
  };
  const std::vector<Case> cases = {
      {"type = \"mesh\"\nfile = \"missing.obj\"\n", ":8:8: fields.m.file: " + (mDir / "missing.obj").string() + ": cannot read the mesh (No such file"},
      {"type = \"mesh\"\nfile = \"broken.obj\"\n", ":8:8: fields.m.file: " + (mDir / "broken.obj").string() + ":4: face vertex 7 does not exist"},
      {"type = \"mesh\"\nfile = \"cube.obj\"\nvoxel_size = 0\n", ":9:14: fields.m.voxel_size = 0 is out of range"},
      {"type = \"mesh\"\nfile = \"cube.obj\"\nscale = 1000\n", ":8:8: fields.m.file: at voxel size 0.05 the mesh's narrow band may hold up to"},
      {"type = \"level_set\"\nfile = \"nothing.vdb\"\n", ":8:8: fields.m.file: " + (mDir / "nothing.vdb").string() + ": no such file"},
      {"type = \"level_set\"\nfile = \"text.vdb\"\n", ":8:8: fields.m.file: " + (mDir / "text.vdb").string() + ": damaged .vdb file: not a VDB file"},
      {"type = \"level_set\"\nfile = \"fog.vdb\"\n", ":8:8: fields.m.file: " + (mDir / "fog.vdb").string() +
                                                       " holds no float level set (it holds `density` (float, fog volume), `velocity` (vec3s, unknown)"},
      {"type = \"level_set\"\nfile = \"fog.vdb\"\ngrid = \"densty\"\n", ":9:8: fields.m.grid: " + (mDir / "fog.vdb").string() +
                                                                        " has no grid `densty` (did you mean `density`?)"},
      {"type = \"level_set\"\nfile = \"fog.vdb\"\ngrid = \"velocity\"\n", ":9:8: fields.m.grid: grid `velocity` (vec3s, unknown) in " +
                                                                          (mDir / "fog.vdb").string() + " is not a scalar"},
      {"type = \"level_set\"\nfile = \"fog.vdb\"\ngrid = \"density\"\n", ":9:8: fields.m.grid: grid `density` in " + (mDir / "fog.vdb").string() +
                                                                         " has background 0.000000: not a signed distance"},
      {"type = \"level_set\"\nfile = \"ls.vdb\"\nfalloff = 0.25\n", ":9:11: fields.m.falloff: offset + falloff = 0.25 reaches past the narrow band of grid `surface`, which holds distances up to 0.1"},
      {"type = \"level_set\"\nfile = \"ls.vdb\"\nfalloff = 0\noffset = -0.5\n", ":10:10: fields.m.offset: offset = -0.5 erodes deeper"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string r = file("r" + std::to_string(i) + ".toml", maskRecipe(cases[i].field));
    const std::string e = recipeError(r);
    EXPECT_EQ(e.rfind(r, 0), 0u) << e;  // starts with the recipe's path
    EXPECT_NE(e.find(cases[i].expected), std::string::npos) << "case " << i << ": " << e << "\nexpected: " << cases[i].expected;
  }
  // A good one, for contrast, found relative to the recipe, not the working directory.
  EXPECT_EQ(recipeError(file("good.toml", maskRecipe("type = \"mesh\"\nfile = \"cube.obj\"\n"))), "");
}

TEST_F(Scene, RecipeHashFollowsTheFilesContentsNotTheirTimes) {
  const std::string obj = file("cube.obj", cubeObj(0.5));
  const std::string text = maskRecipe("type = \"mesh\"\nfile = \"cube.obj\"\n");
  const std::string r = file("r.toml", text);
  const std::string h0 = loadRecipe(r, {}).hash;
  EXPECT_NE(h0, toHex(fnv1a64(text)));  // the mesh is part of it
  fs::last_write_time(obj, fs::last_write_time(obj) + std::chrono::hours(1));
  EXPECT_EQ(loadRecipe(r, {}).hash, h0);  // touched, not changed: no rebake
  file("cube.obj", cubeObj(0.45));
  EXPECT_NE(loadRecipe(r, {}).hash, h0);  // changed: a new bake
  // A recipe reading no file keeps the hash it always had.
  const std::string plain = "[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\nvoxel_size = 0.5\n[fields.c]\ntype = \"constant\"\n[grids.density]\nfield = \"c\"\n";
  EXPECT_EQ(parseRecipe(plain, "p.toml", {}).hash, toHex(fnv1a64(plain)));
}

TEST_F(Scene, MaskedBundledRecipesCullAndEqualTheDenseBake) {
  for (const char* name : {"marble_bust", "smoke_ring"}) {
    const Recipe r = loadRecipe(std::string(VDBAKE_SOURCE_DIR) + "/recipes/" + name + ".toml", {"domain.resolution=64"});
    BakeOptions dense, culled;
    dense.cull = false;
    const BakeResult a = bake(r, culled), b = bake(r, dense);
    // The solids fill a sixth (ring) to a third (bust) of their boxes; even at this coarse
    // size, with leaves 1/8 of the box wide, the bounds must skip a good part of the rest.
    EXPECT_LT(a.stats.cull.leavesKept * 4, a.stats.cull.leavesTotal * 3) << name;
    ASSERT_EQ(a.grids.size(), b.grids.size());
    for (size_t g = 0; g < a.grids.size(); ++g) {
      auto fa = openvdb::gridConstPtrCast<openvdb::FloatGrid>(a.grids[g]);
      if (!fa) continue;
      auto fb = openvdb::gridConstPtrCast<openvdb::FloatGrid>(b.grids[g]);
      ASSERT_GT(fa->activeVoxelCount(), 1000u) << name;
      ASSERT_EQ(fa->activeVoxelCount(), fb->activeVoxelCount()) << name;
      auto acc = fb->getConstAccessor();
      for (auto it = fa->cbeginValueOn(); it; ++it) ASSERT_EQ(acc.getValue(it.getCoord()), *it) << name;
    }
  }
}

}  // namespace
}  // namespace vdbake::scene
