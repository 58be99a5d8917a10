// The parameters every signed-distance mask kind shares (`level_set`, `mesh`): declared apart
// from the mask itself so the kinds' declarations need no OpenVDB (the executable lists them;
// the mask is built in the OpenVDB module, see scene_kinds.h).
#pragma once

#include <vector>

#include "field/param_builders.h"

namespace vdbake::scene {

struct SdfMaskParams {
  double falloff = 0.05;  ///< world units outside the surface over which the mask fades to 0
  double offset = 0;      ///< world units the surface moves outward (negative: inward)
  bool invert = false;    ///< 1 outside, 0 inside
};

/// The parameters every SDF mask kind shares (falloff, offset, invert), for the registry.
std::vector<field::ParamSpec> sdfMaskParamSpecs();
SdfMaskParams sdfMaskParams(const field::ParamValues& v);

}  // namespace vdbake::scene
