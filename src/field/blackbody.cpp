#include "field/blackbody.h"

#include <algorithm>
#include <cmath>

namespace vdbake::field {
namespace {

/// Piecewise Gaussian of the CIE fit: width s1 below the mean, s2 above.
double lobe(double lambda, double mean, double s1, double s2) {
  const double t = (lambda - mean) / (lambda < mean ? s1 : s2);
  return std::exp(-0.5 * t * t);
}

/// Planck's spectral radiance at wavelength `nm`, up to a constant factor.
double planck(double nm, double kelvin) {
  constexpr double kC2 = 1.4387769e7;  // second radiation constant hc/k in nm*K
  const double l = nm;
  return 1.0 / (l * l * l * l * l * (std::exp(kC2 / (l * kelvin)) - 1.0));
}

}  // namespace

Rgb blackbodyColor(double kelvin) {
  kelvin = std::clamp(kelvin, 100.0, 1e6);
  double X = 0, Y = 0, Z = 0;
  for (double nm = 380; nm <= 780; nm += 5) {
    const double b = planck(nm, kelvin);
    X += b * (1.056 * lobe(nm, 599.8, 37.9, 31.0) + 0.362 * lobe(nm, 442.0, 16.0, 26.7) -
              0.065 * lobe(nm, 501.1, 20.4, 26.2));
    Y += b * (0.821 * lobe(nm, 568.8, 46.9, 40.5) + 0.286 * lobe(nm, 530.9, 16.3, 31.1));
    Z += b * (1.217 * lobe(nm, 437.0, 11.8, 36.0) + 0.681 * lobe(nm, 459.0, 26.0, 13.8));
  }
  // XYZ to linear Rec.709 / sRGB primaries (D65).
  double rgb[3] = {3.2406 * X - 1.5372 * Y - 0.4986 * Z, -0.9689 * X + 1.8758 * Y + 0.0415 * Z,
                   0.0557 * X - 0.2040 * Y + 1.0570 * Z};
  double peak = 0;
  for (double& c : rgb) {
    c = std::max(c, 0.0);
    peak = std::max(peak, c);
  }
  if (!(peak > 0)) return {0, 0, 0};
  return {static_cast<float>(rgb[0] / peak), static_cast<float>(rgb[1] / peak), static_cast<float>(rgb[2] / peak)};
}

ColorRamp blackbodyRamp() {
  std::vector<RampStop> stops;
  for (double k = 500; k <= 12000; k += 100) stops.push_back({k, blackbodyColor(k)});
  return ColorRamp(std::move(stops), RampInterpolation::kLinear);
}

}  // namespace vdbake::field
