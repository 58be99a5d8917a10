#include "field/param_groups.h"

#include <cmath>
#include <utility>

#include "field/param_builders.h"

namespace vdbake::field {
namespace {

// The keys of the groups' parameters: each declared and read through the same constant.
constexpr ParamKey<std::string> kBasis{"basis"}, kBasisMode{"basis_mode"};
constexpr ParamKey<Vec3> kFrequency{"frequency"}, kShift{"shift"}, kVelocity{"velocity"}, kPeriod{"period"};
constexpr ParamKey<double> kEvolve{"evolve"};
constexpr ParamKey<int64_t> kSeed{"seed"};
constexpr ParamKey<double> kOctaves{"octaves"}, kLacunarity{"lacunarity"}, kGain{"gain"}, kH{"H"}, kOffset{"offset"};
constexpr ParamKey<double> kJitter{"jitter"}, kMinkowskiP{"minkowski_p"}, kBias{"bias"};
constexpr ParamKey<std::string> kMetric{"metric"}, kDistance{"distance"}, kOutput{"output"};
constexpr ParamKey<double> kWeight[4] = {{"c1"}, {"c2"}, {"c3"}, {"c4"}};

/// The recipe names of the basis shapes: the choice list and the parser both read this table.
constexpr std::pair<BasisShape, const char*> kShapeNames[] = {
    {BasisShape::kSigned, "signed"}, {BasisShape::kAbs, "abs"}, {BasisShape::kRidge, "ridge"}};

/// Every name of an enum whose values run from 0 to `last`, from its name function.
template <typename Enum, typename NameOf>
std::vector<std::string> enumNames(Enum last, NameOf nameOf) {
  std::vector<std::string> names;
  for (int i = 0; i <= static_cast<int>(last); ++i) names.emplace_back(nameOf(static_cast<Enum>(i)));
  return names;
}

ParamSpec seedParam() { return intParam(kSeed, 0, 0, 4294967295, "added to the recipe seed"); }

}  // namespace

SpecGroup basisGroup(std::vector<std::string> choices, std::string doc) {
  std::string def = choices.front();
  return {{choiceParam(kBasis, std::move(def), std::move(choices), std::move(doc))},
          [](const ParamValues& v, const BuildContext&, FractalSpec& s) { parseFractalBasis(v.get(kBasis), &s); }};
}

SpecGroup shapeGroup() {
  std::vector<std::string> names;
  for (const auto& [shape, name] : kShapeNames) names.emplace_back(name);
  return {{choiceParam(kBasisMode, "signed", names, "each octave's basis as n, |n| or 1 - |n| (ridges, slickrock)")},
          [](const ParamValues& v, const BuildContext&, FractalSpec& s) {
            for (const auto& [shape, name] : kShapeNames)
              if (v.get(kBasisMode) == name) s.shape = shape;
          }};
}

SpecGroup placementGroup(double defaultFrequency) {
  const double f = defaultFrequency;
  return {{softRange(vec3Param(kFrequency, {f, f, f}, 0.0, 1e12, "lattice cells per world unit; one number or [fx, fy, fz]"), 0.1, 32),
           softRange(vec3Param(kShift, {0, 0, 0}, -1e15, 1e15, "translation in noise space (lattice units)"), -10, 10),
           seedParam()},
          [](const ParamValues& v, const BuildContext& ctx, FractalSpec& s) {
            s.frequency = v.get(kFrequency);
            s.shift = v.get(kShift);
            s.seed = ctx.recipeSeed + static_cast<uint32_t>(v.get(kSeed));
          }};
}

SpecGroup latticeGroup(double defaultFrequency) {
  SpecGroup placement = placementGroup(defaultFrequency);
  std::vector<ParamSpec> params = {
      placement.params[0], placement.params[1],
      softRange(vec3Param(kVelocity, {0, 0, 0}, -1e9, 1e9, "world units per second the pattern moves (uses time t)"), -1, 1),
      softRange(floatParam(kEvolve, 0.0, -1e9, 1e9, "lattice units per second along a 4th axis: changes in place over time (perlin, simplex)"), 0, 2),
      vec3Param(kPeriod, {0, 0, 0}, 0, 4294967295.0,
                "whole lattice cells after which the noise repeats per axis (0: never); a domain of whole periods tiles"),
      placement.params[2]};
  return {std::move(params), [place = placement.apply](const ParamValues& v, const BuildContext& ctx, FractalSpec& s) {
            place(v, ctx, s);
            s.velocity = v.get(kVelocity);
            s.evolve = v.get(kEvolve);
            const Vec3& period = v.get(kPeriod);
            for (int a = 0; a < 3; ++a) {
              if (period[a] != std::floor(period[a])) throw ParamError(kPeriod, "periods are whole numbers of lattice cells");
              s.period[a] = period[a];
            }
          }};
}

SpecGroup octavesGroup(double defaultOctaves, double minOctaves) {
  return {{softRange(floatParam(kOctaves, defaultOctaves, minOctaves, kMaxOctaves,
                                "number of octaves; a fraction fades the last one in"),
                     std::max(1.0, minOctaves), 10),
           softRange(floatParam(kLacunarity, 2.0, 1.0, 16.0, "frequency ratio between octaves (octaves are shifted, so 2 is safe)"), 1.5, 4)},
          [](const ParamValues& v, const BuildContext&, FractalSpec& s) {
            s.octaves = v.get(kOctaves);
            s.lacunarity = v.get(kLacunarity);
          }};
}

SpecGroup fbmGainGroup() {
  return {{softRange(floatParam(kGain, 0.5, 0.0, 2.0, "amplitude ratio between octaves"), 0, 1)},
          [](const ParamValues& v, const BuildContext&, FractalSpec& s) { s.gain = v.get(kGain); }};
}

SpecGroup fbmHGroup() {
  return {{softRange(optionalParam(floatParam(kH, 1.0, -2.0, 4.0, "instead of gain: octave i has amplitude lacunarity^(-H i)")), 0, 2)},
          [](const ParamValues& v, const BuildContext&, FractalSpec& s) {
            s.useH = v.has(kH);
            if (s.useH) s.H = v.get(kH);
          }};
}

SpecGroup musgraveGroup(double defaultH, double defaultOffset) {
  return {{softRange(floatParam(kH, defaultH, -2.0, 4.0, "fractal increment: octave i has amplitude lacunarity^(-H i)"), 0, 2),
           softRange(floatParam(kOffset, defaultOffset, -10.0, 10.0, "Musgrave's offset"), 0, 2)},
          [](const ParamValues& v, const BuildContext&, FractalSpec& s) {
            s.H = v.get(kH);
            s.offset = v.get(kOffset);
          }};
}

SpecGroup musgraveGainGroup(double defaultGain) {
  return {{softRange(floatParam(kGain, defaultGain, 0.0, 10.0, "Musgrave's gain: how strongly a rough octave roughens the next"), 0, 4)},
          [](const ParamValues& v, const BuildContext&, FractalSpec& s) { s.gain = v.get(kGain); }};
}

SpecGroups sumGroups(double defaultFrequency, double defaultOctaves) {
  return {basisGroup(), latticeGroup(defaultFrequency), octavesGroup(defaultOctaves, 0), fbmGainGroup()};
}

FractalSpec readSpec(const SpecGroups& groups, const ParamValues& v, const BuildContext& ctx, FractalSpec base) {
  groups.apply(v, ctx, base);
  validateSpec(base);
  return base;
}

void validateSpec(const FractalSpec& s) {
  const bool periodic = s.period[0] != 0 || s.period[1] != 0 || s.period[2] != 0;
  if (periodic && s.cellular == CellularBasis::kNone && !noise::basisSupportsPeriod(s.basis))
    throw ParamError(kPeriod, "simplex lattices do not repeat along axes; use perlin, value or worley noise to tile");
  if (periodic && s.octaves > 1 && s.lacunarity != std::floor(s.lacunarity))
    throw ParamError(kLacunarity, "a periodic fractal needs a whole-number lacunarity, so every octave repeats too");
  if (s.evolve != 0 && (s.cellular != CellularBasis::kNone ||
                        (s.basis != noise::Basis::kPerlin && s.basis != noise::Basis::kSimplex)))
    throw ParamError(kEvolve, "only perlin and simplex noise evolve (in 4D)");
}

ParamGroup<noise::WorleyParams> worleyGroup() {
  using noise::WorleyMetric;
  using noise::WorleyOutput;
  std::vector<ParamSpec> p;
  p.push_back(floatParam(kJitter, 1.0, 0.0, 1.0,
                         "how far feature points stray from cell centres: 0 regular grid, 1 anywhere in the cell"));
  p.push_back(choiceParam(kMetric, "euclidean", enumNames(WorleyMetric::kMinkowski, noise::worleyMetricName),
                          "distance: round, diamond, box cells, or minkowski with exponent minkowski_p"));
  p.push_back(softRange(floatParam(kMinkowskiP, 3.0, noise::kMinMinkowskiP, noise::kMaxMinkowskiP,
                                   "exponent of the minkowski metric (1 manhattan, 2 euclidean, large chebyshev); "
                                   "scalar path, several times slower"),
                        1, 8));
  p.push_back(choiceParam(kDistance, "plain", {"plain", "squared"},
                          "plain distances, or squared (softer near features, sharper ridges)"));
  p.push_back(choiceParam(kOutput, "f1", enumNames(WorleyOutput::kCellValue, noise::worleyOutputName),
                          "k-th nearest distance, F2 - F1 (cell borders), bias + c1 F1 + .. + c4 F4, "
                          "or a random per cell in [0, 1) / [-1, 1)"));
  p.push_back(softRange(floatParam(kWeight[0], 1.0, -1e6, 1e6, "output = combination: weight of F1 (1 - F1: c1 = -1, bias = 1)"), -2, 2));
  p.push_back(softRange(floatParam(kWeight[1], 0.0, -1e6, 1e6, "output = combination: weight of F2"), -2, 2));
  p.push_back(softRange(floatParam(kWeight[2], 0.0, -1e6, 1e6, "output = combination: weight of F3"), -2, 2));
  p.push_back(softRange(floatParam(kWeight[3], 0.0, -1e6, 1e6, "output = combination: weight of F4"), -2, 2));
  p.push_back(softRange(floatParam(kBias, 0.0, -1e6, 1e6, "output = combination: added constant"), -2, 2));
  return {std::move(p), [](const ParamValues& v, const BuildContext&, noise::WorleyParams& w) {
            noise::parseWorleyMetric(v.get(kMetric), &w.metric);
            w.minkowskiP = v.get(kMinkowskiP);
            w.jitter = v.get(kJitter);
            w.squared = v.get(kDistance) == "squared";
            noise::parseWorleyOutput(v.get(kOutput), &w.output);
            for (int k = 0; k < 4; ++k) w.weights[k] = v.get(kWeight[k]);
            w.bias = v.get(kBias);
          }};
}

std::vector<ParamSpec> concatParams(std::initializer_list<std::vector<ParamSpec>> lists) {
  std::vector<ParamSpec> all;
  for (const auto& l : lists) all.insert(all.end(), l.begin(), l.end());
  return all;
}

}  // namespace vdbake::field
