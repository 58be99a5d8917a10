// A log-log scatter plot drawn into an RGB buffer and written as a PNG: axes, decade grid
// lines with their exponents (10^e written "e"), one coloured, numbered point per entry.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace vdbake {

class AtomicFile;

struct PlotPoint {
  double x = 0;  ///< must be > 0 to be drawn (log scale)
  double y = 0;  ///< must be > 0 to be drawn (log scale)
};

/// The colour point i gets, as "#rrggbb" (for a legend elsewhere, e.g. a CSV).
std::string plotColor(size_t i);

/// Renders the plot into width x height RGB8 (row-major, top row first). Point i is drawn in
/// plotColor(i) and labelled with the number i + 1. Points with x or y <= 0 are skipped.
std::vector<uint8_t> renderLogLogPlot(const std::vector<PlotPoint>& points, int width, int height);

/// renderLogLogPlot then writePng. Throws std::runtime_error on failure.
void writeLogLogPlot(const std::string& path, const std::vector<PlotPoint>& points, int width = 640, int height = 480);
/// The same into a staged file (part of an OutputSet); the caller commits.
void writeLogLogPlot(AtomicFile& out, const std::vector<PlotPoint>& points, int width = 640, int height = 480);

}  // namespace vdbake
