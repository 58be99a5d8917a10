#include "util/suggest.h"

#include <algorithm>

#include "util/limits.h"

namespace vdbake {

size_t editDistance(std::string_view a, std::string_view b) {
  // Optimal string alignment: insertions, deletions, substitutions and swaps of neighbours each
  // cost one, because a swap ("nosie") is the most common typo of all. Three rolling rows (the
  // swap looks two back) keep the memory linear in b.
  std::vector<size_t> before(b.size() + 1), previous(b.size() + 1), current(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) previous[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    current[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, previous[j - 1] + (a[i - 1] != b[j - 1] ? 1u : 0u)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) current[j] = std::min(current[j], before[j - 2] + 1);
    }
    std::swap(before, previous);
    std::swap(previous, current);
  }
  return previous[b.size()];
}

std::string didYouMean(std::string_view word, const std::vector<std::string>& candidates) {
  // Close enough to be a typo: at most a third of the word's letters changed (at least one).
  // The distance is at least the difference in length, so candidates further apart than that
  // are skipped unmeasured, and a word longer than any name is no typo: the work stays bounded
  // by the names' lengths whatever the word (a 50 MB string value costs nothing).
  if (word.size() > limits::kMaxSuggestLength) return {};
  const size_t budget = std::max<size_t>(1, word.size() / 3);
  const std::string* best = nullptr;
  size_t bestDistance = 0;
  for (const auto& c : candidates) {
    const size_t gap = c.size() > word.size() ? c.size() - word.size() : word.size() - c.size();
    if (gap > budget) continue;
    const size_t d = editDistance(word, c);
    if (!best || d < bestDistance) {
      best = &c;
      bestDistance = d;
    }
  }
  if (!best || bestDistance > budget) return {};
  return " (did you mean `" + *best + "`?)";
}

std::string abbreviate(std::string_view s) {
  if (s.size() <= 64) return std::string(s);
  size_t cut = 48;
  while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xc0) == 0x80) --cut;  // not inside a UTF-8 letter
  return std::string(s.substr(0, cut)) + "... (" + std::to_string(s.size()) + " bytes)";
}

}  // namespace vdbake
