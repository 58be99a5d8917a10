#include "util/number_text.h"

#include <cstdio>

namespace vdbake {

std::string formatNumber(double v, int significantDigits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", significantDigits, v);
  return buf;
}

}  // namespace vdbake
