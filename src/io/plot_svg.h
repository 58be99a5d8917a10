// A log-log scatter plot written as SVG text: axis titles, decade ticks (1e-4, 0.01, 1, 100,
// 1e4), one coloured, numbered marker per point, a legend naming each point, and the Pareto
// front (the points no other point beats on both axes) drawn through them. Browsers and the docs
// show the SVG; rsvg-convert makes a PNG of it.
#pragma once

#include <string>
#include <vector>

namespace vdbake {

class AtomicFile;

struct PlotPoint {
  double x = 0;       ///< must be > 0 to be drawn (log scale)
  double y = 0;       ///< must be > 0 to be drawn (log scale)
  std::string label;  ///< the legend's name for it
};

struct PlotText {
  std::string title;
  std::string xTitle;  ///< with its unit, e.g. "time per voxel (ns)"
  std::string yTitle;
};

/// The colour point i gets, as "#rrggbb" (the CSV names it too).
std::string plotColor(size_t i);

/// Indices of the drawable points on the Pareto front of minimising both x and y (none is both
/// faster and more accurate than another of them), by increasing x.
std::vector<size_t> paretoFront(const std::vector<PlotPoint>& points);

/// The SVG document. Point i is drawn in plotColor(i) and numbered i + 1 beside its marker
/// where the number fits without covering another; the legend lists every point. Points with
/// x or y <= 0 (or not finite) are listed as not drawn.
std::string renderLogLogSvg(const std::vector<PlotPoint>& points, const PlotText& text, int width = 760,
                            int height = 480);

/// renderLogLogSvg into a staged file (part of an OutputSet) through its checked writer; the
/// caller commits. Throws std::runtime_error naming the file on failure.
void writeLogLogSvg(AtomicFile& out, const std::vector<PlotPoint>& points, const PlotText& text);

}  // namespace vdbake
