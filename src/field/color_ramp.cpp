#include "field/color_ramp.h"

#include <algorithm>
#include <cmath>

namespace vdbake::field {

ColorRamp::ColorRamp(std::vector<RampStop> stops, RampInterpolation interpolation)
    : mStops(std::move(stops)), mInterpolation(interpolation) {}

Rgb ColorRamp::evaluate(double v) const {
  if (mStops.empty()) return {0, 0, 0};
  if (!(v > mStops.front().position)) return mStops.front().color;  // also catches NaN
  if (v >= mStops.back().position) return mStops.back().color;
  const auto hi = std::upper_bound(mStops.begin(), mStops.end(), v,
                                   [](double x, const RampStop& s) { return x < s.position; });
  const auto lo = hi - 1;
  if (mInterpolation == RampInterpolation::kConstant) return lo->color;
  double t = (v - lo->position) / (hi->position - lo->position);
  if (mInterpolation == RampInterpolation::kSmooth) t = t * t * (3.0 - 2.0 * t);
  Rgb c;
  for (int i = 0; i < 3; ++i)
    c[i] = static_cast<float>(lo->color[i] + t * (hi->color[i] - lo->color[i]));
  return c;
}

namespace {
float srgbToLinear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}
int hexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}
}  // namespace

bool parseHexColor(const std::string& text, Rgb* linear) {
  if (text.size() != 7 || text[0] != '#') return false;
  for (int i = 0; i < 3; ++i) {
    const int hi = hexDigit(text[1 + 2 * i]), lo = hexDigit(text[2 + 2 * i]);
    if (hi < 0 || lo < 0) return false;
    (*linear)[i] = srgbToLinear(static_cast<float>(hi * 16 + lo) / 255.0f);
  }
  return true;
}

}  // namespace vdbake::field
