// Numbers in messages and reports, written compactly ("%g" style): one formatter for every room,
// so a value reads the same in a recipe error, a mesh error and a bake summary.
#pragma once

#include <string>

namespace vdbake {

/// `v` with at most `significantDigits` significant digits, "%g" style: 0.25, 1e+12, nan, inf.
/// Messages about recipe values use the default (10: a value reads back as written); a message
/// that only needs a magnitude asks for fewer.
std::string formatNumber(double v, int significantDigits = 10);

}  // namespace vdbake
