// `--nanovdb-codec float|fp16|fp8|fp4|fpN` on merge and convert (bake's is the request table's;
// job/nanovdb_request.h reads the name).
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace vdbake::cli {

/// Adds the option to `cmd`, storing its name in `value` (empty when not given: float).
void addNanoCodecOption(CLI::App& cmd, std::string& value);

}  // namespace vdbake::cli
