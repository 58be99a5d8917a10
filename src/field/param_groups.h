// Parameter groups: a few parameters declared once together with the code that applies them.
// Kinds combine groups (FastNoise2's inherited variables, Cycles' sockets): every kind built on
// fractal.h takes the lattice, octave and Musgrave groups it needs, the Worley kinds the Worley
// group, and a group's parameters are read nowhere but in its own apply().
#pragma once

#include <functional>
#include <initializer_list>
#include <string>
#include <vector>

#include "field/fractal.h"
#include "field/params.h"
#include "field/registry.h"
#include "noise/worley.h"

namespace vdbake::field {

/// Parameters and what applies them to a `Target` (a FractalSpec, a WorleyParams).
template <typename Target>
struct ParamGroup {
  std::vector<ParamSpec> params;
  std::function<void(const ParamValues&, const BuildContext&, Target&)> apply;
};

/// Several groups used as one: the parameters of all, in order; read() applies each in order.
template <typename Target>
class ParamGroups {
 public:
  ParamGroups(std::initializer_list<ParamGroup<Target>> groups) : mGroups(groups) {}
  ParamGroups& add(ParamGroup<Target> group) {
    mGroups.push_back(std::move(group));
    return *this;
  }
  std::vector<ParamSpec> params() const {
    std::vector<ParamSpec> all;
    for (const auto& g : mGroups) all.insert(all.end(), g.params.begin(), g.params.end());
    return all;
  }
  /// Applies every group to `target` (which carries the kind's fixed settings).
  void apply(const ParamValues& v, const BuildContext& ctx, Target& target) const {
    for (const auto& g : mGroups) g.apply(v, ctx, target);
  }

 private:
  std::vector<ParamGroup<Target>> mGroups;
};

using SpecGroup = ParamGroup<FractalSpec>;
using SpecGroups = ParamGroups<FractalSpec>;

/// `basis`: the noise summed per octave, out of `choices` (the names parseFractalBasis knows).
SpecGroup basisGroup(std::vector<std::string> choices = fractalBasisNames(),
                     std::string doc = "noise summed per octave");
/// `basis_mode`: each octave's basis as n, |n| or 1 - |n|.
SpecGroup shapeGroup();
/// Where the lattice sits: frequency, shift, seed (the Worley kinds take only these).
SpecGroup placementGroup(double defaultFrequency);
/// The placement and how the lattice moves and repeats: frequency, shift, velocity, evolve,
/// period, seed (every lattice-noise kind).
SpecGroup latticeGroup(double defaultFrequency);
/// octaves (fractional: the last faded in) and lacunarity.
SpecGroup octavesGroup(double defaultOctaves, double minOctaves);
/// fBm's amplitude ratio `gain` in [0, 2].
SpecGroup fbmGainGroup();
/// Musgrave's H and offset (the multifractals).
SpecGroup musgraveGroup(double defaultH, double defaultOffset);
/// Musgrave's weight gain of hybrid and ridged multifractals, in [0, 10].
SpecGroup musgraveGainGroup(double defaultGain);
/// fBm's optional H: when set, octave weights lacunarity^(-H i) instead of gain^i.
SpecGroup fbmHGroup();

/// basis, lattice, octaves and fBm gain: the plain sum marble, wood and the vector kinds take.
SpecGroups sumGroups(double defaultFrequency, double defaultOctaves);

/// Checks what only the whole spec can tell (periods against the basis and lacunarity, evolve
/// against the basis); throws ParamError at the parameter to change.
void validateSpec(const FractalSpec& spec);

/// `base` (a kind's fixed settings) with every group applied, then validated.
FractalSpec readSpec(const SpecGroups& groups, const ParamValues& v, const BuildContext& ctx, FractalSpec base = {});

/// The Worley layer: jitter, metric, minkowski_p, distance, output, c1..c4, bias.
ParamGroup<noise::WorleyParams> worleyGroup();

/// Parameters of several groups and more of a kind's own, in that order.
std::vector<ParamSpec> concatParams(std::initializer_list<std::vector<ParamSpec>> lists);

}  // namespace vdbake::field
