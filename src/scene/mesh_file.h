// Polygon meshes from OBJ and PLY files, for the `mesh` mask. Plain C++ (no OpenVDB), so the
// readers are quick to compile and test.
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace vdbake::scene {

/// Vertex index meaning "no fourth corner": the polygon is a triangle (OpenVDB's INVALID_IDX).
constexpr uint32_t kNoVertex = 0xffffffffu;

/// Triangles and quads over a vertex list (positions as the file has them). Polygons of more
/// than four corners are split into a fan of triangles on reading.
struct Mesh {
  std::vector<std::array<double, 3>> points;
  std::vector<std::array<uint32_t, 4>> polygons;  ///< [3] == kNoVertex for a triangle
};

/// A file that is not a usable mesh; the message starts "path:line: " where a line is known.
struct MeshError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Wavefront OBJ: `v x y z` and `f a b c ...` (a, a/t, a/t/n, a//n; negative indices count
/// back from the last vertex); every other statement is ignored.
Mesh readObj(const std::string& path);
/// PLY, ASCII or binary little-endian: element `vertex` with x, y, z and element `face` with a
/// list `vertex_indices` (or `vertex_index`), any scalar types; other elements are skipped.
Mesh readPly(const std::string& path);
/// By extension (.obj or .ply, any case).
Mesh readMesh(const std::string& path);

/// Appends a polygon of `corners` vertex indices: a triangle or quad as it is, larger ones as
/// a fan of triangles. Throws MeshError (prefixed `where`) on fewer than 3 corners or an index
/// outside [0, vertexCount).
void addPolygon(Mesh& mesh, const std::vector<int64_t>& corners, size_t vertexCount, const std::string& where);

}  // namespace vdbake::scene
