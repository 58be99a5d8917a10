// "Did you mean" suggestions for misspelt names.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace vdbake {

/// Edit distance counting a swap of neighbouring letters as one edit (optimal string alignment).
size_t editDistance(std::string_view a, std::string_view b);

/// Returns " (did you mean `best`?)" when a candidate is close to `word`, else "".
std::string didYouMean(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace vdbake
