#include "job/frames.h"

#include <cstdio>

#include "job/request_error.h"

namespace vdbake::job {

/// The frames to bake: the recipe's, or the --frames subset of them ("12" or "10-20").
std::vector<int64_t> framesToBake(const Recipe& recipe, const std::string& arg) {
  const Animation& a = recipe.animation;
  if (!a.enabled) {
    if (!arg.empty()) throw RequestError("--frames " + arg + ": " + recipe.path + " has no [animation]");
    return {0};
  }
  int64_t first = a.first, last = a.last;
  if (!arg.empty()) {
    long long lo = 0, hi = 0;
    char tail = 0;
    const int n = std::sscanf(arg.c_str(), "%lld-%lld%c", &lo, &hi, &tail);
    if (n == 1 && arg.find('-') == std::string::npos) hi = lo;
    else if (n != 2) throw RequestError("--frames " + arg + ": expected a frame (12) or a range (10-20)");
    if (lo > hi || lo < a.first || hi > a.last)
      throw RequestError("--frames " + arg + ": the recipe's frames are " + std::to_string(a.first) + "-" +
                       std::to_string(a.last));
    first = lo;
    last = hi;
  }
  std::vector<int64_t> frames;
  for (int64_t f = first; f <= last; ++f) frames.push_back(f);
  return frames;
}

}  // namespace vdbake::job
