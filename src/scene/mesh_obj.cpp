// Wavefront OBJ: only positions and faces matter for a distance field.

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <utility>

#include "scene/mesh_file.h"

namespace vdbake::scene {
namespace {

bool parseDouble(const std::string& s, double* v) {
  char* end = nullptr;
  errno = 0;
  *v = std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0' && errno != ERANGE && std::isfinite(*v);
}

/// The vertex part of a face corner "a", "a/t", "a/t/n" or "a//n".
bool parseIndex(const std::string& s, int64_t* v) {
  const std::string head = s.substr(0, s.find('/'));
  char* end = nullptr;
  errno = 0;
  const long long i = std::strtoll(head.c_str(), &end, 10);
  if (end == head.c_str() || *end != '\0' || errno == ERANGE) return false;
  *v = i;
  return true;
}

}  // namespace

Mesh readObj(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MeshError(path + ": cannot read the mesh (" + std::strerror(errno) + ")");
  Mesh mesh;
  // Faces are checked once every vertex is known (OBJ does not forbid forward references).
  std::vector<std::pair<size_t, std::vector<int64_t>>> faces;
  std::string line;
  size_t lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    std::string keyword;
    if (!(words >> keyword)) continue;
    const std::string where = path + ":" + std::to_string(lineNo) + ": ";
    if (keyword == "v") {
      std::array<double, 3> p;
      std::string w;
      for (double& c : p)
        if (!(words >> w) || !parseDouble(w, &c)) throw MeshError(where + "`v` needs three finite numbers x y z");
      mesh.points.push_back(p);
    } else if (keyword == "f") {
      std::vector<int64_t> corners;
      std::string w;
      while (words >> w) {
        int64_t i;
        if (!parseIndex(w, &i) || i == 0) throw MeshError(where + "bad face vertex `" + w + "` (1-based, or negative from the end)");
        // 1-based; negative counts back from the latest vertex (-1 is the last one read).
        const int64_t c = i > 0 ? i - 1 : static_cast<int64_t>(mesh.points.size()) + i;
        if (c < 0) throw MeshError(where + "face vertex " + w + " reaches back before the first vertex");
        corners.push_back(c);
      }
      faces.emplace_back(lineNo, std::move(corners));
    }
  }
  if (in.bad()) throw MeshError(path + ": read error (" + std::strerror(errno) + ")");
  for (const auto& [at, corners] : faces) {
    const std::string where = path + ":" + std::to_string(at) + ": ";
    for (int64_t c : corners)
      if (static_cast<size_t>(c) >= mesh.points.size())  // only forward references can be
        throw MeshError(where + "face vertex " + std::to_string(c + 1) +
                        " does not exist (the file has " + std::to_string(mesh.points.size()) + " vertices)");
    addPolygon(mesh, corners, mesh.points.size(), where);
  }
  if (mesh.polygons.empty()) throw MeshError(path + ": the mesh has no faces (`f` lines)");
  return mesh;
}

}  // namespace vdbake::scene
