// A cheap scan of TOML text for nesting deeper than a limit, run before toml++ parses it.
// toml++ limits nested values (inline tables, arrays) but not the segments of dotted keys and
// table headers, and builds (and later frees) one nested table per segment, recursively: a
// header of 100,000 segments overflows the stack. This scan counts both.
#pragma once

#include <cstddef>
#include <string_view>

#include "recipe/string_location.h"

namespace vdbake {

/// Where the nesting of tables and keys in `text` first exceeds `limit` levels, counting each
/// segment of a table header or dotted key and each inline table or array around a value; line
/// 0 when it never does. Text that is not valid TOML is scanned as far as it goes (toml++ then
/// reports the syntax error): the scan never fails itself, and is linear in the text.
TextPosition findTomlNestingBeyond(std::string_view text, size_t limit);

}  // namespace vdbake
