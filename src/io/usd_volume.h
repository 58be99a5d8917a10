// What a .usda layer says about a bake (io/usda_writer.h), from the .vdb files themselves (their
// grid metadata only: names, types, active bounding boxes; no voxel data is read) or, for a farm
// that writes the layer before anything is baked, from the recipe alone.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "io/usda_writer.h"
#include "recipe/recipe.h"

namespace vdbake {

/// The .vdb files do not make one volume (a frame without a grid the others have): bad input.
struct UsdInputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The layer's settings that do not come from the files: name, frame timing, loop, units.
struct UsdLayerSettings {
  std::string name;
  bool animated = false;
  double fps = 24;
  bool loop = false;
  double metersPerUnit = 1;
  std::string upAxis = "Z";
  std::string recipePath;
};

/// A recipe's: its name, [animation] and [output] meters_per_unit / up_axis.
UsdLayerSettings usdSettingsOf(const Recipe& recipe);

/// The settings a bake's .vdb metadata gives (the stored recipe, parsed as far as it goes: a
/// recipe whose assets are gone still names its units); `fallbackName` (the file stem) and the
/// defaults for a .vdb vdbake did not write.
UsdLayerSettings usdSettingsOfVdb(const std::string& vdbPath, const std::string& fallbackName);

/// The layer of `frames` (each frame's .vdb, in frame order): fields are the first file's grids,
/// which every other frame must have too (UsdInputError otherwise); the extent is the world box
/// of the active voxels of every grid and frame. Throws VdbFileError for an unreadable file.
UsdVolumeLayer usdLayerFromFiles(const UsdLayerSettings& settings, const std::vector<UsdVolumeFrame>& frames);

/// The layer of a bake not made yet (a farm's job set): the recipe's grids, and the domain as
/// the extent (it holds every active voxel).
UsdVolumeLayer usdLayerFromRecipe(const Recipe& recipe, const std::vector<UsdVolumeFrame>& frames);

/// Where a bake's layer goes: OUT/NAME.usda (NAME.region.usda beside a region bake's files).
std::string usdLayerPath(const Recipe& recipe, const std::string& outDir, const std::string& stemSuffix = "");

/// The layer of a bake's `frames` in `outDir`, from its .vdb files (usdLayerFromFiles).
UsdVolumeLayer usdLayerOfBake(const Recipe& recipe, const std::string& outDir, const std::vector<int64_t>& frames,
                              const std::string& stemSuffix = "");

/// Writes `layer` to `path` atomically (the checked write layer). Throws std::runtime_error
/// naming the path, UsdPathError for a file path USD cannot carry.
void writeUsdLayer(const std::string& path, const UsdVolumeLayer& layer);

}  // namespace vdbake
