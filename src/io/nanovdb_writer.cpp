// The one translation unit with NanoVDB's headers (they take longer to compile than OpenVDB's).
#include "io/nanovdb_writer.h"

#define NANOVDB_USE_TBB
#include <nanovdb/util/IO.h>
#include <nanovdb/util/OpenToNanoVDB.h>

#include <openvdb/tree/LeafManager.h>
#include <openvdb/tree/NodeManager.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <cmath>
#include <ostream>
#include <type_traits>

#include "io/atomic_file.h"
#include "io/checked_streambuf.h"

namespace vdbake {
namespace {

using Handle = nanovdb::GridHandle<nanovdb::HostBuffer>;

// vdbake's bakes are float and vec3s; these are the other volume types NanoVDB holds.
const char* const kHeldTypes = "float, double, int32, int64, vec3s, vec3d, bool and mask";

bool heldByNanoVdb(const openvdb::GridBase& g) {
  return g.isType<openvdb::FloatGrid>() || g.isType<openvdb::DoubleGrid>() || g.isType<openvdb::Int32Grid>() ||
         g.isType<openvdb::Int64Grid>() || g.isType<openvdb::Vec3SGrid>() || g.isType<openvdb::Vec3DGrid>() ||
         g.isType<openvdb::BoolGrid>() || g.isType<openvdb::MaskGrid>();
}

/// What OpenVDB's writer does to the values of a grid marked saveFloatAsHalf, done in memory:
/// leaf values and internal-node tiles are rounded to half; the root's tiles are written at full
/// precision (RootNode::writeTopology), so they stay.
template <typename TreeT>
struct RoundToHalf {
  using ValueT = typename TreeT::ValueType;
  void operator()(typename TreeT::RootNodeType&) const {}
  void operator()(typename TreeT::LeafNodeType& leaf) const {
    ValueT* v = leaf.buffer().data();
    for (openvdb::Index i = 0; i < TreeT::LeafNodeType::SIZE; ++i) v[i] = openvdb::io::truncateRealToHalf(v[i]);
  }
  template <typename NodeT>
  void operator()(NodeT& node) const {
    for (auto it = node.beginValueAll(); it; ++it) it.setValue(openvdb::io::truncateRealToHalf(*it));
  }
};

/// The grid as its .vdb stores it: a copy rounded as above, with the background rounded as
/// the file rounds it, for a half grid; the grid itself (a shallow copy) otherwise.
template <typename GridT>
typename GridT::ConstPtr asStoredInFile(const GridT& grid) {
  if (!grid.saveFloatAsHalf()) return grid.copy();
  typename GridT::Ptr copy = grid.deepCopy();
  auto& tree = copy->tree();
  openvdb::tree::NodeManager<typename GridT::TreeType> nodes(tree);
  nodes.foreachTopDown(RoundToHalf<typename GridT::TreeType>());
  tree.root().setBackground(openvdb::io::truncateRealToHalf(tree.background()), /*updateChildNodes=*/false);
  return copy;
}

double difference(float a, float b) { return std::fabs(static_cast<double>(a) - static_cast<double>(b)); }
double difference(double a, double b) { return std::fabs(a - b); }
template <typename T>
double difference(const openvdb::math::Vec3<T>& a, const nanovdb::Vec3<T>& b) {
  double d = 0;
  for (int i = 0; i < 3; ++i) d = std::max(d, std::fabs(static_cast<double>(a[i]) - static_cast<double>(b[i])));
  return d;
}
template <typename T, typename std::enable_if_t<std::is_integral_v<T>, int> = 0>
double difference(T a, T b) {
  return a == b ? 0.0 : 1.0;
}

struct ErrorSums {
  double squares = 0;
  double max = 0;
  uint64_t active = 0;
};

/// Compares every active voxel of `grid` (as the .vdb stores it) with the NanoVDB grid: the
/// active voxels must be the same (a converter bug otherwise, thrown), the values within what
/// the codec allows (measured and returned). Per-leaf sums added in leaf order: the same figures
/// at any thread count.
template <typename NanoBuildT, typename GridT>
ErrorSums measureAgainst(const GridT& grid, const Handle& handle) {
  const nanovdb::NanoGrid<NanoBuildT>* nano = handle.grid<NanoBuildT>();
  if (!nano) throw std::logic_error("NanoVDB conversion of " + grid.getName() + " produced another grid type");
  using TreeT = typename GridT::TreeType;
  openvdb::tree::LeafManager<const TreeT> leaves(grid.tree());
  std::vector<ErrorSums> perLeaf(leaves.leafCount());
  bool sameActive = true;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, leaves.leafCount()), [&](const tbb::blocked_range<size_t>& r) {
    auto acc = nano->getAccessor();
    for (size_t i = r.begin(); i != r.end(); ++i) {
      ErrorSums s;
      for (auto it = leaves.leaf(i).cbeginValueOn(); it; ++it) {
        const openvdb::Coord& c = it.getCoord();
        const nanovdb::Coord n(c.x(), c.y(), c.z());
        if (!acc.isActive(n)) sameActive = false;
        const double d = difference(*it, acc.getValue(n));
        s.squares += d * d;
        s.max = std::max(s.max, d);
        ++s.active;
      }
      perLeaf[i] = s;
    }
  });
  ErrorSums total;
  for (const ErrorSums& s : perLeaf) {
    total.squares += s.squares;
    total.max = std::max(total.max, s.max);
    total.active += s.active;
  }
  auto acc = nano->getAccessor();
  auto it = grid.tree().cbeginValueOn();
  it.setMaxDepth(decltype(it)::LEAF_DEPTH - 1);  // the tiles; the leaves' voxels are above
  for (; it; ++it) {
    const openvdb::Coord& c = it.getCoord();
    const nanovdb::Coord n(c.x(), c.y(), c.z());
    if (!acc.isActive(n)) sameActive = false;
    const double d = difference(*it, acc.getValue(n));
    total.squares += d * d * static_cast<double>(it.getVoxelCount());
    total.max = std::max(total.max, d);
    total.active += it.getVoxelCount();
  }
  if (!sameActive || total.active != nano->activeVoxelCount())
    throw std::logic_error("NanoVDB conversion of " + grid.getName() + " changed its active voxels");
  return total;
}

struct Converted {
  Handle handle;
  NanoGridReport report;
};

template <typename NanoBuildT, typename GridT>
Converted convert(const GridT& grid, const std::string& stored, float tolerance, uint64_t rmseVoxels) {
  using OpenBuildT = typename GridT::TreeType::BuildType;
  nanovdb::OpenToNanoVDB<OpenBuildT, NanoBuildT, nanovdb::AbsDiff> converter;
  if constexpr (std::is_same_v<NanoBuildT, nanovdb::FpN>) converter.oracle().setTolerance(tolerance);
  converter.enableDithering(false);  // rounding to nearest: within half a quantum, the codecs' bound
  Converted c;
  c.handle = converter(grid, nanovdb::StatsMode::Default, nanovdb::ChecksumMode::Full, 0);
  const ErrorSums e = measureAgainst<NanoBuildT>(grid, c.handle);
  c.report.grid = grid.getName();
  c.report.stored = stored;
  c.report.tolerance = std::is_same_v<NanoBuildT, nanovdb::FpN> ? tolerance : 0.0;
  c.report.maxError = e.max;
  c.report.activeVoxels = e.active;
  const double n = static_cast<double>(rmseVoxels ? rmseVoxels : std::max<uint64_t>(e.active, 1));
  c.report.rmse = std::sqrt(e.squares / n);
  c.report.bytes = c.handle.size();
  return c;
}

/// fpN within an added-RMSE budget: NanoVDB's FpN keeps each voxel within a tolerance t, so the
/// RMSE it adds is at most t; a larger t usually still fits the budget (the errors of a leaf
/// spread over [-t, t] and inactive voxels count as exact). Starting at t = budget, t grows
/// fourfold while the measured RMSE stays within the budget and the file shrinks, then bisects
/// (geometrically) between the last fit and the first miss; the smallest file that fits wins.
/// A leaf whose 16 bits cannot hold t is stored in 16 bits anyway, so the first try can miss:
/// the grid is then stored as float.
Converted convertFpN(const openvdb::FloatGrid& grid, double budget, uint64_t rmseVoxels) {
  auto fits = [&](const Converted& c) { return c.report.rmse <= budget; };
  std::optional<Converted> best;
  auto consider = [&](Converted c) {
    if (fits(c) && (!best || c.report.bytes < best->report.bytes)) best = std::move(c);
  };
  if (budget > 0 && std::isfinite(budget)) {
    double good = budget, bad = 0;
    Converted first = convert<nanovdb::FpN>(grid, "fpN", static_cast<float>(good), rmseVoxels);
    if (fits(first)) {
      uint64_t lastBytes = first.report.bytes;
      consider(std::move(first));
      for (int step = 0; step < 6 && bad == 0; ++step) {
        Converted c = convert<nanovdb::FpN>(grid, "fpN", static_cast<float>(good * 4), rmseVoxels);
        if (!fits(c)) {
          bad = good * 4;
          break;
        }
        const bool shrank = c.report.bytes < lastBytes;
        lastBytes = c.report.bytes;
        good *= 4;
        consider(std::move(c));
        if (!shrank) break;  // every leaf already at its fewest bits
      }
      for (int step = 0; step < 3 && bad > 0; ++step) {
        const double t = std::sqrt(good * bad);
        Converted c = convert<nanovdb::FpN>(grid, "fpN", static_cast<float>(t), rmseVoxels);
        if (fits(c)) {
          good = t;
          consider(std::move(c));
        } else {
          bad = t;
        }
      }
    }
  }
  if (best) return std::move(*best);
  return convert<float>(grid, "float", 0, rmseVoxels);
}

const NanoErrorBudget* budgetOf(const NanoWriteOptions& options, const std::string& grid) {
  for (const auto& b : options.budgets)
    if (b.grid == grid) return &b;
  return nullptr;
}

Converted convertFloatGrid(const openvdb::FloatGrid& grid, const NanoWriteOptions& options) {
  const uint64_t n = options.domainVoxels;
  switch (options.codec) {
    case NanoCodec::kFloat: return convert<float>(grid, "float", 0, n);
    case NanoCodec::kFp16: return convert<nanovdb::Fp16>(grid, "fp16", 0, n);
    case NanoCodec::kFp8: return convert<nanovdb::Fp8>(grid, "fp8", 0, n);
    case NanoCodec::kFp4: return convert<nanovdb::Fp4>(grid, "fp4", 0, n);
    case NanoCodec::kFpN: {
      const NanoErrorBudget* b = budgetOf(options, grid.getName());
      return b ? convertFpN(grid, b->addedRmse, n) : convert<float>(grid, "float", 0, n);
    }
  }
  throw std::logic_error("unknown NanoVDB codec");
}

template <typename GridT>
Converted convertExact(const GridT& grid, const char* stored, uint64_t rmseVoxels) {
  using NanoBuildT = typename nanovdb::OpenToNanoType<typename GridT::TreeType::BuildType>::Type;
  return convert<NanoBuildT>(grid, stored, 0, rmseVoxels);
}

Converted convertGrid(const openvdb::GridBase& base, const NanoWriteOptions& options) {
  const uint64_t n = options.domainVoxels;
  if (const auto* g = dynamic_cast<const openvdb::FloatGrid*>(&base)) return convertFloatGrid(*asStoredInFile(*g), options);
  if (const auto* g = dynamic_cast<const openvdb::Vec3SGrid*>(&base)) return convertExact(*asStoredInFile(*g), "vec3f", n);
  if (const auto* g = dynamic_cast<const openvdb::DoubleGrid*>(&base)) return convertExact(*asStoredInFile(*g), "double", n);
  if (const auto* g = dynamic_cast<const openvdb::Vec3DGrid*>(&base)) return convertExact(*asStoredInFile(*g), "vec3d", n);
  if (const auto* g = dynamic_cast<const openvdb::Int32Grid*>(&base)) return convertExact(*g, "int32", n);
  if (const auto* g = dynamic_cast<const openvdb::Int64Grid*>(&base)) return convertExact(*g, "int64", n);
  if (const auto* g = dynamic_cast<const openvdb::BoolGrid*>(&base)) return convertExact(*g, "bool", n);
  if (const auto* g = dynamic_cast<const openvdb::MaskGrid*>(&base)) return convertExact(*g, "mask", n);
  throw std::logic_error("unchecked grid type " + base.type());
}

}  // namespace

void checkNanoVdbGrids(const openvdb::GridPtrVec& grids, const std::string& source) {
  for (const auto& g : grids)
    if (!heldByNanoVdb(*g))
      throw NanoVdbInputError(source + ": grid '" + g->getName() + "' is " + g->valueType() +
                              ", which vdbake cannot write as NanoVDB (it writes " + kHeldTypes + " grids)");
}

NanoWriteReport writeNanoVdb(AtomicFile& out, const openvdb::GridPtrVec& grids, const NanoWriteOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  checkNanoVdbGrids(grids, out.target());
  CheckedStreamBuf buf(out.open());
  std::ostream os(&buf);
  os.exceptions(std::ios::badbit | std::ios::failbit);  // the first failed write stops the writer
  NanoWriteReport report;
  // One grid at a time, each its own segment of the file: one NanoVDB copy in memory at once.
  for (const auto& g : grids) {
    Converted c = convertGrid(*g, options);
    try {
      nanovdb::io::writeGrid(os, c.handle, nanovdb::io::Codec::NONE);
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception& e) {
      out.fail(e.what());
    }
    report.grids.push_back(std::move(c.report));
  }
  report.bytes = out.writer()->size();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace vdbake
