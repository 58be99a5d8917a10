#include "io/plot_svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <stdexcept>

#include "io/atomic_file.h"
#include "io/checked_streambuf.h"

namespace vdbake {
namespace {

/// ColorBrewer's Set1 and a few more: distinct on white, and for most colour-blind readers
/// the numbers and the legend tell the points apart anyway.
constexpr const char* kPalette[] = {"#e41a1c", "#377eb8", "#4daf4a", "#984ea3", "#ff7f00",
                                    "#a65628", "#f781bf", "#17becf", "#bcbd22", "#505050"};
constexpr size_t kPaletteSize = sizeof(kPalette) / sizeof(kPalette[0]);

constexpr double kFontSize = 13;   ///< px, labels and legend
constexpr double kCharWidth = 7.2; ///< px, a generous average glyph width at kFontSize (sans-serif)
constexpr double kMarkerRadius = 5;

bool drawable(const PlotPoint& p) { return p.x > 0 && p.y > 0 && std::isfinite(p.x) && std::isfinite(p.y); }

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

/// 10^e as people read it on an axis: 0.001 .. 1000 written out, else 1e-4, 1e4.
std::string decadeLabel(int e) {
  if (e >= 0 && e <= 3) return std::to_string(static_cast<int>(std::lround(std::pow(10.0, e))));
  if (e < 0 && e >= -3) return "0." + std::string(static_cast<size_t>(-e - 1), '0') + "1";
  return "1e" + std::to_string(e);
}

std::string line(double x1, double y1, double x2, double y2, const char* stroke) {
  return "<line x1=\"" + num(x1) + "\" y1=\"" + num(y1) + "\" x2=\"" + num(x2) + "\" y2=\"" + num(y2) + "\" stroke=\"" +
         stroke + "\"/>\n";
}

struct Rect {
  double x0, y0, x1, y1;
  bool overlaps(const Rect& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};

double textWidth(const std::string& s) { return kCharWidth * static_cast<double>(s.size()); }

}  // namespace

std::string plotColor(size_t i) { return kPalette[i % kPaletteSize]; }

std::vector<size_t> paretoFront(const std::vector<PlotPoint>& points) {
  std::vector<size_t> order;
  for (size_t i = 0; i < points.size(); ++i)
    if (drawable(points[i])) order.push_back(i);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return points[a].x != points[b].x ? points[a].x < points[b].x : points[a].y < points[b].y;
  });
  std::vector<size_t> front;
  double best = INFINITY;
  for (size_t i : order)
    if (points[i].y < best) {  // beats every faster point on error
      front.push_back(i);
      best = points[i].y;
    }
  return front;
}

std::string renderLogLogSvg(const std::vector<PlotPoint>& points, const PlotText& text, int width, int height) {
  double lx0 = INFINITY, lx1 = -INFINITY, ly0 = INFINITY, ly1 = -INFINITY;
  for (const auto& p : points) {
    if (!drawable(p)) continue;
    lx0 = std::min(lx0, std::log10(p.x));
    lx1 = std::max(lx1, std::log10(p.x));
    ly0 = std::min(ly0, std::log10(p.y));
    ly1 = std::max(ly1, std::log10(p.y));
  }
  if (!(lx0 <= lx1)) lx0 = 0, lx1 = 1, ly0 = 0, ly1 = 1;
  // Whole decades around the data, at least one wide.
  lx0 = std::floor(lx0), lx1 = std::max(std::ceil(lx1), lx0 + 1);
  ly0 = std::floor(ly0), ly1 = std::max(std::ceil(ly1), ly0 + 1);

  // The legend column on the right is as wide as its longest entry.
  double legendWidth = textWidth("Pareto front") + 34;
  for (size_t i = 0; i < points.size(); ++i)
    legendWidth = std::max(legendWidth, textWidth(std::to_string(i + 1) + "  " + points[i].label +
                                                  (drawable(points[i]) ? "" : " (not drawn)")) + 34);
  const double left = 78, top = 42, bottom = height - 58;
  const double right = width - legendWidth - 24;
  auto px = [&](double lx) { return left + (lx - lx0) / (lx1 - lx0) * (right - left); };
  auto py = [&](double ly) { return bottom - (ly - ly0) / (ly1 - ly0) * (bottom - top); };

  std::string svg;
  svg += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(width) + "\" height=\"" +
         std::to_string(height) + "\" viewBox=\"0 0 " + std::to_string(width) + " " + std::to_string(height) +
         "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\" font-size=\"" + num(kFontSize) + "\">\n";
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg += "<text x=\"" + num((left + right) / 2) + "\" y=\"24\" text-anchor=\"middle\" font-size=\"15\" font-weight=\"bold\">" +
         escape(text.title) + "</text>\n";

  // Grid: decades solid, 2..9 within them faint; decade labels on both axes.
  svg += "<g stroke-width=\"1\">\n";
  for (int e = static_cast<int>(lx0); e <= static_cast<int>(lx1); ++e) {
    for (int m = 2; m < 10 && e < static_cast<int>(lx1); ++m) svg += line(px(e + std::log10(m)), top, px(e + std::log10(m)), bottom, "#f0f0f0");
    const double x = px(e);
    svg += line(x, top, x, bottom, "#d0d0d0");
    svg += "<text x=\"" + num(x) + "\" y=\"" + num(bottom + 18) + "\" text-anchor=\"middle\" stroke=\"none\">" + decadeLabel(e) + "</text>\n";
  }
  for (int e = static_cast<int>(ly0); e <= static_cast<int>(ly1); ++e) {
    for (int m = 2; m < 10 && e < static_cast<int>(ly1); ++m) svg += line(left, py(e + std::log10(m)), right, py(e + std::log10(m)), "#f0f0f0");
    const double y = py(e);
    svg += line(left, y, right, y, "#d0d0d0");
    svg += "<text x=\"" + num(left - 8) + "\" y=\"" + num(y + 4.5) + "\" text-anchor=\"end\" stroke=\"none\">" + decadeLabel(e) + "</text>\n";
  }
  svg += "</g>\n";
  svg += "<rect x=\"" + num(left) + "\" y=\"" + num(top) + "\" width=\"" + num(right - left) + "\" height=\"" + num(bottom - top) +
         "\" fill=\"none\" stroke=\"black\"/>\n";
  svg += "<text x=\"" + num((left + right) / 2) + "\" y=\"" + num(height - 16.0) + "\" text-anchor=\"middle\">" +
         escape(text.xTitle) + "</text>\n";
  svg += "<text transform=\"translate(20 " + num((top + bottom) / 2) + ") rotate(-90)\" text-anchor=\"middle\">" +
         escape(text.yTitle) + "</text>\n";

  // The Pareto front, under the markers.
  const std::vector<size_t> front = paretoFront(points);
  if (front.size() > 1) {
    std::string path;
    for (size_t i : front) path += (path.empty() ? "M" : " L") + num(px(std::log10(points[i].x))) + " " + num(py(std::log10(points[i].y)));
    svg += "<path d=\"" + path + "\" fill=\"none\" stroke=\"#555\" stroke-width=\"1.5\" stroke-dasharray=\"6 4\"/>\n";
  }

  // Markers, then numbers placed where they cover neither a marker nor another number.
  std::vector<Rect> taken;
  for (const auto& p : points)
    if (drawable(p)) {
      const double x = px(std::log10(p.x)), y = py(std::log10(p.y));
      taken.push_back({x - kMarkerRadius - 1, y - kMarkerRadius - 1, x + kMarkerRadius + 1, y + kMarkerRadius + 1});
    }
  for (size_t i = 0; i < points.size(); ++i) {
    if (!drawable(points[i])) continue;
    const double x = px(std::log10(points[i].x)), y = py(std::log10(points[i].y));
    svg += "<circle cx=\"" + num(x) + "\" cy=\"" + num(y) + "\" r=\"" + num(kMarkerRadius) + "\" fill=\"" + plotColor(i) +
           "\" stroke=\"black\" stroke-width=\"1\"/>\n";
  }
  for (size_t i = 0; i < points.size(); ++i) {
    if (!drawable(points[i])) continue;
    const double x = px(std::log10(points[i].x)), y = py(std::log10(points[i].y));
    const std::string label = std::to_string(i + 1);
    const double w = textWidth(label), h = kFontSize;
    // Candidate places around the marker, nearest first, then farther out.
    bool placed = false;
    for (double reach : {8.0, 16.0, 26.0}) {
      const double cands[8][2] = {{reach, -h / 2}, {-reach - w, -h / 2}, {-w / 2, -reach - h}, {-w / 2, reach},
                                  {reach, -reach - h}, {-reach - w, -reach - h}, {reach, reach}, {-reach - w, reach}};
      for (const auto& c : cands) {
        const Rect r{x + c[0], y + c[1], x + c[0] + w, y + c[1] + h};
        if (r.x0 < left || r.x1 > right || r.y0 < top || r.y1 > bottom) continue;
        if (std::any_of(taken.begin(), taken.end(), [&](const Rect& t) { return t.overlaps(r); })) continue;
        taken.push_back(r);
        svg += "<text x=\"" + num(r.x0) + "\" y=\"" + num(r.y1 - 2.5) + "\" fill=\"" + plotColor(i) +
               "\" font-weight=\"bold\">" + label + "</text>\n";
        placed = true;
        break;
      }
      if (placed) break;
    }
    // No room: the colour and the legend still name the point.
  }

  // Legend: number, colour and setting name of every point, and the front's line.
  const double lx = right + 24;
  double ly = top + 4;
  for (size_t i = 0; i < points.size(); ++i, ly += 20) {
    svg += "<circle cx=\"" + num(lx + 6) + "\" cy=\"" + num(ly + 6) + "\" r=\"" + num(kMarkerRadius) + "\" fill=\"" +
           (drawable(points[i]) ? plotColor(i) : std::string("none")) + "\" stroke=\"black\"/>\n";
    svg += "<text x=\"" + num(lx + 18) + "\" y=\"" + num(ly + 10.5) + "\">" + std::to_string(i + 1) + "  " +
           escape(points[i].label) + (drawable(points[i]) ? "" : " (not drawn)") + "</text>\n";
  }
  if (front.size() > 1) {
    svg += "<line x1=\"" + num(lx) + "\" y1=\"" + num(ly + 6) + "\" x2=\"" + num(lx + 14) + "\" y2=\"" + num(ly + 6) +
           "\" stroke=\"#555\" stroke-width=\"1.5\" stroke-dasharray=\"4 2\"/>\n";
    svg += "<text x=\"" + num(lx + 18) + "\" y=\"" + num(ly + 10.5) + "\">Pareto front</text>\n";
  }
  svg += "</svg>\n";
  return svg;
}

void writeLogLogSvg(AtomicFile& out, const std::vector<PlotPoint>& points, const PlotText& text) {
  CheckedStreamBuf buf(out.open());
  std::ostream svg(&buf);
  svg << renderLogLogSvg(points, text);
  svg.flush();
  if (!svg) out.fail("write failed");
}

}  // namespace vdbake
