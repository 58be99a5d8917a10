#include "io/vdb_compression.h"

#include <algorithm>
#include <vector>

namespace vdbake {
namespace {

constexpr size_t kSampleLeaves = 64;

struct SampleBytes {
  size_t raw = 0;
  size_t blosc = 0;
};

/// The active values of a leaf as the writer stores them: floats or halves, per component.
template <typename StoredT, typename LeafT, typename Convert>
std::vector<StoredT> storedActiveValues(const LeafT& leaf, Convert convert) {
  std::vector<StoredT> out;
  out.reserve(leaf.onVoxelCount());
  for (auto it = leaf.cbeginValueOn(); it; ++it) out.push_back(convert(*it));
  return out;
}

template <typename GridT, typename StoredT, typename Convert>
void sampleGrid(const GridT& grid, SampleBytes& bytes, Convert convert) {
  const size_t step = std::max<size_t>(1, static_cast<size_t>(grid.tree().leafCount()) / kSampleLeaves);
  size_t index = 0;
  for (auto it = grid.tree().cbeginLeaf(); it; ++it) {
    if (index++ % step != 0) continue;
    const std::vector<StoredT> values = storedActiveValues<StoredT>(*it.getLeaf(), convert);
    if (values.empty()) continue;
    bytes.raw += values.size() * sizeof(StoredT);
    bytes.blosc += openvdb::io::bloscToStreamSize(reinterpret_cast<const char*>(values.data()), sizeof(StoredT),
                                                  values.size());
  }
}

void sample(const openvdb::GridBase& grid, SampleBytes& bytes) {
  using Half = openvdb::math::half;
  const bool asHalf = grid.saveFloatAsHalf();
  // OpenVDB's own type test (as gridPtrCast does).
  if (grid.isType<openvdb::FloatGrid>()) {
    const auto* g = static_cast<const openvdb::FloatGrid*>(&grid);
    if (asHalf)
      sampleGrid<openvdb::FloatGrid, Half>(*g, bytes, [](float v) { return Half(v); });
    else
      sampleGrid<openvdb::FloatGrid, float>(*g, bytes, [](float v) { return v; });
  } else if (grid.isType<openvdb::Vec3SGrid>()) {
    const auto* v = static_cast<const openvdb::Vec3SGrid*>(&grid);
    using HalfVec = openvdb::math::Vec3<Half>;
    if (asHalf)
      sampleGrid<openvdb::Vec3SGrid, HalfVec>(*v, bytes, [](const openvdb::Vec3s& x) {
        return HalfVec(Half(x[0]), Half(x[1]), Half(x[2]));
      });
    else
      sampleGrid<openvdb::Vec3SGrid, openvdb::Vec3s>(*v, bytes, [](const openvdb::Vec3s& x) { return x; });
  }
}

}  // namespace

uint32_t archiveCompression(const openvdb::GridPtrVec& grids, VdbCompression c) {
  namespace io = openvdb::io;
  const uint32_t mask = io::COMPRESS_ACTIVE_MASK;
  const uint32_t blosc = io::COMPRESS_BLOSC | mask;
  if (c == VdbCompression::kBlosc) return blosc;
  if (c == VdbCompression::kNone) return mask;
  SampleBytes bytes;
  for (const auto& g : grids)
    if (g) sample(*g, bytes);
  // No leaf at all (tiles only, or empty): the file is the nodes' tile tables, which Blosc
  // shrinks several times over at no noticeable cost (a pruned hard-stripes bake: 84 -> 21 KiB).
  if (bytes.raw == 0) return blosc;
  return static_cast<double>(bytes.blosc) <= kBloscMaxShare * static_cast<double>(bytes.raw) ? blosc : mask;
}

}  // namespace vdbake
