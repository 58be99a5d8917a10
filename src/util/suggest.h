// "Did you mean" suggestions for misspelt names.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace vdbake {

/// Edit distance counting a swap of neighbouring letters as one edit (optimal string alignment).
size_t editDistance(std::string_view a, std::string_view b);

/// Returns " (did you mean `best`?)" when a candidate is close to `word`, else "". Words longer
/// than limits::kMaxSuggestLength get no suggestion; the work is bounded by the candidates.
std::string didYouMean(std::string_view word, const std::vector<std::string>& candidates);

/// `s` for an error message: itself up to 64 bytes, else its first 48 and "... (N bytes)", so a
/// hostile value cannot turn the one-line error into megabytes.
std::string abbreviate(std::string_view s);

}  // namespace vdbake
