// `--nanovdb-codec float|fp16|fp8|fp4|fpN`, the same option on bake and convert (io/nanovdb_writer.h).
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "io/nanovdb_codec.h"

namespace vdbake::cli {

/// Adds the option to `cmd`, storing its name in `value` (empty when not given: float).
void addNanoCodecOption(CLI::App& cmd, std::string& value);
/// The codec an option value names; empty is float. Throws UsageError naming the codecs.
NanoCodec nanoCodecOption(const std::string& value);

}  // namespace vdbake::cli
