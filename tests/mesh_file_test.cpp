// The OBJ and PLY readers: what they accept (quads, n-gons, negative indices, binary PLY) and
// that every broken file is one MeshError naming the file and, where known, the line.

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "scene/mesh_file.h"

namespace vdbake::scene {
namespace {

std::string writeFile(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / ("vdbake_mesh_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string errorOf(const std::string& path) {
  try {
    readMesh(path);
  } catch (const MeshError& e) {
    return e.what();
  }
  return "";
}

const char* kSquarePyramidObj = R"(# a square pyramid: a quad base, four triangles
v -1 -1 0
v 1 -1 0
v 1 1 0
v -1 1 0
v 0 0 1.5
vt 0 0
f 1/1 4/1 3/1 2/1
f 1//1 2//1 5//1
f -4 -3 -1
f 3 4 5
f 4 1 5
)";

TEST(MeshFile, ObjReadsQuadsTrianglesAndNegativeIndices) {
  const Mesh m = readMesh(writeFile("pyramid.obj", kSquarePyramidObj));
  ASSERT_EQ(m.points.size(), 5u);
  EXPECT_EQ(m.points[4][2], 1.5);
  ASSERT_EQ(m.polygons.size(), 5u);
  EXPECT_EQ(m.polygons[0], (std::array<uint32_t, 4>{0, 3, 2, 1}));          // a quad stays a quad
  EXPECT_EQ(m.polygons[1], (std::array<uint32_t, 4>{0, 1, 4, kNoVertex}));  // v//n
  EXPECT_EQ(m.polygons[2], (std::array<uint32_t, 4>{1, 2, 4, kNoVertex}));  // -4 -3 -1 after 5 vertices
}

TEST(MeshFile, LargerPolygonsBecomeFans) {
  const Mesh m = readMesh(writeFile("hex.obj", "v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 2 0\nv -1 1 0\nf 1 2 3 4 5 6\n"));
  ASSERT_EQ(m.polygons.size(), 4u);
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(m.polygons[i][0], 0u);
    EXPECT_EQ(m.polygons[i][1], i + 1);
    EXPECT_EQ(m.polygons[i][2], i + 2);
    EXPECT_EQ(m.polygons[i][3], kNoVertex);
  }
}

const char* kPlyHeader = "ply\nformat %s 1.0\ncomment a tetrahedron\nelement vertex 4\nproperty float x\nproperty float y\n"
                         "property float z\nproperty uchar red\nelement face 4\nproperty list uchar int vertex_indices\n"
                         "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";

std::string plyHeader(const char* format) {
  char buf[512];
  std::snprintf(buf, sizeof buf, kPlyHeader, format);
  return buf;
}

const float kTet[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
const int kTetFaces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};

TEST(MeshFile, PlyAsciiAndBinaryLittleEndianAgree) {
  std::string ascii = plyHeader("ascii");
  for (const auto& p : kTet) ascii += std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + " 200\n";
  for (const auto& f : kTetFaces) ascii += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
  ascii += "0 1\n";
  std::string binary = plyHeader("binary_little_endian");
  auto put = [&](const void* data, size_t n) { binary.append(static_cast<const char*>(data), n); };
  for (const auto& p : kTet) {
    put(p, 12);
    const unsigned char red = 200;
    put(&red, 1);
  }
  for (const auto& f : kTetFaces) {
    const unsigned char n = 3;
    put(&n, 1);
    put(f, 12);
  }
  const int edge[2] = {0, 1};
  put(edge, 8);
  const Mesh a = readMesh(writeFile("tet_ascii.ply", ascii));
  const Mesh b = readMesh(writeFile("tet_binary.PLY", binary));
  ASSERT_EQ(a.points.size(), 4u);
  ASSERT_EQ(a.polygons.size(), 4u);
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.polygons, b.polygons);
  EXPECT_EQ(a.points[3][2], 1.0);
  EXPECT_EQ(a.polygons[3], (std::array<uint32_t, 4>{1, 2, 3, kNoVertex}));
  // Cut short: a clear error, not garbage.
  EXPECT_NE(errorOf(writeFile("tet_short.ply", binary.substr(0, binary.size() - 20))).find("the file ends inside face"),
            std::string::npos);
}

TEST(MeshFile, BrokenFilesNameTheFileAndLine) {
  struct Case {
    const char* name;
    std::string text;
    const char* expected;
  };
  const std::vector<Case> cases = {
      {"empty.obj", "", "empty.obj: the mesh has no faces"},
      {"points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "points.obj: the mesh has no faces"},
      {"range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n# c\nf 1 2 4\n", "range.obj:5: face vertex 4 does not exist (the file has 3 vertices)"},
      {"back.obj", "v 0 0 0\nf -1 -2 -3\n", "back.obj:2: face vertex -2 reaches back before the first vertex"},
      {"two.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n", "two.obj:3: a face needs at least 3 vertices, this one has 2"},
      {"number.obj", "v 0 0 0\nv 1 nan 0\n", "number.obj:2: `v` needs three finite numbers"},
      {"zero.obj", "v 0 0 0\nf 0 1 2\n", "zero.obj:2: bad face vertex `0`"},
      {"noply.ply", "solid stl\n", "noply.ply:1: not a PLY file"},
      {"big.ply", "ply\nformat binary_big_endian 1.0\nend_header\n", "big.ply:2: binary big-endian PLY is not supported"},
      {"noxyz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n", "noxyz.ply: element vertex has no x, y and z"},
      {"noface.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n",
       "noface.ply: the mesh has no faces"},
      {"huge.ply", "ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n",
       "huge.ply: the header promises 4000000000 vertex elements; the file is too short"},
      {"plyrange.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                       "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
       "plyrange.ply: face 0: vertex index 3 is out of range (the mesh has 3 vertices"},
      {"noheader.ply", "ply\nformat ascii 1.0\n", "noheader.ply: the header has no end_header line"},
      {"mesh.stl", "solid\n", "mesh.stl: not a mesh file vdbake reads (.obj or .ply)"},
  };
  for (const auto& c : cases) {
    const std::string e = errorOf(writeFile(c.name, c.text));
    EXPECT_NE(e.find(c.expected), std::string::npos) << c.name << ": " << e;
  }
  EXPECT_NE(errorOf("/nonexistent/dir/m.obj").find("/nonexistent/dir/m.obj: cannot read the mesh (No such file"), std::string::npos);
}

}  // namespace
}  // namespace vdbake::scene
