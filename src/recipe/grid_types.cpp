#include "recipe/grid_types.h"

namespace vdbake {
namespace {

const std::vector<std::string> kScalarKeys = {"field", "threshold", "mask"};
const std::vector<std::string> kColorKeys = {"field", "ramp", "interpolation", "mask", "threshold"};
const std::vector<std::string> kVectorKeys = {"fields", "mask"};

// Scalars are fog volumes (Blender and Houdini read density that way); velocities are world
// displacements per second, so they move with the transform (contravariant relative). A
// gradient is a covector (it transforms with the inverse transpose: covariant), as OpenVDB's
// own gradient tools tag theirs.
std::vector<GridType> makeGridTypes() {
  const std::string density = "density";
  return {
      {density, GridKind::kScalar, "float", "fog volume", "", kScalarKeys, "", {"Y"}, PreviewLook::kGrey,
       "the volume's density; Principled Volume reads it without setup"},
      {"color", GridKind::kColor, "vec3s", "", "", kColorKeys, density, {"R", "G", "B"}, PreviewLook::kRgb,
       "linear RGB through a ramp (or ramp = \"blackbody\") of one field"},
      {"temperature", GridKind::kScalar, "float", "fog volume", "", kScalarKeys, density, {"temperature"},
       PreviewLook::kGrey, "temperature (Principled Volume's blackbody input)"},
      {"flame", GridKind::kScalar, "float", "fog volume", "", kScalarKeys, density, {"flame"}, PreviewLook::kFire,
       "flame emission"},
      {"velocity", GridKind::kVector, "vec3s", "", "contravariant relative", kVectorKeys, density, {"R", "G", "B"},
       PreviewLook::kRgb, "world units per second from three fields (e.g. curl_noise); drives motion blur"},
      {"gradient", GridKind::kVector, "vec3s", "", "covariant", kVectorKeys, density, {"R", "G", "B"},
       PreviewLook::kRgb, "a vector of three fields (e.g. the components of noise_gradient)"},
  };
}

}  // namespace

const std::vector<GridType>& gridTypes() {
  static const std::vector<GridType> types = makeGridTypes();
  return types;
}

const GridType* findGridType(const std::string& name) {
  for (const GridType& t : gridTypes())
    if (t.name == name) return &t;
  return nullptr;
}

const std::vector<std::string>& gridNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const GridType& t : gridTypes()) n.push_back(t.name);
    return n;
  }();
  return names;
}

std::string gridNameList() {
  std::string s;
  for (const auto& n : gridNames()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

const std::string& primaryGridName() { return gridTypes().front().name; }

const char* gridKindName(GridKind kind) {
  switch (kind) {
    case GridKind::kScalar: return "scalar";
    case GridKind::kColor: return "color";
    default: return "vector";
  }
}

size_t gridValueBytes(GridKind kind) { return kind == GridKind::kScalar ? sizeof(float) : 3 * sizeof(float); }

}  // namespace vdbake
