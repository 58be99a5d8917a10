#include "scene/sdf_mask_params.h"

namespace vdbake::scene {

std::vector<field::ParamSpec> sdfMaskParamSpecs() {
  return {field::floatParam("falloff", 0.05, 0.0, 1e15, "width (world) of the soft edge outside the surface (0: hard)"),
          field::floatParam("offset", 0.0, -1e15, 1e15, "moves the surface outward by this distance (negative: inward)"),
          field::boolParam("invert", false, "1 outside, 0 inside")};
}

SdfMaskParams sdfMaskParams(const field::ParamValues& v) {
  SdfMaskParams p;
  p.falloff = v.number("falloff");
  p.offset = v.number("offset");
  p.invert = v.boolean("invert");
  return p;
}

}  // namespace vdbake::scene
