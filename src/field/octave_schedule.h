// The octaves a fractal sums, in one place: how many, the fade of the last one, their weights
// and their lattices. Every sum (fractal.cpp), its bounds (fractal_bounds.cpp), fBm's gradient
// and its bound (nodes_vector.cpp) and the Worley fractal read the schedule here, so a bound
// cannot drift from the sum it bounds.
#pragma once

#include <array>

#include "field/fractal_spec.h"
#include "noise/noise.h"

namespace vdbake::field {

class OctaveSchedule {
 public:
  /// The octaves of `spec` as given (band limiting happens before: bandLimitedSpec()).
  explicit OctaveSchedule(const FractalSpec& spec);

  /// Octaves evaluated: the whole ones and, when spec.octaves has a fraction, the one after
  /// them, faded in by that fraction.
  int count() const { return mCount; }
  /// Whole (unfaded) octaves.
  int whole() const { return mWhole; }
  /// The fraction the last octave is faded by (0: every octave is whole).
  double fraction() const { return mFraction; }
  /// 1 for a whole octave, the fraction for the faded one.
  double fade(int o) const { return o == mWhole ? mFraction : 1.0; }

  /// fBm's amplitude of octave o, faded: gain^o, or lacunarity^(-H o) with spec.useH.
  double fbmWeight(int o) const { return mFbmWeight[o]; }
  /// Musgrave's pwr_o = lacunarity^(-H o), unfaded, as the running product his multifractals
  /// accumulate (pwr_0 = 1; defined up to count(), where the faded multifractal factor needs it).
  double spectralWeight(int o) const { return mSpectral[o]; }

  /// Octave o's map into noise space at `time`: frequency and shift scaled by lacunarity^o,
  /// moved by velocity t, shifted and reseeded per octave (so octaves never share a lattice,
  /// even at lacunarity 2); periods scale with the (whole) lacunarity.
  noise::NoiseTransform transform(int o, double time) const;
  /// The 4D version for evolving noise; *w = evolve t lacunarity^o (plus the octave's shift).
  noise::NoiseTransform4 transform4(int o, double time, double* w) const;

 private:
  static constexpr int kMaxCount = static_cast<int>(kMaxOctaves) + 1;
  const FractalSpec& mSpec;
  int mWhole;
  double mFraction;
  int mCount;
  std::array<double, kMaxCount> mFbmWeight;
  std::array<double, kMaxCount> mSpectral;
};

}  // namespace vdbake::field
