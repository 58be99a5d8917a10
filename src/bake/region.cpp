#include "bake/region.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace vdbake {
namespace {

/// One number of the list: all of `field` but surrounding spaces, finite. strtod alone would
/// also take "nan", "inf" and a trailing junk suffix (and sscanf's %lf takes them all).
bool parseNumber(const std::string& field, double* value) {
  const size_t first = field.find_first_not_of(" \t");
  if (first == std::string::npos) return false;
  const size_t last = field.find_last_not_of(" \t");
  const std::string text = field.substr(first, last - first + 1);
  char* end = nullptr;
  errno = 0;
  *value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && errno != ERANGE && std::isfinite(*value);
}

}  // namespace

bool parseRegion(const Domain& domain, const std::string& text, VoxelRange* out, std::string* error) {
  double v[6];
  size_t start = 0;
  int count = 0;
  for (;;) {
    const size_t comma = text.find(',', start);
    const std::string field = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (count == 6 || !parseNumber(field, &v[count])) {
      *error = count == 6 ? "expected six numbers x0,y0,z0,x1,y1,z1 (world units), got more"
                          : "expected six finite numbers x0,y0,z0,x1,y1,z1 (world units); number " +
                                std::to_string(count + 1) + " is `" + field + "`";
      return false;
    }
    ++count;
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (count != 6) {
    *error = "expected six numbers x0,y0,z0,x1,y1,z1 (world units), got " + std::to_string(count);
    return false;
  }
  for (int a = 0; a < 3; ++a)
    if (v[a] > v[a + 3]) {
      *error = std::string(1, "xyz"[a]) + "0 exceeds " + "xyz"[a] + "1";
      return false;
    }
  const VoxelRange r = voxelsInBox(domain, v, v + 3);
  for (int a = 0; a < 3; ++a)
    if (r.hi[a] < r.lo[a]) {
      *error = "the box holds no voxel centre of the domain";
      return false;
    }
  *out = r;
  return true;
}

std::string describeRange(const VoxelRange& r) {
  std::string s;
  for (int a = 0; a < 3; ++a)
    s += (a ? "," : "") + std::to_string(r.lo[a]) + "-" + std::to_string(r.hi[a]);
  return s;
}

}  // namespace vdbake
