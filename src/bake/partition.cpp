#include "bake/partition.h"

#include <algorithm>
#include <cstdio>

namespace vdbake {
namespace {

/// Inner boundaries of `splits` even slabs of `units` alignment units along one axis of `dim`
/// voxels: slab k covers voxels [edge(k), edge(k + 1)).
int64_t slabEdge(int k, int splits, int64_t units, int64_t alignment, int64_t dim) {
  if (k >= splits) return dim;
  return std::min(dim, static_cast<int64_t>(k) * units / splits * alignment);
}

struct Candidate {
  int splits[3] = {1, 1, 1};
  uint64_t largest = 0;
};

/// The factorisation of `count` into per-axis splits whose largest part is smallest at this
/// alignment (ties: the first in x, y, z order, so the choice is deterministic).
std::optional<Candidate> bestSplit(const Domain& d, int count, int64_t alignment) {
  int64_t units[3];
  for (int a = 0; a < 3; ++a) units[a] = (d.dims[a] + alignment - 1) / alignment;
  std::optional<Candidate> best;
  for (int nx = 1; nx <= count; ++nx) {
    if (count % nx) continue;
    for (int ny = 1; ny <= count / nx; ++ny) {
      if ((count / nx) % ny) continue;
      const int n[3] = {nx, ny, count / nx / ny};
      bool fits = true;
      uint64_t largest = 1;
      for (int a = 0; a < 3; ++a) {
        fits = fits && n[a] <= units[a];
        if (!fits) break;
        int64_t slab = 0;
        for (int k = 0; k < n[a]; ++k)
          slab = std::max(slab, slabEdge(k + 1, n[a], units[a], alignment, d.dims[a]) -
                                    slabEdge(k, n[a], units[a], alignment, d.dims[a]));
        largest *= static_cast<uint64_t>(slab);
      }
      if (!fits || (best && largest >= best->largest)) continue;
      best = Candidate{{n[0], n[1], n[2]}, largest};
    }
  }
  return best;
}

}  // namespace

uint64_t rangeVoxels(const VoxelRange& r) {
  uint64_t v = 1;
  for (int a = 0; a < 3; ++a) v *= static_cast<uint64_t>(r.extent(a));
  return v;
}

uint64_t Partition::largestVoxels() const {
  uint64_t v = 0;
  for (const VoxelRange& p : parts) v = std::max(v, rangeVoxels(p));
  return v;
}

std::optional<Partition> partitionDomain(const Domain& d, int count, std::string* why) {
  if (count < 1) {
    *why = "the part count must be at least 1";
    return std::nullopt;
  }
  // Coarser alignment keeps VDB nodes (and the tiles culling makes of them) whole inside one
  // part; the 1.25 slack trades a little balance for that. Octree boxes (64..16) in between.
  constexpr int64_t kAlignments[] = {kCullNodeVoxels[0], kCullNodeVoxels[1], 64, 32, 16, kCullNodeVoxels[2]};
  const double share = static_cast<double>(d.voxelCount()) / count;
  std::optional<Candidate> chosen;
  int64_t alignment = 8;
  for (int64_t a : kAlignments) {
    const std::optional<Candidate> c = bestSplit(d, count, a);
    if (!c) continue;
    alignment = a;
    chosen = c;
    if (static_cast<double>(c->largest) <= 1.25 * share) break;
  }
  if (!chosen) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "the domain (%lld x %lld x %lld voxels, %lld x %lld x %lld leaves of 8^3) cannot be split into %d "
                  "leaf-aligned parts",
                  static_cast<long long>(d.dims[0]), static_cast<long long>(d.dims[1]), static_cast<long long>(d.dims[2]),
                  static_cast<long long>((d.dims[0] + 7) / 8), static_cast<long long>((d.dims[1] + 7) / 8),
                  static_cast<long long>((d.dims[2] + 7) / 8), count);
    *why = buf;
    return std::nullopt;
  }
  Partition p;
  p.count = count;
  p.alignment = alignment;
  int64_t units[3];
  for (int a = 0; a < 3; ++a) {
    p.splits[a] = chosen->splits[a];
    units[a] = (d.dims[a] + alignment - 1) / alignment;
  }
  for (int z = 0; z < p.splits[2]; ++z)
    for (int y = 0; y < p.splits[1]; ++y)
      for (int x = 0; x < p.splits[0]; ++x) {
        const int k[3] = {x, y, z};
        VoxelRange r;
        for (int a = 0; a < 3; ++a) {
          r.lo[a] = slabEdge(k[a], p.splits[a], units[a], alignment, d.dims[a]);
          r.hi[a] = slabEdge(k[a] + 1, p.splits[a], units[a], alignment, d.dims[a]) - 1;
        }
        p.parts.push_back(r);
      }
  return p;
}

std::string partSuffix(int index, int count) {
  const int width = std::max(2, static_cast<int>(std::to_string(count).size()));
  char buf[64];
  std::snprintf(buf, sizeof buf, ".part%0*dof%0*d", width, index, width, count);
  return buf;
}

}  // namespace vdbake
