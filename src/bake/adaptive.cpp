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

double leafRoughness(const std::vector<const double*>& channels, const std::vector<const double*>& halos) {
  constexpr int n = field::kBlockDim;
  double worst = 0;
  for (size_t c = 0; c < channels.size(); ++c) {
    const double* v = channels[c];
    const double* halo = halos[c];
    // The value one step from voxel p along `axis` (dir -1 or +1), from the halo beyond a face.
    const auto step = [v, halo](const int p[3], int axis, int dir) {
      int q[3] = {p[0], p[1], p[2]};
      q[axis] += dir;
      if (q[axis] < 0 || q[axis] >= n) {
        const int u = axis == 0 ? p[1] : p[0], w = axis == 2 ? p[1] : p[2];
        return halo[haloIndex(axis, dir > 0, u, w)];
      }
      return v[(q[0] << 6) | (q[1] << 3) | q[2]];
    };
    double sum = 0;
    for (int x = 0; x < n; ++x)
      for (int y = 0; y < n; ++y)
        for (int z = 0; z < n; ++z) {
          const int p[3] = {x, y, z};
          const double centre = v[(x << 6) | (y << 3) | z];
          double lap = 0;
          for (int a = 0; a < 3; ++a) lap += step(p, a, -1) - 2 * centre + step(p, a, +1);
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
