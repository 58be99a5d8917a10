// `--max-memory SIZE`, as bake and farm take it: one parser and one message for both.
#pragma once

#include <cstdint>
#include <string>

namespace vdbake::cli {

/// The memory limit `--max-memory given` sets: the default (80% of RAM) when `given` is empty,
/// UsageError when it is not a size like 512M, 20G or 2T.
uint64_t memoryLimitOption(const std::string& given);

}  // namespace vdbake::cli
