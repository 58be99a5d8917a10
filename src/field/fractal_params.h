// Parameter declarations and reading shared by every kind built on fractal.h (noise, fBm,
// multifractals, marble, wood, vector noise): one definition of `frequency`, `octaves`, ...
#pragma once

#include <vector>

#include "field/fractal.h"
#include "field/params.h"
#include "field/registry.h"

namespace vdbake::field {

/// frequency, shift, velocity, evolve, period, seed.
std::vector<ParamSpec> latticeParams(double defaultFrequency);
ParamSpec basisParam();
ParamSpec shapeParam();
ParamSpec octavesParam(double def, double min);
ParamSpec lacunarityParam();
ParamSpec hParam(double def);
ParamSpec offsetParam(double def);
ParamSpec gainParam();
/// basis, the lattice parameters, octaves, lacunarity and gain: an fBm-style sum.
std::vector<ParamSpec> sumParams(double defaultFrequency, double defaultOctaves);

/// The spec of a kind's parameters, validated as a whole (throws ParamError); `ctx` supplies the
/// recipe seed. Kinds with a fixed basis (one octave of perlin, ...) pass it as `single`.
FractalSpec readSpec(const ParamValues& v, const BuildContext& ctx, const noise::Basis* single = nullptr);

}  // namespace vdbake::field
