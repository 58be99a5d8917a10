#include "bake/box_error.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <iterator>
#include <memory>
#include <thread>

#include <openvdb/openvdb.h>

namespace vdbake {
namespace {

template <typename GridT>
void accumulate(const GridT& ref, const GridT* test, const VoxelRange& r, std::array<double, 3>* sse, uint64_t* flips) {
  using V = typename GridT::ValueType;
  auto ra = ref.getConstAccessor();
  std::unique_ptr<typename GridT::ConstAccessor> ta;
  if (test) ta = std::make_unique<typename GridT::ConstAccessor>(test->getConstAccessor());
  for (int64_t z = r.lo[2]; z <= r.hi[2]; ++z)
    for (int64_t y = r.lo[1]; y <= r.hi[1]; ++y)
      for (int64_t x = r.lo[0]; x <= r.hi[0]; ++x) {
        const openvdb::Coord c(static_cast<int>(x), static_cast<int>(y), static_cast<int>(z));
        V rv = openvdb::zeroVal<V>(), tv = openvdb::zeroVal<V>();
        const bool ron = ra.probeValue(c, rv);
        const bool ton = ta && ta->probeValue(c, tv);
        if (!ron) rv = openvdb::zeroVal<V>();
        if (!ton) tv = openvdb::zeroVal<V>();
        if constexpr (std::is_same_v<V, float>) {
          const double d = static_cast<double>(tv) - static_cast<double>(rv);
          (*sse)[0] += d * d;
        } else {
          for (int a = 0; a < 3; ++a) {
            const double d = static_cast<double>(tv[a]) - static_cast<double>(rv[a]);
            (*sse)[a] += d * d;
          }
        }
        *flips += ron != ton;
      }
}

}  // namespace

void BoxError::add(const BoxError& o) {
  for (size_t g = 0; g < sse.size(); ++g) {
    for (int a = 0; a < 3; ++a) sse[g][a] += o.sse[g][a];
    flips[g] += o.flips[g];
  }
}

std::vector<std::pair<uint64_t, VoxelRange>> leavesOf(const Recipe& recipe, const VoxelRange& box) {
  int64_t dims[3];
  leafDims(recipe.domain, dims);
  std::vector<std::pair<uint64_t, VoxelRange>> out;
  const int64_t n = kCullNodeVoxels[kCullLevels - 1];
  for (int64_t lz = box.lo[2] / n; lz <= box.hi[2] / n; ++lz)
    for (int64_t ly = box.lo[1] / n; ly <= box.hi[1] / n; ++ly)
      for (int64_t lx = box.lo[0] / n; lx <= box.hi[0] / n; ++lx) {
        const int64_t l[3] = {lx, ly, lz};
        VoxelRange r;
        for (int a = 0; a < 3; ++a) {
          r.lo[a] = std::max(box.lo[a], l[a] * n);
          r.hi[a] = std::min(box.hi[a], l[a] * n + n - 1);
        }
        out.push_back({static_cast<uint64_t>(lx + dims[0] * (ly + dims[1] * lz)), r});
      }
  return out;
}

std::vector<BoxError> compareBox(const Recipe& recipe, const BakeResult& ref, const BakeResult& test, const VoxelRange& box) {
  std::vector<BoxError> out;
  for (const auto& [leaf, r] : leavesOf(recipe, box)) {
    BoxError e(recipe.grids.size());
    for (size_t g = 0; g < recipe.grids.size() && g < ref.grids.size(); ++g) {
      if (auto f = openvdb::gridConstPtrCast<openvdb::FloatGrid>(ref.grids[g])) {
        accumulate(*f, openvdb::gridConstPtrCast<openvdb::FloatGrid>(test.grids[g]).get(), r, &e.sse[g], &e.flips[g]);
      } else if (auto v = openvdb::gridConstPtrCast<openvdb::Vec3SGrid>(ref.grids[g])) {
        accumulate(*v, openvdb::gridConstPtrCast<openvdb::Vec3SGrid>(test.grids[g]).get(), r, &e.sse[g], &e.flips[g]);
      }
      if (!recipe.grids[g].hasThreshold) e.flips[g] = 0;  // no threshold: activity is not a decision
    }
    out.push_back(std::move(e));
  }
  return out;
}

BoxError total(const std::vector<BoxError>& leaves, size_t grids) {
  BoxError t(grids);
  for (const BoxError& e : leaves) t.add(e);
  return t;
}

namespace {

/// Student's t, one-sided at kBoundConfidence = 0.95, by degrees of freedom 1..15 (more: 15's, a
/// little above the limit 1.645).
double studentT95(size_t degrees) {
  static const double kT[] = {6.314, 2.920, 2.353, 2.132, 2.015, 1.943, 1.895, 1.860,
                              1.833, 1.812, 1.796, 1.782, 1.771, 1.761, 1.753};
  return kT[std::min<size_t>(std::max<size_t>(degrees, 1), std::size(kT)) - 1];
}

}  // namespace

double samplingBound(const std::vector<double>& sse, double blocks) {
  const double n = static_cast<double>(sse.size());
  if (sse.empty()) return 0;
  double mean = 0;
  for (double s : sse) mean += s / n;
  const double estimate = blocks * mean;
  const double unsampled = std::max(0.0, 1.0 - n / blocks);  // finite population correction
  if (unsampled == 0) return estimate;
  if (sse.size() < 2) return estimate * kSingleBoxMargin;
  double var = 0;
  for (double s : sse) var += (s - mean) * (s - mean) / (n - 1);
  return estimate + studentT95(sse.size() - 1) * blocks * std::sqrt(unsampled * var / n);
}

FrameSse frameSse(const ProbePlan& plan, const std::vector<BoxError>& perBox, size_t grid, int64_t frame) {
  FrameSse f;
  std::array<std::vector<double>, 3> perBoxSse;
  double blocks = 0;
  for (size_t b = 0; b < plan.boxes.size(); ++b) {
    if (plan.boxes[b].frame != frame) continue;
    const BoxError& e = perBox[b];
    for (int a = 0; a < 3; ++a) {
      f.sse[a] += plan.boxes[b].weight * e.sse[grid][a];
      perBoxSse[a].push_back(e.sse[grid][a]);
    }
    f.flips += plan.boxes[b].weight * static_cast<double>(e.flips[grid]);
    blocks += plan.boxes[b].weight;  // equal weights: together, the frame's non-empty blocks
  }
  for (int a = 0; a < 3; ++a) f.bound[a] = samplingBound(perBoxSse[a], blocks);
  return f;
}

std::vector<GridFigure> figuresOf(const Recipe& recipe, const ProbePlan& plan, const std::vector<BoxError>& perBox) {
  std::vector<GridFigure> out;
  const double voxels = static_cast<double>(recipe.domain.voxelCount());
  for (size_t g = 0; g < recipe.grids.size(); ++g) {
    GridFigure f;
    f.grid = recipe.grids[g].name;
    for (int64_t frame : plan.frames) {
      const FrameSse s = frameSse(plan, perBox, g, frame);
      f.rmse = std::max(f.rmse, std::sqrt(*std::max_element(s.sse.begin(), s.sse.end()) / voxels));
      f.bound = std::max(f.bound, std::sqrt(*std::max_element(s.bound.begin(), s.bound.end()) / voxels));
      f.flips = std::max(f.flips, s.flips);
    }
    out.push_back(f);
  }
  return out;
}

void forEachBox(size_t count, int threads, const std::function<void(size_t)>& fn) {
  const unsigned workers = std::max(1u, std::min<unsigned>(threads > 0 ? static_cast<unsigned>(threads)
                                                                        : std::max(1u, std::thread::hardware_concurrency()),
                                                           static_cast<unsigned>(std::max<size_t>(1, count))));
  std::vector<std::exception_ptr> errors(workers);
  std::vector<std::thread> pool;
  for (unsigned w = 0; w < workers; ++w)
    pool.emplace_back([&, w] {
      try {
        for (size_t b = w; b < count; b += workers) fn(b);
      } catch (...) {
        errors[w] = std::current_exception();
      }
    });
  for (auto& t : pool) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace vdbake
