// --set key=value: overrides applied to the parsed TOML tree before validation, so they get
// exactly the same checks as values written in the file.
#pragma once

#include <string>
#include <vector>

#include <toml++/toml.h>

#include "recipe/toml_util.h"

namespace vdbake {

/// Applies each "dotted.key=value" to `root`. `value` is read as a TOML value (number, bool,
/// array, quoted string); anything that does not parse as one is taken as a bare string.
/// Every table on the path must exist; the last key may be new. Throws RecipeError.
void applyOverrides(toml::table& root, const std::vector<std::string>& overrides, SourceMap& sources);

}  // namespace vdbake
