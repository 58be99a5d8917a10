#include "recipe/suggest.h"

#include <algorithm>

namespace vdbake {

size_t editDistance(std::string_view a, std::string_view b) {
  // Optimal string alignment: insertions, deletions, substitutions and swaps of neighbours each
  // cost one, because a swap ("nosie") is the most common typo of all.
  std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
  for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (size_t i = 1; i <= a.size(); ++i)
    for (size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] != b[j - 1] ? 1u : 0u)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

std::string didYouMean(std::string_view word, const std::vector<std::string>& candidates) {
  const std::string* best = nullptr;
  size_t bestDistance = 0;
  for (const auto& c : candidates) {
    const size_t d = editDistance(word, c);
    if (!best || d < bestDistance) {
      best = &c;
      bestDistance = d;
    }
  }
  // Close enough to be a typo: at most a third of the word's letters changed (at least one).
  if (!best || bestDistance > std::max<size_t>(1, word.size() / 3)) return {};
  return " (did you mean `" + *best + "`?)";
}

}  // namespace vdbake
