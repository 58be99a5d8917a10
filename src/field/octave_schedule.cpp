#include "field/octave_schedule.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vdbake::field {
namespace {

/// Octave i is shifted by i times this (lattice units of that octave). With lacunarity exactly
/// 2 every octave's lattice would otherwise coincide, and Perlin fBm would be exactly 0 at every
/// integer point; shifts with irrational-looking ratios decorrelate them.
constexpr double kOctaveShift[3] = {17.6651254, 23.4012836, 19.1577731};
/// Per-octave seed step (golden-ratio increment) so octaves also draw different lattice values.
constexpr uint32_t kOctaveSeedStep = 0x9e3779b9u;

}  // namespace

OctaveSchedule::OctaveSchedule(const FractalSpec& spec) : mSpec(spec) {
  // The parameters refuse more than kMaxOctaves; a spec built in code must keep to it too.
  if (!(spec.octaves >= 0 && spec.octaves <= kMaxOctaves))
    throw std::invalid_argument("fractal octaves outside [0, kMaxOctaves]");
  const double whole = std::floor(spec.octaves);
  mWhole = static_cast<int>(whole);
  mFraction = spec.octaves - whole;
  mCount = mWhole + (mFraction > 0 ? 1 : 0);
  const double pwHL = std::pow(spec.lacunarity, -spec.H);
  double pwr = 1.0;
  for (int o = 0; o < kMaxCount; ++o, pwr *= pwHL) {
    mSpectral[o] = pwr;
    if (o < mCount)
      mFbmWeight[o] = (spec.useH ? std::pow(spec.lacunarity, -spec.H * o) : std::pow(spec.gain, o)) * fade(o);
    if (o >= mCount) break;
  }
}

noise::NoiseTransform OctaveSchedule::transform(int o, double time) const {
  const FractalSpec& s = mSpec;
  const double scale = std::pow(s.lacunarity, o);
  noise::NoiseTransform xf;
  for (int a = 0; a < 3; ++a) {
    xf.scale[a] = s.frequency[a] * scale;
    xf.offset[a] = (s.shift[a] - s.velocity[a] * time * s.frequency[a]) * scale + kOctaveShift[a] * o;
    xf.period[a] = static_cast<uint32_t>(std::llround(s.period[a] * scale));
  }
  xf.seed = s.seed + kOctaveSeedStep * static_cast<uint32_t>(o);
  return xf;
}

noise::NoiseTransform4 OctaveSchedule::transform4(int o, double time, double* w) const {
  const noise::NoiseTransform xf = transform(o, time);
  noise::NoiseTransform4 xf4;
  for (int a = 0; a < 3; ++a) {
    xf4.scale[a] = xf.scale[a];
    xf4.offset[a] = xf.offset[a];
    xf4.period[a] = xf.period[a];
  }
  xf4.seed = xf.seed;
  *w = mSpec.evolve * time * std::pow(mSpec.lacunarity, o) + kOctaveShift[0] * o;
  return xf4;
}

}  // namespace vdbake::field
