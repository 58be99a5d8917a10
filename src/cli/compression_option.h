// `vdbake merge --compression`: the bake option of the same name, declared in job/bake_request.cpp
// (bake and farm take it from that table directly), so a merge writes what a bake would.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "io/compression_kind.h"

namespace vdbake::cli {

/// Adds the option to `cmd`, storing its name in `value` (empty when not given: auto).
void addCompressionOption(CLI::App& cmd, std::string& value);

}  // namespace vdbake::cli
