// Adaptive sampling: samples per leaf where the field varies. Every leaf is first evaluated
// with one sample per voxel (the pilot) and at the voxel centres just outside its six faces (the
// halo); the pilot's discrete Laplacian, /24 per voxel, is the midpoint rule's error of a cell
// average (avg - f(centre) = h^2/24 Laplacian + O(h^4)), so its RMS over the leaf estimates the
// leaf's error at one sample, and k samples per axis divide it by k^2. The leaf takes the fewest
// of kAdaptiveLevels samples per axis whose estimate is within the tolerance and is then exactly
// the uniform bake of that sampling there (the same code, the same band limit), so a probe can
// score an adaptive setting from the uniform bakes' per-leaf errors.
// A pure function of the field at the leaf's pilot and halo positions: the same at any thread
// count, part split, machine.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "recipe/recipe.h"

namespace vdbake {

/// Samples per axis a leaf may take. Powers of two: their k^3 averages reproduce a float
/// constant exactly, so culling's tiles stay valid at every level.
constexpr int kAdaptiveLevels[] = {1, 2, 4};
constexpr int kAdaptiveMaxLevel = 4;
/// --sampling adaptive without @TOL.
constexpr double kDefaultAdaptiveTolerance = 1e-3;

/// The fewest samples per axis (of kAdaptiveLevels) whose estimated RMS, roughness / k^2, is <=
/// tolerance; the most when none is.
int adaptiveLevel(double roughness, double tolerance);

/// The halo: the 64 voxel centres beyond each of a leaf's six faces, face (axis a, side s) at
/// haloIndex(a, s, u, v), u and v the leaf coordinates along the other two axes in increasing
/// axis order. Why it is sampled: a leaf whose centres are all flat (a flame's edge whose centres
/// all read below the threshold) while the next leaf is not has a Laplacian of zero inside, yet
/// the edge reaches into its cell averages; flame 32^3: three such leaves of roughness 0 held a
/// third of the error of every adaptive setting, which no tolerance could lower.
constexpr int kHaloSize = 6 * 64;
inline int haloIndex(int axis, int side, int u, int v) { return ((axis * 2 + side) << 6) | (u << 3) | v; }

/// Blocks of one sample a leaf evaluates besides its level's k^3 samples: the halo's, and above one
/// sample the pilot's (at one sample the pilot is the leaf's values). What the cost model, the
/// probe's budget and BakeStats::samplesEvaluated count for a pilot.
constexpr int pilotBlocks(int level) { return level > 1 ? 2 : 1; }

/// The pilot's roughness of one leaf: the largest over `channels` (each 512 values, leaf order
/// x-major, z fastest; halos[c] its kHaloSize halo values) of the RMS of |discrete Laplacian| / 24,
/// the second differences at the leaf's faces taken across them with the halo.
double leafRoughness(const std::vector<const double*>& channels, const std::vector<const double*>& halos);

/// The quality of adaptive sampling at `tolerance` (float kernels, band limit or not).
Quality adaptiveQuality(double tolerance, bool bandLimit);

/// "adaptive@0.001", "adaptive-band@0.003": the --sampling name of an adaptive quality.
std::string adaptiveName(double tolerance, bool bandLimit);

/// Parses "adaptive[-band][@TOL]" into *quality; false when `name` is not of that form. Throws
/// std::invalid_argument (one line) for a TOL that is not a positive number.
bool parseAdaptiveName(const std::string& name, Quality* quality);

}  // namespace vdbake
