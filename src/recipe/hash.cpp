#include "recipe/hash.h"

#include <cerrno>
#include <cstdio>
#include <fstream>
#include <vector>

#include "util/input_file.h"

namespace vdbake {

uint64_t fnv1a64(std::string_view data, uint64_t h) {
  for (unsigned char c : data) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

std::string toHex(uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

bool fnv1a64File(const std::string& path, uint64_t* h) {
  // The fields that read the file refused anything else already; never block on a FIFO here.
  if (!nonRegularFileKind(path).empty()) {
    errno = EINVAL;
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::vector<char> buf(1 << 16);
  uint64_t length = 0, v = *h;
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const auto n = static_cast<size_t>(in.gcount());
    v = fnv1a64(std::string_view(buf.data(), n), v);
    length += n;
  }
  if (in.bad()) return false;
  // The length ends the file's part, so two files cannot trade bytes across their boundary.
  *h = fnv1a64(std::to_string(length), fnv1a64(std::string_view("\0", 1), v));
  return true;
}

}  // namespace vdbake
