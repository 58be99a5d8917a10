// `vdbake set RECIPE key=value ...`: rewrites values of a recipe's text in place, by the source
// location of each value, so every other byte (comments, order, spacing) stays as it was.
#pragma once

#include <string>
#include <vector>

namespace vdbake {

/// `text` with each "dotted.key=value" applied: an existing value's characters are replaced by
/// `value` (a TOML value; a bare word becomes a quoted string, as with --set); a key the recipe
/// does not write yet becomes a new line after the last value of its table. The table must
/// exist and not be inline. Throws RecipeError ("path: key=value: ..."). Does not validate the
/// result as a recipe: the caller parses it.
std::string setRecipeValues(const std::string& text, const std::string& path,
                            const std::vector<std::string>& assignments);

}  // namespace vdbake
