#include "scene/mesh_file.h"

#include <algorithm>
#include <cctype>

#include "util/input_file.h"

namespace vdbake::scene {

void addPolygon(Mesh& mesh, const std::vector<int64_t>& corners, size_t vertexCount, const std::string& where) {
  if (corners.size() < 3)
    throw MeshError(where + "a face needs at least 3 vertices, this one has " + std::to_string(corners.size()));
  for (int64_t c : corners)
    if (c < 0 || static_cast<uint64_t>(c) >= vertexCount)
      throw MeshError(where + "vertex index " + std::to_string(c) + " is out of range (the mesh has " +
                      std::to_string(vertexCount) + " vertices, indexed from 0)");
  auto at = [&](size_t i) { return static_cast<uint32_t>(corners[i]); };
  if (corners.size() == 3) {
    mesh.polygons.push_back({at(0), at(1), at(2), kNoVertex});
  } else if (corners.size() == 4) {
    mesh.polygons.push_back({at(0), at(1), at(2), at(3)});
  } else {
    // A fan from the first corner: right for the convex polygons OBJ and PLY exporters write.
    for (size_t i = 1; i + 1 < corners.size(); ++i) mesh.polygons.push_back({at(0), at(i), at(i + 1), kNoVertex});
  }
}

Mesh readMesh(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? std::string() : path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  // Before the readers open it: a FIFO would block them, a device feed them forever.
  const std::string kind = nonRegularFileKind(path);
  if (!kind.empty()) throw MeshError(path + ": the mesh is " + kind + ", not a file");
  if (ext == "obj") return readObj(path);
  if (ext == "ply") return readPly(path);
  throw MeshError(path + ": not a mesh file vdbake reads (.obj or .ply)");
}

}  // namespace vdbake::scene
