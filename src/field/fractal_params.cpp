#include "field/fractal_params.h"

#include <cmath>

#include "field/param_builders.h"

namespace vdbake::field {

namespace {

BasisShape parseShape(const std::string& s) {
  return s == "abs" ? BasisShape::kAbs : s == "ridge" ? BasisShape::kRidge : BasisShape::kSigned;
}

}  // namespace

std::vector<ParamSpec> latticeParams(double defaultFrequency) {
  return {vec3Param("frequency", {defaultFrequency, defaultFrequency, defaultFrequency}, 0.0, 1e12,
                    "lattice cells per world unit; one number or [fx, fy, fz]"),
          vec3Param("shift", {0, 0, 0}, -1e15, 1e15, "translation in noise space (lattice units)"),
          vec3Param("velocity", {0, 0, 0}, -1e9, 1e9, "world units per second the pattern moves (uses time t)"),
          floatParam("evolve", 0.0, -1e9, 1e9, "lattice units per second along a 4th axis: changes in place over time (perlin, simplex)"),
          vec3Param("period", {0, 0, 0}, 0, 4294967295.0,
                    "whole lattice cells after which the noise repeats per axis (0: never); a domain of whole periods tiles"),
          intParam("seed", 0, 0, 4294967295, "added to the recipe seed")};
}

ParamSpec basisParam() { return choiceParam("basis", "perlin", fractalBasisNames(), "noise summed per octave"); }
ParamSpec shapeParam() {
  return choiceParam("basis_mode", "signed", {"signed", "abs", "ridge"},
                     "each octave's basis as n, |n| or 1 - |n| (ridges, slickrock)");
}
ParamSpec octavesParam(double def, double min) {
  return floatParam("octaves", def, min, kMaxOctaves, "number of octaves; a fraction fades the last one in");
}
ParamSpec lacunarityParam() {
  return floatParam("lacunarity", 2.0, 1.0, 16.0, "frequency ratio between octaves (octaves are shifted, so 2 is safe)");
}
ParamSpec hParam(double def) {
  return floatParam("H", def, -2.0, 4.0, "fractal increment: octave i has amplitude lacunarity^(-H i)");
}
ParamSpec offsetParam(double def) { return floatParam("offset", def, -10.0, 10.0, "Musgrave's offset"); }

ParamSpec gainParam() { return floatParam("gain", 0.5, 0.0, 2.0, "amplitude ratio between octaves"); }

std::vector<ParamSpec> sumParams(double defaultFrequency, double defaultOctaves) {
  std::vector<ParamSpec> p = {basisParam()};
  for (auto& l : latticeParams(defaultFrequency)) p.push_back(l);
  p.push_back(octavesParam(defaultOctaves, 0));
  p.push_back(lacunarityParam());
  p.push_back(gainParam());
  return p;
}

FractalSpec readSpec(const ParamValues& v, const BuildContext& ctx, const noise::Basis* single) {
  FractalSpec s;
  if (single) {
    s.basis = *single;
    s.octaves = 1;
  }
  if (v.has("basis")) parseFractalBasis(v.string("basis"), &s);
  if (v.has("basis_mode")) s.shape = parseShape(v.string("basis_mode"));
  s.frequency = v.vec3("frequency");
  s.shift = v.vec3("shift");
  s.velocity = v.vec3("velocity");
  s.seed = ctx.recipeSeed + static_cast<uint32_t>(v.integer("seed"));
  if (v.has("octaves")) s.octaves = v.number("octaves");
  if (v.has("lacunarity")) s.lacunarity = v.number("lacunarity");
  if (v.has("gain")) s.gain = v.number("gain");
  if (v.has("H")) s.H = v.number("H");
  if (v.has("offset")) s.offset = v.number("offset");
  s.evolve = v.number("evolve");
  const Vec3& period = v.vec3("period");
  const bool periodic = period[0] != 0 || period[1] != 0 || period[2] != 0;
  for (int a = 0; a < 3; ++a) {
    if (period[a] != std::floor(period[a])) throw ParamError("period", "periods are whole numbers of lattice cells");
    s.period[a] = period[a];
  }
  if (periodic && s.cellular == CellularBasis::kNone && !noise::basisSupportsPeriod(s.basis))
    throw ParamError("period", "simplex lattices do not repeat along axes; use perlin, value or worley noise to tile");
  if (periodic && s.octaves > 1 && s.lacunarity != std::floor(s.lacunarity))
    throw ParamError("lacunarity", "a periodic fractal needs a whole-number lacunarity, so every octave repeats too");
  if (s.evolve != 0 && (s.cellular != CellularBasis::kNone ||
                        (s.basis != noise::Basis::kPerlin && s.basis != noise::Basis::kSimplex)))
    throw ParamError("evolve", "only perlin and simplex noise evolve (in 4D)");
  return s;
}

}  // namespace vdbake::field
