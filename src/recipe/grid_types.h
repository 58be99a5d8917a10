// What each output grid means, declared once beside the node registry: its value type, OpenVDB
// grid class and vector type, the keys its [grids.NAME] table takes, whose active voxels it
// shares by default, and its preview channels. The recipe parser, the baker, the memory
// estimates, the slices, tradeoff's plot, --target-error, `vdbake list` and docs/recipes.md all
// read this table; none decides by a grid's name.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace vdbake {

/// The value a grid holds: float (scalar), or vec3s (a linear RGB color or a vector).
enum class GridKind { kScalar, kColor, kVector };

/// How a preview slice (the PNG) shows a grid: grey normalised to its peak, RGB, or a fire
/// palette (emission: black-red-yellow-white).
enum class PreviewLook { kGrey, kRgb, kFire };

struct GridType {
  std::string name;
  GridKind kind = GridKind::kScalar;
  std::string valueType;   ///< OpenVDB's name of the value type: "float", "vec3s"
  std::string gridClass;   ///< OpenVDB's grid class ("fog volume"); "" leaves it unset (unknown)
  std::string vectorType;  ///< OpenVDB's vector type of a vec3s grid; "" leaves it unset (invariant)
  std::vector<std::string> keys;  ///< what its [grids.NAME] table accepts
  /// Without a threshold or mask of its own, its active voxels are this grid's, when the recipe
  /// has it; "" for none.
  std::string defaultMask;
  std::vector<std::string> previewChannels;  ///< the EXR channels of its slice
  PreviewLook look = PreviewLook::kGrey;
  std::string doc;
};

/// Every grid a recipe may bake, in the order of the documentation.
const std::vector<GridType>& gridTypes();

/// The type of grid `name`; nullptr for a name the table lacks (a .vdb written elsewhere).
const GridType* findGridType(const std::string& name);

/// The names of gridTypes(), in order; and as a message lists them ("density, color, ...").
const std::vector<std::string>& gridNames();
std::string gridNameList();

/// The grid the others follow (their default mask) and that a bare --target-error and
/// tradeoff's plot measure: density.
const std::string& primaryGridName();

/// "scalar", "color" or "vector".
const char* gridKindName(GridKind kind);

/// Bytes of one voxel's value in memory (float or vec3s).
size_t gridValueBytes(GridKind kind);

}  // namespace vdbake
