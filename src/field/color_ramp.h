// Color ramps: a scalar mapped to linear RGB through sorted stops.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace vdbake::field {

using Rgb = std::array<float, 3>;

enum class RampInterpolation { kConstant, kLinear, kSmooth };

struct RampStop {
  double position;
  Rgb color;  ///< linear RGB (what Blender's color attribute expects)
};

class ColorRamp {
 public:
  ColorRamp() = default;
  /// Stops must be sorted by position (the recipe validator checks it) and non-empty.
  ColorRamp(std::vector<RampStop> stops, RampInterpolation interpolation);
  /// Color at v; clamps outside the first and last stop. NaN maps to the first stop.
  Rgb evaluate(double v) const;
  const std::vector<RampStop>& stops() const { return mStops; }

 private:
  std::vector<RampStop> mStops;
  RampInterpolation mInterpolation = RampInterpolation::kLinear;
};

/// Parses "#rrggbb" (sRGB, as color pickers give it) to linear RGB; false when malformed.
bool parseHexColor(const std::string& text, Rgb* linear);

}  // namespace vdbake::field
