#include "bake/adaptive.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "field/block.h"
#include "util/number_text.h"

namespace vdbake {

int adaptiveLevel(double roughness, double tolerance) {
  for (int k : kAdaptiveLevels)
    if (roughness <= tolerance * k * k) return k;
  return kAdaptiveMaxLevel;
}

double leafRoughness(const std::vector<const double*>& channels) {
  constexpr int n = field::kBlockDim;
  // Second difference along one axis at index j of 0..7, centred one voxel inside at the faces.
  const auto centre = [](int j) { return std::clamp(j, 1, n - 2); };
  double worst = 0;
  for (const double* v : channels) {
    const auto at = [v](int x, int y, int z) { return v[(x << 6) | (y << 3) | z]; };
    double sum = 0;
    for (int x = 0; x < n; ++x)
      for (int y = 0; y < n; ++y)
        for (int z = 0; z < n; ++z) {
          const int cx = centre(x), cy = centre(y), cz = centre(z);
          const double lap = at(cx - 1, y, z) - 2 * at(cx, y, z) + at(cx + 1, y, z) + at(x, cy - 1, z) - 2 * at(x, cy, z) +
                             at(x, cy + 1, z) + at(x, y, cz - 1) - 2 * at(x, y, cz) + at(x, y, cz + 1);
          const double e = lap / 24.0;
          sum += e * e;
        }
    const double rms = std::sqrt(sum / (n * n * n));
    if (std::isfinite(rms)) worst = std::max(worst, rms);
  }
  return worst;
}

Quality adaptiveQuality(double tolerance, bool bandLimit) {
  Quality q;
  q.preset = "custom";
  q.supersample = kAdaptiveMaxLevel;
  q.bandLimit = bandLimit;
  q.bandScale = 1.0;
  q.precision = noise::Precision::kFloat;
  q.adaptiveTolerance = tolerance;
  return q;
}

std::string adaptiveName(double tolerance, bool bandLimit) {
  return std::string(bandLimit ? "adaptive-band" : "adaptive") + "@" + formatNumber(tolerance);
}

bool parseAdaptiveName(const std::string& name, Quality* quality) {
  const size_t at = name.find('@');
  const std::string head = name.substr(0, at);
  if (head != "adaptive" && head != "adaptive-band") return false;
  double tolerance = kDefaultAdaptiveTolerance;
  if (at != std::string::npos) {
    const std::string number = name.substr(at + 1);
    char* stop = nullptr;
    tolerance = std::strtod(number.c_str(), &stop);
    if (number.empty() || *stop != '\0' || !std::isfinite(tolerance) || tolerance <= 0)
      throw std::invalid_argument("--sampling " + name + ": `" + number + "` is not a positive tolerance (an RMSE such as 1e-3)");
  }
  *quality = adaptiveQuality(tolerance, head == "adaptive-band");
  return true;
}

}  // namespace vdbake
