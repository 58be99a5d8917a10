#include "io/nanovdb_codec.h"

namespace vdbake {
namespace {

constexpr NanoCodec kAll[] = {NanoCodec::kFloat, NanoCodec::kFp16, NanoCodec::kFp8, NanoCodec::kFp4, NanoCodec::kFpN};

}  // namespace

std::optional<NanoCodec> nanoCodecNamed(const std::string& name) {
  for (NanoCodec c : kAll)
    if (name == nanoCodecName(c)) return c;
  return std::nullopt;
}

const char* nanoCodecName(NanoCodec codec) {
  switch (codec) {
    case NanoCodec::kFloat: return "float";
    case NanoCodec::kFp16: return "fp16";
    case NanoCodec::kFp8: return "fp8";
    case NanoCodec::kFp4: return "fp4";
    case NanoCodec::kFpN: return "fpN";
  }
  return "?";
}

std::string nanoCodecNames() {
  std::string s;
  for (NanoCodec c : kAll) s += (s.empty() ? "" : ", ") + std::string(nanoCodecName(c));
  return s;
}

}  // namespace vdbake
