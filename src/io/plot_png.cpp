#include "io/plot_png.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "io/image_writers.h"

namespace vdbake {
namespace {

constexpr uint8_t kPalette[][3] = {{228, 26, 28},  {55, 126, 184}, {77, 175, 74},  {152, 78, 163},
                                   {255, 127, 0},  {166, 86, 40},  {247, 129, 191}, {23, 190, 207},
                                   {188, 189, 34}, {80, 80, 80}};
constexpr size_t kPaletteSize = sizeof(kPalette) / sizeof(kPalette[0]);

/// 3x5 glyphs, one row per 3 bits (MSB left): 0-9, '-', 'e'.
uint16_t glyph(char c) {
  static const uint16_t digits[10] = {0x7B6F, 0x2C97, 0x73E7, 0x73CF, 0x5BC9, 0x79CF, 0x79EF, 0x7249, 0x7BEF, 0x7BCF};
  if (c >= '0' && c <= '9') return digits[c - '0'];
  if (c == '-') return 0x01C0;
  if (c == 'e') return 0x2BE3;  // .#. #.# ### #.. .##
  return 0;
}

struct Canvas {
  int w, h;
  std::vector<uint8_t> px;
  Canvas(int w_, int h_) : w(w_), h(h_), px(static_cast<size_t>(w_) * static_cast<size_t>(h_) * 3, 255) {}
  void set(int x, int y, const uint8_t* c) {
    if (x < 0 || y < 0 || x >= w || y >= h) return;
    uint8_t* p = &px[(static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x)) * 3];
    p[0] = c[0];
    p[1] = c[1];
    p[2] = c[2];
  }
  void hline(int x0, int x1, int y, const uint8_t* c) {
    for (int x = x0; x <= x1; ++x) set(x, y, c);
  }
  void vline(int x, int y0, int y1, const uint8_t* c) {
    for (int y = y0; y <= y1; ++y) set(x, y, c);
  }
  void disc(int cx, int cy, int r, const uint8_t* c) {
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx)
        if (dx * dx + dy * dy <= r * r) set(cx + dx, cy + dy, c);
  }
  /// Text at scale s, top-left at (x, y).
  void text(int x, int y, const std::string& s, int scale, const uint8_t* c) {
    for (char ch : s) {
      const uint16_t g = glyph(ch);
      for (int row = 0; row < 5; ++row)
        for (int col = 0; col < 3; ++col)
          if (g & (1u << (14 - (row * 3 + col))))
            for (int sy = 0; sy < scale; ++sy)
              for (int sx = 0; sx < scale; ++sx) set(x + col * scale + sx, y + row * scale + sy, c);
      x += 4 * scale;
    }
  }
};

int textWidth(const std::string& s, int scale) { return static_cast<int>(s.size()) * 4 * scale - scale; }

}  // namespace

std::string plotColor(size_t i) {
  const uint8_t* c = kPalette[i % kPaletteSize];
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
  return buf;
}

std::vector<uint8_t> renderLogLogPlot(const std::vector<PlotPoint>& points, int width, int height) {
  Canvas cv(width, height);
  double lx0 = 1e300, lx1 = -1e300, ly0 = 1e300, ly1 = -1e300;
  for (const auto& p : points) {
    if (!(p.x > 0) || !(p.y > 0) || !std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    lx0 = std::min(lx0, std::log10(p.x));
    lx1 = std::max(lx1, std::log10(p.x));
    ly0 = std::min(ly0, std::log10(p.y));
    ly1 = std::max(ly1, std::log10(p.y));
  }
  if (lx0 > lx1) lx0 = 0, lx1 = 1, ly0 = 0, ly1 = 1;
  // Whole decades around the data, at least one wide.
  lx0 = std::floor(lx0), lx1 = std::max(std::ceil(lx1), lx0 + 1);
  ly0 = std::floor(ly0), ly1 = std::max(std::ceil(ly1), ly0 + 1);
  const int left = 50, right = width - 20, top = 20, bottom = height - 40;
  auto px = [&](double lx) { return left + static_cast<int>(std::lround((lx - lx0) / (lx1 - lx0) * (right - left))); };
  auto py = [&](double ly) { return bottom - static_cast<int>(std::lround((ly - ly0) / (ly1 - ly0) * (bottom - top))); };
  const uint8_t grid[3] = {225, 225, 225}, axis[3] = {0, 0, 0}, minor[3] = {242, 242, 242};
  for (int e = static_cast<int>(lx0); e <= static_cast<int>(lx1); ++e) {
    for (int m = 2; m < 10 && e < static_cast<int>(lx1); ++m) cv.vline(px(e + std::log10(m)), top, bottom, minor);
    cv.vline(px(e), top, bottom, grid);
    const std::string s = "e" + std::to_string(e);
    cv.text(px(e) - textWidth(s, 2) / 2, bottom + 8, s, 2, axis);
  }
  for (int e = static_cast<int>(ly0); e <= static_cast<int>(ly1); ++e) {
    for (int m = 2; m < 10 && e < static_cast<int>(ly1); ++m) cv.hline(left, right, py(e + std::log10(m)), minor);
    cv.hline(left, right, py(e), grid);
    const std::string s = "e" + std::to_string(e);
    cv.text(left - 6 - textWidth(s, 2), py(e) - 5, s, 2, axis);
  }
  cv.hline(left, right, bottom, axis);
  cv.vline(left, top, bottom, axis);
  for (size_t i = 0; i < points.size(); ++i) {
    const PlotPoint& p = points[i];
    if (!(p.x > 0) || !(p.y > 0) || !std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    const int x = px(std::log10(p.x)), y = py(std::log10(p.y));
    const uint8_t* c = kPalette[i % kPaletteSize];
    cv.disc(x, y, 5, axis);
    cv.disc(x, y, 4, c);
    cv.text(x + 8, y - 12, std::to_string(i + 1), 2, c);
  }
  return cv.px;
}

void writeLogLogPlot(const std::string& path, const std::vector<PlotPoint>& points, int width, int height) {
  writePng(path, width, height, renderLogLogPlot(points, width, height));
}

void writeLogLogPlot(AtomicFile& out, const std::vector<PlotPoint>& points, int width, int height) {
  writePng(out, width, height, renderLogLogPlot(points, width, height));
}

}  // namespace vdbake
