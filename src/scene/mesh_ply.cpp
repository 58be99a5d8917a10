// PLY (Turk's polygon file format): a text header declaring elements and their properties, then
// the elements in order, as text or as little-endian binary. Big-endian binary is refused (no
// current exporter writes it by default).

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "scene/mesh_file.h"

namespace vdbake::scene {
namespace {

enum class Scalar { kI8, kU8, kI16, kU16, kI32, kU32, kF32, kF64 };

bool scalarOf(const std::string& s, Scalar* t) {
  static const struct { const char* names[2]; Scalar type; } kTypes[] = {
      {{"char", "int8"}, Scalar::kI8},     {{"uchar", "uint8"}, Scalar::kU8},  {{"short", "int16"}, Scalar::kI16},
      {{"ushort", "uint16"}, Scalar::kU16}, {{"int", "int32"}, Scalar::kI32},  {{"uint", "uint32"}, Scalar::kU32},
      {{"float", "float32"}, Scalar::kF32}, {{"double", "float64"}, Scalar::kF64}};
  for (const auto& k : kTypes)
    if (s == k.names[0] || s == k.names[1]) {
      *t = k.type;
      return true;
    }
  return false;
}

size_t sizeOf(Scalar t) {
  switch (t) {
    case Scalar::kI8: case Scalar::kU8: return 1;
    case Scalar::kI16: case Scalar::kU16: return 2;
    case Scalar::kI32: case Scalar::kU32: case Scalar::kF32: return 4;
    case Scalar::kF64: return 8;
  }
  return 1;
}

struct Property {
  std::string name;
  bool list = false;
  Scalar count = Scalar::kU8;  ///< lists: the type of the length
  Scalar value = Scalar::kF32;
};

struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Property> properties;
};

/// The body's values one at a time, whatever the encoding.
class Values {
 public:
  Values(std::istream& in, bool binary, std::string path) : mIn(in), mBinary(binary), mPath(std::move(path)) {}

  double next(Scalar t, const std::string& what) {
    return mBinary ? nextBinary(t, what) : nextText(what);
  }

 private:
  [[noreturn]] void truncated(const std::string& what) const {
    throw MeshError(mPath + ": the file ends inside " + what + " (truncated, or the header's counts are wrong)");
  }

  double nextText(const std::string& what) {
    std::string w;
    if (!(mIn >> w)) truncated(what);
    char* end = nullptr;
    const double v = std::strtod(w.c_str(), &end);
    if (end == w.c_str() || *end != '\0' || !std::isfinite(v))
      throw MeshError(mPath + ": " + what + ": `" + w + "` is not a finite number");
    return v;
  }

  double nextBinary(Scalar t, const std::string& what) {
    unsigned char b[8];
    const size_t n = sizeOf(t);
    if (!mIn.read(reinterpret_cast<char*>(b), static_cast<std::streamsize>(n))) truncated(what);
    uint64_t u = 0;  // little endian, assembled by hand so the host's byte order does not matter
    for (size_t i = 0; i < n; ++i) u |= static_cast<uint64_t>(b[i]) << (8 * i);
    switch (t) {
      case Scalar::kI8: return static_cast<int8_t>(u);
      case Scalar::kU8: return static_cast<double>(u);
      case Scalar::kI16: return static_cast<int16_t>(u);
      case Scalar::kU16: return static_cast<double>(u);
      case Scalar::kI32: return static_cast<int32_t>(u);
      case Scalar::kU32: return static_cast<double>(u);
      case Scalar::kF32: {
        const uint32_t u32 = static_cast<uint32_t>(u);
        float f;
        std::memcpy(&f, &u32, 4);
        if (!std::isfinite(f)) throw MeshError(mPath + ": " + what + " is not finite");
        return f;
      }
      case Scalar::kF64: {
        double d;
        std::memcpy(&d, &u, 8);
        if (!std::isfinite(d)) throw MeshError(mPath + ": " + what + " is not finite");
        return d;
      }
    }
    return 0;
  }

  std::istream& mIn;
  bool mBinary;
  std::string mPath;
};

int indexOf(const Element& e, std::initializer_list<const char*> names, bool list) {
  for (size_t i = 0; i < e.properties.size(); ++i)
    for (const char* n : names)
      if (e.properties[i].name == n && e.properties[i].list == list) return static_cast<int>(i);
  return -1;
}

/// The header: its format and elements, in order. Leaves `in` at the first byte of the body.
struct Header {
  bool binary = false;
  std::vector<Element> elements;
};

/// A `property` line after its keyword: `TYPE NAME` or `list COUNT_TYPE VALUE_TYPE NAME`.
Property readProperty(std::istringstream& words, const std::string& where) {
  Property p;
  std::string type;
  words >> type;
  if (type == "list") {
    std::string countType, valueType;
    words >> countType >> valueType >> p.name;
    p.list = true;
    if (!scalarOf(countType, &p.count) || !scalarOf(valueType, &p.value) || p.name.empty())
      throw MeshError(where + "`property list` needs a count type, a value type and a name");
  } else {
    words >> p.name;
    if (!scalarOf(type, &p.value) || p.name.empty()) throw MeshError(where + "unknown property type `" + type + "`");
  }
  return p;
}

Header readHeader(std::istream& in, const std::string& path) {
  std::string line;
  size_t lineNo = 0;
  auto nextLine = [&]() {
    if (!std::getline(in, line)) throw MeshError(path + ": the header has no end_header line");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    ++lineNo;
  };
  nextLine();
  if (line != "ply") throw MeshError(path + ":1: not a PLY file (the first line is not `ply`)");
  Header h;
  bool haveFormat = false;
  for (;;) {
    nextLine();
    const std::string where = path + ":" + std::to_string(lineNo) + ": ";
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "end_header") break;
    if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "format") {
      std::string format;
      words >> format;
      if (format == "binary_big_endian") throw MeshError(where + "binary big-endian PLY is not supported (ASCII and binary little-endian are)");
      if (format != "ascii" && format != "binary_little_endian") throw MeshError(where + "unknown PLY format `" + format + "`");
      h.binary = format == "binary_little_endian";
      haveFormat = true;
    } else if (keyword == "element") {
      Element e;
      if (!(words >> e.name >> e.count)) throw MeshError(where + "`element` needs a name and a count");
      h.elements.push_back(e);
    } else if (keyword == "property") {
      if (h.elements.empty()) throw MeshError(where + "`property` before any `element`");
      h.elements.back().properties.push_back(readProperty(words, where));
    } else {
      throw MeshError(where + "unknown header line `" + keyword + "`");
    }
  }
  if (!haveFormat) throw MeshError(path + ": the header has no `format` line");
  return h;
}

/// One element's records from the body: vertices become points, faces polygons; the values of
/// any other element (or property) are read past.
void readElement(const Element& e, Values& values, Mesh& mesh, const std::string& path) {
  const int xyz[3] = {indexOf(e, {"x"}, false), indexOf(e, {"y"}, false), indexOf(e, {"z"}, false)};
  const int faceList = indexOf(e, {"vertex_indices", "vertex_index"}, true);
  std::vector<int64_t> corners;
  for (uint64_t i = 0; i < e.count; ++i) {
    const std::string what = e.name + " " + std::to_string(i);
    std::array<double, 3> p = {0, 0, 0};
    corners.clear();
    for (size_t k = 0; k < e.properties.size(); ++k) {
      const Property& prop = e.properties[k];
      if (!prop.list) {
        const double v = values.next(prop.value, what);
        for (int a = 0; a < 3; ++a)
          if (e.name == "vertex" && static_cast<int>(k) == xyz[a]) p[a] = v;
        continue;
      }
      const double n = values.next(prop.count, what);
      if (!(n >= 0 && n <= 1e6 && n == std::floor(n))) throw MeshError(path + ": " + what + ": bad list length");
      for (int j = 0; j < static_cast<int>(n); ++j) {
        const double v = values.next(prop.value, what);
        if (e.name != "face" || static_cast<int>(k) != faceList) continue;
        if (v != std::floor(v) || std::fabs(v) > 4e9) throw MeshError(path + ": " + what + ": vertex index " + std::to_string(v) + " is not an integer index");
        corners.push_back(static_cast<int64_t>(v));
      }
    }
    if (e.name == "vertex") mesh.points.push_back(p);
    if (e.name == "face") addPolygon(mesh, corners, mesh.points.size(), path + ": " + what + ": ");
  }
}

}  // namespace

Mesh readPly(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MeshError(path + ": cannot read the mesh (" + std::strerror(errno) + ")");
  in.seekg(0, std::ios::end);
  const auto fileSize = static_cast<uint64_t>(in.tellg());
  in.seekg(0);
  const Header header = readHeader(in, path);
  const uint64_t body = fileSize - static_cast<uint64_t>(in.tellg());

  Mesh mesh;
  bool haveVertices = false, haveFaces = false;
  Values values(in, header.binary, path);
  for (const Element& e : header.elements) {
    // A count the rest of the file cannot hold is an error before anything is allocated.
    if (e.count > body) throw MeshError(path + ": the header promises " + std::to_string(e.count) + " " + e.name + " elements; the file is too short");
    if (e.name == "vertex") {
      if (indexOf(e, {"x"}, false) < 0 || indexOf(e, {"y"}, false) < 0 || indexOf(e, {"z"}, false) < 0)
        throw MeshError(path + ": element vertex has no x, y and z properties");
      mesh.points.reserve(e.count);
      haveVertices = true;
    }
    if (e.name == "face") {
      if (indexOf(e, {"vertex_indices", "vertex_index"}, true) < 0) throw MeshError(path + ": element face has no list property vertex_indices");
      if (!haveVertices) throw MeshError(path + ": element face comes before element vertex");
      haveFaces = true;
    }
    readElement(e, values, mesh, path);
  }
  if (!haveVertices || !haveFaces || mesh.polygons.empty())
    throw MeshError(path + ": the mesh has no faces (a PLY mesh needs elements vertex and face)");
  return mesh;
}

}  // namespace vdbake::scene
