// `--compression auto|blosc|none`, the same option on bake, merge and farm (io/vdb_compression.h).
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "io/vdb_compression.h"

namespace vdbake::cli {

/// Adds the option to `cmd`, storing its name in `value` (empty when not given: auto).
void addCompressionOption(CLI::App& cmd, std::string& value);
/// The compression an option value names; empty is auto.
VdbCompression compressionOf(const std::string& value);

}  // namespace vdbake::cli
