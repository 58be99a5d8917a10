#include "cli/compression_option.h"

namespace vdbake::cli {

void addCompressionOption(CLI::App& cmd, std::string& value) {
  cmd.add_option("--compression", value,
                 "auto (default: Blosc where a sample of the leaves shrinks by 10% or more), blosc or none; "
                 "the active mask always")
      ->check(CLI::IsMember({"auto", "blosc", "none"}));
}

VdbCompression compressionOf(const std::string& value) {
  VdbCompression c = VdbCompression::kAuto;
  parseCompression(value, c);  // CLI11 checked the name; empty stays auto
  return c;
}

}  // namespace vdbake::cli
