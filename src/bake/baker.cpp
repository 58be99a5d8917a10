#include "bake/baker.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <openvdb/tools/Prune.h>

#include "bake/adaptive.h"
#include "bake/culling.h"
#include "bake/progress.h"
#include "field/program.h"

namespace vdbake {
namespace {

using FloatLeaf = openvdb::FloatTree::LeafNodeType;
using ColorLeaf = openvdb::Vec3STree::LeafNodeType;
using LeafMask = FloatLeaf::NodeMaskType;
using field::kBlockDim;
using field::kBlockSize;

// A block is a leaf: its buffer is written as it is (leaf order (i << 6) | (j << 3) | k, z
// fastest), and culling's node sizes are the trees' (5, 4, 3) nodes, so tiles land on nodes.
template <typename Tree>
constexpr bool treeMatchesBlocks() {
  using Leaf = typename Tree::LeafNodeType;
  using Upper = typename Tree::RootNodeType::ChildNodeType;
  using Middle = typename Upper::ChildNodeType;
  return Tree::DEPTH == kCullLevels + 1 && Upper::DIM == kCullNodeVoxels[0] && Middle::DIM == kCullNodeVoxels[1] &&
         Leaf::DIM == kCullNodeVoxels[2] && Leaf::DIM == kBlockDim && Leaf::SIZE == kBlockSize && Leaf::LOG2DIM == 3;
}
static_assert(treeMatchesBlocks<openvdb::FloatTree>(), "FloatTree's nodes must be the blocks and cull nodes of bake");
static_assert(treeMatchesBlocks<openvdb::Vec3STree>(), "Vec3STree's nodes must be the blocks and cull nodes of bake");

/// A leaf whose 512 values the caller then writes in full: OpenVDB's partial-create path
/// allocates the buffer without first filling it (the fill was 2.5% of an fBm bake).
template <typename Leaf>
std::unique_ptr<Leaf> unfilledLeaf(const openvdb::Coord& origin) {
  auto leaf = std::make_unique<Leaf>(openvdb::PartialCreate(), origin);
  leaf->buffer().allocate();
  return leaf;
}

/// Per-thread state of the leaf loop.
struct LeafScratch {
  field::ProgramScratch now;
  field::ProgramScratch earlier;  ///< the program one loop period earlier (seamless loops)
  std::vector<double> blended;    ///< per grid: its field cross-faded over the loop
  std::vector<const double*> values;  ///< per grid channel: the buffer it samples this block
  std::vector<LeafMask> active;       ///< per grid: its active voxels in this block
  field::BlockPositions positions;
  field::BlockPositions subPositions;  ///< supersampling: one sub-sample of every voxel
  std::vector<double> average;         ///< supersampling: per channel, the mean of the sub-samples
  field::BlockPositions haloPositions;  ///< adaptive pilot: the halo (bake/adaptive.h), then padding
  std::vector<double> halo;            ///< adaptive pilot: per channel, its kHaloSize halo values
  std::vector<double> thresholded;     ///< adaptive pilot: channels as the grids keep them (below threshold: 0)
  std::array<uint64_t, kAdaptiveMaxLevel + 1> leavesAtLevel{};  ///< adaptive: leaves per samples-per-axis
};

/// Leaves by (grid, leaf index): slot g * leafCount + i, null where grid g has nothing active.
/// Flat arrays so a bake of millions of leaves costs two allocations, not two per leaf.
struct LeafSlots {
  std::vector<std::unique_ptr<FloatLeaf>> scalar;
  std::vector<std::unique_ptr<ColorLeaf>> color;
};

class Baker {
 public:
  Baker(const Recipe& recipe, int64_t frame) : mRecipe(recipe), mDomain(recipe.domain), mFrame(frame) {
    leafDims(mDomain, mLeafDims);
    for (const GridSpec& g : recipe.grids) {
      mChannelStart.push_back(mChannelField.size());
      if (g.kind == GridKind::kVector) mChannelField.insert(mChannelField.end(), g.vector, g.vector + 3);
      else mChannelField.push_back(g.field);
    }
    // Grids that others mask by go first, so their active masks exist when the others need them.
    for (int pass = 0; pass < 2; ++pass)
      for (size_t g = 0; g < recipe.grids.size(); ++g)
        if ((recipe.grids[g].mask < 0) == (pass == 0)) mGridOrder.push_back(static_cast<int>(g));
  }

  BakeResult run(const BakeOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    mRange = options.region ? *options.region : VoxelRange::whole(mDomain);
    mQuality = options.quality ? *options.quality : mRecipe.quality;
    mPilotsOnly = options.pilotCensusStride > 0;
    if (mPilotsOnly && !adaptive()) throw std::logic_error("a pilot census needs an adaptive quality");
    mRecordRoughness = options.recordRoughness || mPilotsOnly;
    const BakeTime when = bakeTimeOf(mRecipe, mFrame, mQuality);
    mLoopPeriod = when.loopPeriod;
    if (mLoopPeriod > 0) mLoopFade = (when.time - mRecipe.animation.timeOf(mRecipe.animation.first)) / mLoopPeriod;
    // What a leaf sampled k per axis is evaluated with (its band limit depends on k when band limited).
    const int most = std::max(mQuality.supersample, kAdaptiveMaxLevel);
    mNow.resize(most + 1);
    mEarlier.resize(most + 1);
    for (int k = 1; k <= most; ++k) {
      Quality q = mQuality;
      q.supersample = k;
      const BakeTime at = bakeTimeOf(mRecipe, mFrame, q);
      mNow[k] = {at.time, at.bandLimitSpacing, mQuality.precision};
      mEarlier[k] = mNow[k];
      mEarlier[k].time = at.time - mLoopPeriod;
    }
    LeafPlan plan = adaptive() ? adaptivePlan(options.cull) : planLeaves(mRecipe, when, options.cull, mRange);
    const uint64_t plannedLeaves = plan.leaves.size();
    if (mPilotsOnly) {  // every stride-th leaf of the plan, in plan order
      std::vector<uint64_t> sample;
      for (uint64_t i = 0; i < plan.leaves.size(); i += options.pilotCensusStride) sample.push_back(plan.leaves[i]);
      plan.leaves = std::move(sample);
    }
    const auto planned = std::chrono::steady_clock::now();
    const uint64_t leaves = plan.leaves.size();
    if (options.progress) options.progress->setTotal(leaves);
    LeafSlots slots;
    slots.scalar.resize(leaves * mRecipe.grids.size());
    slots.color.resize(leaves * mRecipe.grids.size());
    if (mRecordRoughness) mRoughness.assign(leaves, 0.0);
    std::atomic<uint64_t> nonFinite{0};
    tbb::enumerable_thread_specific<LeafScratch> scratch;
    auto body = [&](const tbb::blocked_range<uint64_t>& range) {
      LeafScratch& s = scratch.local();
      uint64_t bad = 0;
      for (uint64_t i = range.begin(); i != range.end(); ++i) {
        bakeLeaf(plan.leaves[i], i, leaves, s, bad, slots);
        if (options.progress) options.progress->advance();
      }
      if (bad) nonFinite.fetch_add(bad, std::memory_order_relaxed);
    };
    const int threads = options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
    // Lifts TBB's default cap of one thread per core, so --threads 4 on 2 cores means 4.
    tbb::global_control allowed(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
    tbb::task_arena arena(threads);
    arena.execute([&] { tbb::parallel_for(tbb::blocked_range<uint64_t>(0, leaves, 16), body); });

    const auto evaluated = std::chrono::steady_clock::now();
    const uint64_t activeLeafCount = activeLeaves(slots, leaves, plan.tiles);  // before assemble() takes the slots
    BakeResult result = assemble(slots, leaves, plan.tiles, options);
    if (mRecordRoughness)
      for (uint64_t i = 0; i < leaves; ++i) result.leafRoughness.push_back({plan.leaves[i], mRoughness[i]});
    if (mPilotsOnly) result.censusPopulation = plannedLeaves;
    const auto end = std::chrono::steady_clock::now();
    result.stats.seconds = std::chrono::duration<double>(end - start).count();
    result.stats.planSeconds = std::chrono::duration<double>(planned - start).count();
    result.stats.evaluateSeconds = std::chrono::duration<double>(evaluated - planned).count();
    result.stats.assembleSeconds = std::chrono::duration<double>(end - evaluated).count();
    result.stats.domainVoxels = 1;
    for (int a = 0; a < 3; ++a)
      result.stats.domainVoxels *= static_cast<uint64_t>(mRange.extent(a));
    result.stats.voxelsEvaluated = leaves * kBlockSize;
    for (const LeafScratch& s : scratch)
      for (int k = 1; k <= kAdaptiveMaxLevel; ++k) result.stats.leavesAtLevel[k] += s.leavesAtLevel[k];
    const uint64_t k = static_cast<uint64_t>(mQuality.supersample);
    result.stats.samplesEvaluated = leaves * kBlockSize * k * k * k;
    if (mPilotsOnly) {
      result.stats.samplesEvaluated = leaves * kBlockSize * (1 + pilotBlocks(1));  // the pilot and the halo
    } else if (adaptive()) {
      result.stats.samplesEvaluated = 0;
      for (int level = 1; level <= kAdaptiveMaxLevel; ++level)
        result.stats.samplesEvaluated += result.stats.leavesAtLevel[level] * kBlockSize *
                                         static_cast<uint64_t>(level * level * level + pilotBlocks(level));
    }
    result.stats.leavesEvaluated = leaves;
    result.stats.cull = plan.stats;
    result.stats.cull.leavesActive = activeLeafCount;
    result.stats.nonFinite = nonFinite.load();
    for (const LeafScratch& s : scratch) result.stats.nonFinite += s.now.nonFinite + s.earlier.nonFinite;
    return result;
  }

 private:
  /// The field buffers each grid samples (vector grids: three), cross-faded over the loop
  /// period for seamless loops. Channel c of grid g is at scratch.values[mChannelStart[g] + c].
  void sampleChannels(const field::BlockPositions& pos, int k, LeafScratch& scratch) const {
    if (k <= 1) return sampleAt(pos, k, scratch);
    // k^3 stratified samples at the centres of the voxel's sub-cells, averaged per channel.
    const size_t channels = mChannelField.size();
    scratch.average.assign(channels * kBlockSize, 0.0);
    field::BlockPositions& sub = scratch.subPositions;
    const double weight = 1.0 / (k * k * k);
    for (int sz = 0; sz < k; ++sz)
      for (int sy = 0; sy < k; ++sy)
        for (int sx = 0; sx < k; ++sx) {
          const double o[3] = {((sx + 0.5) / k - 0.5) * mDomain.voxelSize, ((sy + 0.5) / k - 0.5) * mDomain.voxelSize,
                               ((sz + 0.5) / k - 0.5) * mDomain.voxelSize};
          for (size_t i = 0; i < kBlockSize; ++i) {
            sub.x[i] = pos.x[i] + o[0];
            sub.y[i] = pos.y[i] + o[1];
            sub.z[i] = pos.z[i] + o[2];
          }
          sampleAt(sub, k, scratch);
          for (size_t c = 0; c < channels; ++c)
            for (size_t i = 0; i < kBlockSize; ++i) scratch.average[c * kBlockSize + i] += weight * scratch.values[c][i];
        }
    for (size_t c = 0; c < channels; ++c) scratch.values[c] = &scratch.average[c * kBlockSize];
  }

  /// One sample per voxel at `pos`, as sampled k per axis (cross-faded over the loop for seamless loops).
  void sampleAt(const field::BlockPositions& pos, int k, LeafScratch& scratch) const {
    std::vector<const double*>& values = scratch.values;
    values.resize(mChannelField.size());
    const double* const* now = mRecipe.program->evaluate(pos, mNow[k], scratch.now);
    for (size_t c = 0; c < mChannelField.size(); ++c) values[c] = now[mChannelField[c]];
    if (mLoopPeriod <= 0) return;
    const double* const* earlier = mRecipe.program->evaluate(pos, mEarlier[k], scratch.earlier);
    scratch.blended.resize(mChannelField.size() * kBlockSize);
    for (size_t c = 0; c < mChannelField.size(); ++c) {
      const int f = mChannelField[c];
      double* out = &scratch.blended[c * kBlockSize];
      for (size_t i = 0; i < kBlockSize; ++i) out[i] = now[f][i] * (1.0 - mLoopFade) + earlier[f][i] * mLoopFade;
      values[c] = out;
    }
  }

  /// A field buffer as grid values: float, with values beyond float range (the program already
  /// zeroed NaN/Inf) replaced by 0 and counted inside the domain. The conversion loop has no
  /// branch, so it vectorises; the repair runs only for a block that needs it.
  static void toGridValues(const double* v, const LeafMask& inside, float* out, uint64_t& nonFinite) {
    uint32_t bad = 0;
    for (size_t i = 0; i < kBlockSize; ++i) {
      out[i] = static_cast<float>(v[i]);
      bad |= static_cast<uint32_t>(!(std::fabs(out[i]) <= std::numeric_limits<float>::max()));
    }
    if (!bad) return;
    for (size_t i = 0; i < kBlockSize; ++i) {
      if (std::fabs(out[i]) <= std::numeric_limits<float>::max()) continue;
      if (inside.isOn(static_cast<openvdb::Index>(i))) ++nonFinite;
      out[i] = 0.0f;
    }
  }

  /// Clears the voxels of `mask` whose value is below `threshold` (or NaN), 64 at a time.
  static void applyThreshold(const float* values, double threshold, LeafMask& mask) {
    for (openvdb::Index w = 0; w < LeafMask::WORD_COUNT; ++w) {
      uint64_t keep = 0;
      for (size_t b = 0; b < 64; ++b) keep |= static_cast<uint64_t>(values[w * 64 + b] >= threshold) << b;
      mask.getWord<uint64_t>(w) &= keep;
    }
  }

  /// Voxel centres of the leaf at `origin` into `pos`, and `inside` = those in the bake's range.
  /// Positions are per axis (8 values each, broadcast in leaf order), so every axis value is the
  /// same double wherever it appears, which the noise kernels' leaf-grid path relies on.
  void leafPositions(const openvdb::Coord& origin, field::BlockPositions& pos, LeafMask& inside) const {
    double axis[3][kBlockDim];
    bool in[3][kBlockDim];
    bool whole = true;
    for (int a = 0; a < 3; ++a)
      for (int j = 0; j < kBlockDim; ++j) {
        const int64_t index = static_cast<int64_t>(origin[a]) + j;
        axis[a][j] = mDomain.voxelCentre(a, index);
        in[a][j] = index >= mRange.lo[a] && index <= mRange.hi[a];
        whole = whole && in[a][j];
      }
    for (size_t i = 0; i < kBlockSize; ++i) {
      pos.x[i] = axis[0][i >> 6];
      pos.y[i] = axis[1][(i >> 3) & 7];
      pos.z[i] = axis[2][i & 7];
    }
    if (whole) {
      inside.setOn();
      return;
    }
    inside.setOff();
    for (size_t i = 0; i < kBlockSize; ++i)
      if (in[0][i >> 6] && in[1][(i >> 3) & 7] && in[2][i & 7]) inside.setOn(static_cast<openvdb::Index>(i));
  }

  /// Evaluates leaf `index` (x fastest over the domain's leaves) into slot `slot` of `slots`
  /// (`slotCount` slots per grid).
  void bakeLeaf(uint64_t index, uint64_t slot, uint64_t slotCount, LeafScratch& scratch, uint64_t& nonFinite,
                LeafSlots& slots) const {
    const int64_t lx = static_cast<int64_t>(index % static_cast<uint64_t>(mLeafDims[0]));
    const int64_t ly = static_cast<int64_t>(index / static_cast<uint64_t>(mLeafDims[0]) % static_cast<uint64_t>(mLeafDims[1]));
    const int64_t lz = static_cast<int64_t>(index / static_cast<uint64_t>(mLeafDims[0] * mLeafDims[1]));
    const openvdb::Coord origin(static_cast<int>(lx * kBlockDim), static_cast<int>(ly * kBlockDim),
                                static_cast<int>(lz * kBlockDim));
    field::BlockPositions& pos = scratch.positions;
    LeafMask inside;
    leafPositions(origin, pos, inside);
    if (adaptive() || mRecordRoughness) {
      // The pilot: one sample per voxel and the halo; the leaf's roughness picks its sampling
      // (bake/adaptive.h). The halo first: the pilot's values stay in scratch.values.
      sampleHalo(origin, scratch);
      sampleChannels(pos, 1, scratch);
      const double roughness = pilotRoughness(scratch);
      if (mRecordRoughness) mRoughness[slot] = roughness;
      if (mPilotsOnly) return;
      const int level = adaptive() ? adaptiveLevel(roughness, mQuality.adaptiveTolerance) : mQuality.supersample;
      if (adaptive()) ++scratch.leavesAtLevel[level];
      if (level > 1) sampleChannels(pos, level, scratch);
    } else {
      sampleChannels(pos, mQuality.supersample, scratch);
    }

    std::vector<LeafMask>& active = scratch.active;
    active.resize(mRecipe.grids.size());
    alignas(64) float values[3][kBlockSize];
    for (int g : mGridOrder) {
      const GridSpec& spec = mRecipe.grids[g];
      const size_t channels = spec.kind == GridKind::kVector ? 3 : 1;
      for (size_t c = 0; c < channels; ++c)
        toGridValues(scratch.values[mChannelStart[g] + c], inside, values[c], nonFinite);
      LeafMask& mask = active[g];
      mask = spec.mask >= 0 ? active[spec.mask] : inside;
      if (spec.hasThreshold) applyThreshold(values[0], spec.threshold, mask);
      if (mask.isOff()) continue;
      const bool full = mask.isOn();
      const auto on = [&mask](size_t i) { return mask.isOn(static_cast<openvdb::Index>(i)); };
      if (spec.kind == GridKind::kScalar) {
        auto leaf = unfilledLeaf<FloatLeaf>(origin);
        float* data = leaf->buffer().data();
        if (full) std::copy_n(values[0], kBlockSize, data);
        else
          for (size_t i = 0; i < kBlockSize; ++i) data[i] = on(i) ? values[0][i] : 0.0f;
        leaf->setValueMask(mask);
        slots.scalar[g * slotCount + slot] = std::move(leaf);
        continue;
      }
      auto leaf = unfilledLeaf<ColorLeaf>(origin);
      openvdb::Vec3s* data = leaf->buffer().data();
      for (size_t i = 0; i < kBlockSize; ++i) {
        if (!on(i)) {
          data[i] = openvdb::Vec3s(0.0f);
        } else if (spec.kind == GridKind::kColor) {
          const field::Rgb c = spec.ramp.evaluate(values[0][i]);
          data[i] = openvdb::Vec3s(c[0], c[1], c[2]);
        } else {
          data[i] = openvdb::Vec3s(values[0][i], values[1][i], values[2][i]);
        }
      }
      leaf->setValueMask(mask);
      slots.color[g * slotCount + slot] = std::move(leaf);
    }
  }

  bool adaptive() const { return mQuality.adaptiveTolerance > 0; }

  /// The leaves of every level's plan (their band limits bound different octaves), without tiles:
  /// a node one level's plan makes a tile may hold another level's leaves. Sorted: slot order.
  LeafPlan adaptivePlan(bool cull) const {
    LeafPlan out;
    for (int k : kAdaptiveLevels) {
      Quality q = mQuality;
      q.supersample = k;
      BakeTime at = bakeTimeOf(mRecipe, mFrame, q);
      at.reach = 0.5 * mDomain.voxelSize;  // the pilot and every level's samples lie within the voxel
      at.tiles = false;
      LeafPlan p = planLeaves(mRecipe, at, cull, mRange);
      if (out.leaves.empty()) out.stats = p.stats;
      out.leaves.insert(out.leaves.end(), p.leaves.begin(), p.leaves.end());
    }
    std::sort(out.leaves.begin(), out.leaves.end());
    out.leaves.erase(std::unique(out.leaves.begin(), out.leaves.end()), out.leaves.end());
    return out;
  }

  /// The halo of the leaf at `origin` (bake/adaptive.h), one sample per voxel, into scratch.halo.
  /// One block: the 384 halo positions, then the first 128 again (evaluated, not used).
  void sampleHalo(const openvdb::Coord& origin, LeafScratch& scratch) const {
    field::BlockPositions& pos = scratch.haloPositions;
    double* const axes[3] = {pos.x, pos.y, pos.z};
    for (int a = 0; a < 3; ++a) {
      const int b = a == 0 ? 1 : 0, c = a == 2 ? 1 : 2;  // the face's axes, in increasing order
      for (int side = 0; side < 2; ++side)
        for (int u = 0; u < kBlockDim; ++u)
          for (int v = 0; v < kBlockDim; ++v) {
            const int i = haloIndex(a, side, u, v);
            axes[a][i] = mDomain.voxelCentre(a, static_cast<int64_t>(origin[a]) + (side ? kBlockDim : -1));
            axes[b][i] = mDomain.voxelCentre(b, static_cast<int64_t>(origin[b]) + u);
            axes[c][i] = mDomain.voxelCentre(c, static_cast<int64_t>(origin[c]) + v);
          }
    }
    for (size_t i = kHaloSize; i < kBlockSize; ++i) {
      pos.x[i] = pos.x[i - kHaloSize];
      pos.y[i] = pos.y[i - kHaloSize];
      pos.z[i] = pos.z[i - kHaloSize];
    }
    sampleAt(pos, 1, scratch);
    scratch.halo.resize(scratch.values.size() * kHaloSize);
    for (size_t ch = 0; ch < scratch.values.size(); ++ch)
      std::copy_n(scratch.values[ch], kHaloSize, &scratch.halo[ch * kHaloSize]);
  }

  /// The pilot's roughness of the leaf in scratch.values and scratch.halo: its channels as the
  /// grids keep them (a thresholded grid's voxels below the threshold are 0, as the error counts them).
  double pilotRoughness(LeafScratch& scratch) const {
    const size_t count = scratch.values.size();
    std::vector<const double*> channels(scratch.values.begin(), scratch.values.end()), halos(count);
    for (size_t c = 0; c < count; ++c) halos[c] = &scratch.halo[c * kHaloSize];
    scratch.thresholded.resize(count * (kBlockSize + kHaloSize));
    for (size_t g = 0; g < mRecipe.grids.size(); ++g) {
      const GridSpec& spec = mRecipe.grids[g];
      if (!spec.hasThreshold) continue;
      const size_t c = mChannelStart[g];
      const auto below = [&spec](double v) { return v >= spec.threshold ? v : 0.0; };
      double* out = &scratch.thresholded[c * (kBlockSize + kHaloSize)];
      std::transform(channels[c], channels[c] + kBlockSize, out, below);
      std::transform(halos[c], halos[c] + kHaloSize, out + kBlockSize, below);
      channels[c] = out;
      halos[c] = out + kBlockSize;
    }
    return leafRoughness(channels, halos);
  }

  /// Leaves where some grid has an active voxel: the evaluated ones that kept a leaf (a slot is
  /// filled only then) and those the active tiles cover. What culling is measured against: the bounds can at best skip every other leaf.
  uint64_t activeLeaves(const LeafSlots& slots, uint64_t leaves, const std::vector<PlannedTile>& tiles) const {
    const size_t grids = mRecipe.grids.size();
    uint64_t active = 0;
    for (uint64_t i = 0; i < leaves; ++i)
      for (size_t g = 0; g < grids; ++g)
        if (slots.scalar[g * leaves + i] || slots.color[g * leaves + i]) {
          ++active;
          break;
        }
    for (const PlannedTile& t : tiles) {
      bool any = false;
      for (const PlannedTile::Grid& g : t.grids) any = any || g.active;
      const uint64_t span = static_cast<uint64_t>(kCullNodeVoxels[t.level] / kCullNodeVoxels[kCullLevels - 1]);
      if (any) active += span * span * span;
    }
    return active;
  }

  /// Attaches the planned tiles and the leaves in slot order (deterministic), then collapses
  /// constant regions to tiles.
  BakeResult assemble(LeafSlots& slots, uint64_t leaves, const std::vector<PlannedTile>& tiles,
                      const BakeOptions& options) const {
    BakeResult result;
    const auto transform = domainTransform(mDomain);
    for (size_t g = 0; g < mRecipe.grids.size(); ++g) {
      const GridSpec& spec = mRecipe.grids[g];
      openvdb::GridBase::Ptr grid;
      if (spec.kind == GridKind::kScalar) {
        auto fg = openvdb::FloatGrid::create(0.0f);
        auto& tree = fg->tree();
        for (const PlannedTile& t : tiles)
          if (t.grids[g].active) tree.addTile(tileLevel(t), tileOrigin(t), static_cast<float>(t.grids[g].value[0]), true);
        for (uint64_t i = 0; i < leaves; ++i)
          if (auto& leaf = slots.scalar[g * leaves + i]) tree.addLeaf(leaf.release());
        openvdb::tools::prune(tree);
        fg->setSaveFloatAsHalf(options.half || mRecipe.half);
        grid = fg;
      } else {
        auto cg = openvdb::Vec3SGrid::create(openvdb::Vec3s(0.0f));
        auto& tree = cg->tree();
        for (const PlannedTile& t : tiles)
          if (t.grids[g].active) tree.addTile(tileLevel(t), tileOrigin(t), tileColor(spec, t.grids[g]), true);
        for (uint64_t i = 0; i < leaves; ++i)
          if (auto& leaf = slots.color[g * leaves + i]) tree.addLeaf(leaf.release());
        openvdb::tools::prune(tree);
        cg->setSaveFloatAsHalf(options.half || mRecipe.half);
        grid = cg;
      }
      // Class and vector type as the grid-type table says (recipe/grid_types.h); unset stays unset.
      const GridType& type = *findGridType(spec.name);
      if (!type.gridClass.empty()) grid->setGridClass(openvdb::GridBase::stringToGridClass(type.gridClass));
      if (!type.vectorType.empty()) grid->setVectorType(openvdb::GridBase::stringToVecType(type.vectorType));
      grid->setName(spec.name);
      grid->setTransform(transform->copy());
      result.grids.push_back(grid);
    }
    return result;
  }

  /// OpenVDB's level of a planned tile: 1 for a leaf-sized tile, 2 for 128^3, 3 for a 4096^3
  /// tile in the root.
  static openvdb::Index tileLevel(const PlannedTile& t) { return static_cast<openvdb::Index>(kCullLevels - t.level); }
  static openvdb::Coord tileOrigin(const PlannedTile& t) {
    return openvdb::Coord(static_cast<int>(t.origin[0]), static_cast<int>(t.origin[1]), static_cast<int>(t.origin[2]));
  }
  /// The value a vec3 grid's voxels would have everywhere in the tile (as the leaf loop makes it).
  static openvdb::Vec3s tileColor(const GridSpec& spec, const PlannedTile::Grid& t) {
    if (spec.kind == GridKind::kColor) {
      const field::Rgb c = spec.ramp.evaluate(static_cast<float>(t.value[0]));
      return openvdb::Vec3s(c[0], c[1], c[2]);
    }
    return openvdb::Vec3s(static_cast<float>(t.value[0]), static_cast<float>(t.value[1]), static_cast<float>(t.value[2]));
  }

  const Recipe& mRecipe;
  const Domain& mDomain;
  int64_t mFrame;
  int64_t mLeafDims[3];
  VoxelRange mRange;  ///< the voxels this bake covers (the domain, or the region)
  Quality mQuality;
  std::vector<int> mGridOrder;
  std::vector<int> mChannelField;     ///< field of each grid channel (vector grids have three)
  std::vector<size_t> mChannelStart;  ///< first channel of each grid
  /// What every block of this frame is evaluated with: its time, band limit and precision, and
  /// for seamless loops the same one loop period earlier.
  /// Indexed by samples per axis k (the band limit depends on it).
  std::vector<field::EvalSettings> mNow, mEarlier;
  bool mRecordRoughness = false;
  bool mPilotsOnly = false;  ///< BakeOptions::pilotCensusStride: pilots and halos only
  mutable std::vector<double> mRoughness;  ///< per slot, when recorded (each slot written by one thread)
  double mLoopPeriod = 0;  ///< > 0 for seamless loops
  double mLoopFade = 0;    ///< weight of the earlier period, (t - t_first) / period
};

}  // namespace

openvdb::math::Transform::Ptr domainTransform(const Domain& domain) {
  auto xf = openvdb::math::Transform::createLinearTransform(domain.voxelSize);
  xf->postTranslate(openvdb::Vec3d(domain.voxelCentre(0, 0), domain.voxelCentre(1, 0), domain.voxelCentre(2, 0)));
  return xf;
}

BakeResult bake(const Recipe& recipe, const BakeOptions& options) {
  Baker baker(recipe, options.frame);
  return baker.run(options);
}

}  // namespace vdbake
