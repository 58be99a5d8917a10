// .usda layers, written as text by our own code (no USD library): one `Volume` prim whose
// `OpenVDBAsset` fields name the grids of a bake's .vdb files, so a USD stage (Houdini Solaris,
// Omniverse, Blender's USD import, Karma) takes the bake as it is. A frame sequence time-samples
// each field's filePath (USD time = frame number); file paths are relative to the layer.
// No OpenVDB here: io/usd_volume.h reads the .vdb files into a UsdVolumeLayer.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace vdbake {

class AtomicFile;

struct UsdVolumeField {
  std::string gridName;   ///< the grid's name in the .vdb (fieldName)
  std::string dataType;   ///< fieldDataType: "float", "float3", "double", ...
  std::string roleHint;   ///< vectorDataRoleHint of a vector field ("Color", "Vector"); "" for scalars
};

struct UsdVolumeFrame {
  int64_t frame = 0;
  std::string vdbPath;  ///< as the caller names it; written relative to the layer's directory
};

struct UsdVolumeLayer {
  std::string name;  ///< the recipe's (the Volume prim's name, made a USD identifier)
  std::vector<UsdVolumeField> fields;
  bool animated = false;               ///< a frame sequence: time samples, one per frame
  std::vector<UsdVolumeFrame> frames;  ///< one without animation (its frame is unused)
  double fps = 24;
  bool loop = false;          ///< a seamless loop: frame last + 1 equals frame first
  bool hasExtent = false;     ///< false when no grid has an active voxel
  double extentMin[3] = {0, 0, 0};
  double extentMax[3] = {0, 0, 0};
  double metersPerUnit = 1;
  std::string upAxis = "Z";   ///< "Y" or "Z"
  std::string recipePath;     ///< for the layer's metadata; may be empty
};

/// A path a USD asset path cannot carry (it holds "@@@" or a control character): bad input.
struct UsdPathError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// `name` as a USD prim name: letters, digits and _, not starting with a digit.
std::string usdIdentifier(const std::string& name);

/// The layer's text, with paths relative to `layerPath`'s directory. Throws UsdPathError.
std::string usdaText(const UsdVolumeLayer& layer, const std::string& layerPath);

/// Writes usdaText(layer, out.target()) into `out` (opened here; the caller commits).
void writeUsda(AtomicFile& out, const UsdVolumeLayer& layer);

}  // namespace vdbake
