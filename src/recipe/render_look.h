#pragma once
// How a recipe reads as a volume in a renderer: the [render] table. The Blender add-on builds
// its Principled Volume material from it (blender/vdbake/importer.py), so the first render
// shows the look the slices show. Every value has a default by look, and the look has a
// default by what the recipe bakes (defaultLookName).
//
//   [render]
//   look = "solid"      # solid (carved, dense stone or wood), gas (clouds, smoke), fire
//   density = 300.0     # the density grid x this, per world unit (Principled Volume Density)
//   albedo = 0.8        # gray scattering colour where the recipe has no color grid
//   anisotropy = 0.0    # forward (> 0) or backward (< 0) scattering, -1..1
//   emission = 20.0     # Blackbody Intensity = flame (or temperature) grid x this
//   kelvin = 2500.0     # colour temperature of a temperature grid value of 1.0
#include <string>
#include <vector>

namespace vdbake {

struct GridSpec;

struct RenderLook {
  std::string look = "solid";
  double density = 300.0;
  double albedo = 0.8;
  double anisotropy = 0.0;
  double emission = 0.0;
  double kelvin = 2500.0;
};

/// solid, gas, fire.
const std::vector<std::string>& renderLookNames();
/// The defaults of `look` (one of renderLookNames()). Measured in Blender's Cycles with a plain
/// light (tests/blender_looks.py; docs/blender.md shows the renders):
///   solid: density 300 reads as carved stone; 10 (the add-on's old constant) as dark smoke.
///   gas:   density 10, albedo 0.9: a soft, light cloud.
///   fire:  density 1 (more smoke dulls the glow), sooty albedo 0.3, emission 20 at 2500 K
///          (Cycles' blackbody at flame temperatures is about 0.7 per metre: it needs the gain).
RenderLook renderLookDefaults(const std::string& look);
/// The look a recipe gets without `look =`: fire when it bakes flame or temperature; solid
/// when it bakes a color grid or masks a grid (a coloured texture or a carved shape: marble,
/// wood, the bust); otherwise gas (clouds, smoke).
std::string defaultLookName(const std::vector<GridSpec>& grids, bool anyMask);

}  // namespace vdbake
