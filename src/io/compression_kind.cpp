#include "io/compression_kind.h"

namespace vdbake {
namespace {

constexpr VdbCompression kAll[] = {VdbCompression::kAuto, VdbCompression::kBlosc, VdbCompression::kNone};

}  // namespace

const char* compressionName(VdbCompression c) {
  switch (c) {
    case VdbCompression::kAuto: return "auto";
    case VdbCompression::kBlosc: return "blosc";
    case VdbCompression::kNone: return "none";
  }
  return "auto";
}

bool parseCompression(const std::string& text, VdbCompression& out) {
  for (VdbCompression c : kAll)
    if (text == compressionName(c)) {
      out = c;
      return true;
    }
  return false;
}

VdbCompression compressionOf(const std::string& value) {
  VdbCompression c = VdbCompression::kAuto;
  parseCompression(value, c);  // CLI11 checked the name; empty stays auto
  return c;
}

std::vector<std::string> compressionNames() {
  std::vector<std::string> names;
  for (VdbCompression c : kAll) names.emplace_back(compressionName(c));
  return names;
}

}  // namespace vdbake
