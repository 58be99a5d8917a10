// A validated recipe: the domain, the compiled field program, the grids and the previews.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "field/color_ramp.h"
#include "field/program.h"
#include "field/voxel_centre.h"
#include "noise/precision.h"
#include "recipe/grid_types.h"
#include "recipe/render_look.h"

namespace vdbake {

/// Bad input: one line, starting "file:line:col: " (or "--set key=value: ").
struct RecipeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// World-space box sampled at a voxel size. Voxel (i, j, k) spans
/// [min + (i, j, k) * voxelSize, min + (i+1, j+1, k+1) * voxelSize]; its value is taken at the
/// centre. `max` is rounded up so the box holds a whole number of voxels.
struct Domain {
  double min[3] = {0, 0, 0};
  double max[3] = {0, 0, 0};
  double voxelSize = 0;
  int64_t dims[3] = {0, 0, 0};
  /// The world position of voxel `i`'s centre along `axis` (field/voxel_centre.h).
  double voxelCentre(int axis, int64_t i) const { return field::voxelCentre(min[axis], i, voxelSize); }
  uint64_t voxelCount() const {
    return static_cast<uint64_t>(dims[0]) * static_cast<uint64_t>(dims[1]) * static_cast<uint64_t>(dims[2]);
  }
};

struct GridSpec {
  std::string name;  ///< one of gridTypes() (recipe/grid_types.h)
  GridKind kind = GridKind::kScalar;  ///< its type's
  int field = -1;    ///< program index of the field it samples (vector grids: the x component)
  int vector[3] = {-1, -1, -1};  ///< vector grids: the fields of the x, y, z components
  bool hasThreshold = false;
  double threshold = 0;   ///< voxels with value < threshold are inactive
  int mask = -1;          ///< index into Recipe::grids whose active voxels bound this grid's
  field::ColorRamp ramp;  ///< color grids
};

struct PreviewSpec {
  int axis = 2;
  double at = 0;  ///< world coordinate along `axis`
};

/// Frames of an animated recipe; the time a field sees at frame f is t = f / fps seconds, so a
/// frame's voxels do not depend on which other frames are baked with it.
struct Animation {
  bool enabled = false;
  int64_t first = 0;
  int64_t last = 0;
  double fps = 24;
  /// Seamless loop: frame last + 1 equals frame first. Each field is cross-faded with itself one
  /// period earlier, f(t) (1 - s) + f(t - T) s with s = (t - t_first) / T and T the loop length.
  bool loop = false;
  double timeOf(int64_t frame) const { return static_cast<double>(frame) / fps; }
  double period() const { return static_cast<double>(last - first + 1) / fps; }
};

/// The speed/accuracy levers of a bake, usually through a preset.
struct Quality {
  std::string preset = "preview";
  int supersample = 1;       ///< k: each voxel the average of k^3 stratified samples of its cell
  bool bandLimit = false;    ///< fractals drop the octaves the sample spacing cannot resolve
  double bandScale = 1.0;    ///< band limit at this many sample spacings (draft: 2, one octave less)
  /// Noise kernels: float SIMD, or the double reference kernels (reference preset; ~10x slower).
  noise::Precision precision = noise::Precision::kFloat;
  /// > 0: adaptive sampling (bake/adaptive.h): each leaf takes 1, 2 or 4 samples per axis, as a
  /// one-sample pilot of the leaf says it needs for this RMS tolerance; supersample is then the
  /// most (4), what culling's reach and the static cost model assume. 0: every voxel k^3.
  double adaptiveTolerance = 0;
};

/// Presets, fastest first: draft (band limited at twice the voxel spacing), preview (one point
/// sample per voxel, every octave: the default), final (band limited, 2^3 samples per voxel),
/// reference (every octave, 4^3 samples, double kernels). Returns false for an unknown name.
bool qualityPreset(const std::string& name, Quality* quality);
const std::vector<std::string>& qualityPresetNames();
/// Sets the kernel precision by name ("float", "double"), which makes the sampling a "custom"
/// preset, as every lever set beside a preset does. Returns false for an unknown name.
bool setQualityPrecision(const std::string& name, Quality* quality);
/// A preset and a precision given on top of `*quality` (a command line's --quality and
/// --precision, a farm's spec; empty: not given): the preset replaces the sampling, then the
/// precision joins it. Returns false, with `*quality` untouched, for an unknown name.
bool overrideQuality(const std::string& preset, const std::string& precision, Quality* quality);

struct Recipe {
  std::string name;  ///< output stem
  std::string path;
  std::string text;
  std::vector<std::string> overrides;  ///< the --set arguments applied, in order
  std::string hash;                    ///< of text, overrides and the contents of files fields read (hex FNV-1a 64)
  std::string domainLocation;          ///< file:line:col of [domain], for size errors
  uint32_t seed = 0;
  Domain domain;
  std::shared_ptr<const field::Program> program;
  std::vector<GridSpec> grids;
  std::vector<PreviewSpec> previews;
  bool half = false;  ///< [output] half
  /// [output] meters_per_unit and up_axis: what a world unit is and which axis is up, for the
  /// USD layer (`bake --usd`); the defaults are Blender's (metres, Z up).
  double metersPerUnit = 1;
  std::string upAxis = "Z";
  Animation animation;
  Quality quality;
  /// [quality] target_error: RMSE the density grid may have (bake/target_error.h chooses the
  /// sampling); 0 when not set. targetErrorLocation is its file:line:col.
  double targetError = 0;
  std::string targetErrorLocation;
  /// file:line:col of the first [quality] key that sets sampling by hand (preset, supersample,
  /// band_limit, precision); empty when the recipe leaves them alone. --target-error refuses both.
  std::string samplingLocation;
  /// [render]: how the bake reads as a volume (recipe/render_look.h), defaults filled in.
  RenderLook render;
};

/// Parses and validates a recipe. Throws RecipeError on any problem.
Recipe parseRecipe(const std::string& text, const std::string& path,
                   const std::vector<std::string>& overrides);
/// The same with relative asset paths (meshes, level sets) resolved against `baseDir` instead of
/// the directory of `path` (a recipe from stdin: `path` is only its name in messages).
Recipe parseRecipe(const std::string& text, const std::string& path, const std::vector<std::string>& overrides,
                   const std::string& baseDir);
/// Reads `path` then parses it. A missing or unreadable file is a RecipeError too.
Recipe loadRecipe(const std::string& path, const std::vector<std::string>& overrides);

/// The output stem a recipe's text gives, as parseRecipe names it (`name`, else the stem of
/// `path`), without building the recipe: `info` reads it from a bake's stored recipe, whose
/// assets may be gone. A text or override that does not parse gives the path's stem.
std::string recipeNameOf(const std::string& text, const std::string& path, const std::vector<std::string>& overrides);

/// Where a command's recipe comes from: a file, or "-" for standard input, named `stdinName`
/// in messages (NAME:line:col) with relative asset paths resolved against `stdinBaseDir`.
struct RecipeInput {
  std::string path;
  std::string stdinName = "stdin.toml";
  std::string stdinBaseDir = ".";
  bool isStdin() const { return path == "-"; }
};
/// Reads the recipe text of `input` (the whole of stdin for "-"). Throws RecipeError.
std::string readRecipeText(const RecipeInput& input);
/// Loads and parses the recipe of `input`.
Recipe loadRecipe(const RecipeInput& input, const std::vector<std::string>& overrides);

}  // namespace vdbake
