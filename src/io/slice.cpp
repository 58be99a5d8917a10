#include "io/slice.h"

#include <algorithm>
#include <cmath>

#include "recipe/grid_types.h"

namespace vdbake {
namespace {

/// Image axes for a slice normal to `axis`: (right, up).
void planeAxes(int axis, int* u, int* v) {
  *u = axis == 0 ? 1 : 0;
  *v = axis == 2 ? 1 : 2;
}

template <typename GridT, typename Store>
void sampleGrid(const GridT& grid, const openvdb::CoordBBox& box, int axis, int index, Store store) {
  int ua, va;
  planeAxes(axis, &ua, &va);
  const int w = box.max()[ua] - box.min()[ua] + 1;
  const int h = box.max()[va] - box.min()[va] + 1;
  auto acc = grid.getConstAccessor();
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col < w; ++col) {
      openvdb::Coord c;
      c[axis] = index;
      c[ua] = box.min()[ua] + col;
      c[va] = box.max()[va] - row;  // top row = largest coordinate
      store(static_cast<size_t>(row) * w + col, acc.getValue(c));
    }
  }
}

/// The EXR channels of `grid`: its type's (recipe/grid_types.h); a grid the table lacks, or
/// whose value type differs (a .vdb written elsewhere, `vdbake slice`), keeps its own name, or
/// R G B when it holds vec3s.
std::vector<std::string> channelsOf(const openvdb::GridBase& grid) {
  const GridType* type = findGridType(grid.getName());
  if (type && type->valueType == grid.valueType()) return type->previewChannels;
  if (grid.isType<openvdb::Vec3SGrid>()) return {"R", "G", "B"};
  return {grid.getName()};
}

/// `channels` of a grid named `grid` as they go into an image that already holds `taken`: as
/// they are, or, when one of them is taken (color and velocity both hold R G B), all prefixed
/// with the grid's name as an EXR layer ("velocity.R"), so no channel hides another.
std::vector<std::string> layered(std::vector<std::string> channels, const std::string& grid,
                                 const std::vector<std::string>& taken) {
  const bool clash = std::any_of(channels.begin(), channels.end(), [&](const std::string& c) {
    return std::find(taken.begin(), taken.end(), c) != taken.end();
  });
  if (clash)
    for (std::string& c : channels) c = grid + "." + c;
  return channels;
}

uint8_t toSrgb8(float linear) {
  const float c = std::clamp(linear, 0.0f, 1.0f);
  const float s = c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
  return static_cast<uint8_t>(std::lround(s * 255.0f));
}

}  // namespace

SliceImage sliceGrids(const openvdb::GridPtrVec& grids, const openvdb::CoordBBox& box, int axis, double at) {
  SliceImage img;
  int ua, va;
  planeAxes(axis, &ua, &va);
  img.width = box.max()[ua] - box.min()[ua] + 1;
  img.height = box.max()[va] - box.min()[va] + 1;
  if (grids.empty()) return img;
  openvdb::Vec3d world = grids.front()->transform().indexToWorld(box.getCenter());
  world[axis] = at;
  const openvdb::Vec3d ijk = grids.front()->transform().worldToIndex(world);
  const int index = std::clamp(static_cast<int>(std::lround(ijk[axis])), box.min()[axis], box.max()[axis]);
  const size_t pixels = static_cast<size_t>(img.width) * static_cast<size_t>(img.height);
  std::vector<size_t> scalarChannels;
  for (const auto& base : grids) {
    if (auto fg = openvdb::gridConstPtrCast<openvdb::FloatGrid>(base)) {
      scalarChannels.push_back(img.channels.size());
      img.channels.push_back(layered({channelsOf(*fg).front()}, fg->getName(), img.channels).front());
      img.data.emplace_back(pixels);
      auto& out = img.data.back();
      sampleGrid(*fg, box, axis, index, [&](size_t i, float v) { out[i] = v; });
    } else if (auto cg = openvdb::gridConstPtrCast<openvdb::Vec3SGrid>(base)) {
      for (const std::string& ch : layered(channelsOf(*cg), cg->getName(), img.channels)) {
        img.channels.push_back(ch);
        img.data.emplace_back(pixels);
      }
      const size_t first = img.data.size() - 3;
      sampleGrid(*cg, box, axis, index, [&](size_t i, const openvdb::Vec3s& v) {
        for (int c = 0; c < 3; ++c) img.data[first + c][i] = v[c];
      });
    }
  }
  // Blender's Image Editor (and most viewers) show only Y or RGB(A) layers: a slice of flame
  // or temperature alone would read as black there. Without density, the first named float
  // channel is repeated as Y; the named channel stays for readers that look for it.
  const bool hasY = std::find(img.channels.begin(), img.channels.end(), "Y") != img.channels.end();
  if (!hasY && !scalarChannels.empty()) {
    img.channels.push_back("Y");
    img.data.push_back(img.data[scalarChannels.front()]);
  }
  return img;
}

std::vector<uint8_t> tonemap(const SliceImage& image) {
  const size_t pixels = static_cast<size_t>(image.width) * static_cast<size_t>(image.height);
  std::vector<uint8_t> rgb(pixels * 3, 0);
  auto find = [&](const std::string& name) -> const std::vector<float>* {
    for (size_t i = 0; i < image.channels.size(); ++i)
      if (image.channels[i] == name) return &image.data[i];
    return nullptr;
  };
  const auto *r = find("R"), *g = find("G"), *b = find("B");
  if (r && g && b) {
    for (size_t i = 0; i < pixels; ++i) {
      rgb[3 * i] = toSrgb8((*r)[i]);
      rgb[3 * i + 1] = toSrgb8((*g)[i]);
      rgb[3 * i + 2] = toSrgb8((*b)[i]);
    }
    return rgb;
  }
  // Fire (the grid types whose look it is: flame): emission through a black-red-yellow-white
  // palette (v, v^2, v^4), so flame slices read as flames rather than as grey smoke.
  for (const GridType& type : gridTypes()) {
    const std::vector<float>* f = type.look == PreviewLook::kFire ? find(type.previewChannels.front()) : nullptr;
    if (!f) continue;
    for (size_t i = 0; i < pixels; ++i) {
      const float v = std::clamp((*f)[i], 0.0f, 1.0f);
      rgb[3 * i] = toSrgb8(v);
      rgb[3 * i + 1] = toSrgb8(v * v);
      rgb[3 * i + 2] = toSrgb8(v * v * v * v);
    }
    return rgb;
  }
  const std::vector<float>* y = find("Y");
  if (!y && !image.data.empty()) y = &image.data.front();
  if (!y) return rgb;
  float peak = 0.0f;
  for (float v : *y) peak = std::max(peak, v);
  for (size_t i = 0; i < pixels; ++i) {
    const uint8_t v = toSrgb8(peak > 0.0f ? (*y)[i] / peak : 0.0f);
    rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = v;
  }
  return rgb;
}

}  // namespace vdbake
