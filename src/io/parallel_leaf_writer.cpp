#include "io/parallel_leaf_writer.h"

#include <algorithm>
#include <ostream>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include "io/fast_leaf_buffers.h"

namespace vdbake {
namespace {

// Memory: the pipeline holds at most kTokensPerThread × threads chunks (capped at kMaxTokens),
// each about kChunkBytes of leaf values before compression, so the writer's peak is at most
// kMaxTokens × kChunkBytes (16 MiB, compressed strings are never larger than raw plus a small
// header; the slots keep that capacity until the grid is written) on top of the grids — inside
// the memory rule's 64 MiB allowance. A chunk of many leaves keeps the per-task overhead (a
// stream, a string) small next to the Blosc work.
constexpr size_t kChunkBytes = 256 * 1024;
constexpr size_t kTokensPerThread = 4;
constexpr size_t kMaxTokens = 64;

// Float and vec3 leaves (densities, temperatures, flames, colors, velocities: a bake's bytes)
// take the fast path where it gives OpenVDB's bytes; everything else is OpenVDB's writeBuffers.
template <typename LeafT>
void writeLeafBuffers(std::ostream& os, const LeafT& leaf, bool toHalf) {
  if constexpr (std::is_same_v<LeafT, openvdb::FloatTree::LeafNodeType> ||
                std::is_same_v<LeafT, openvdb::Vec3STree::LeafNodeType>)
    if (writeLeafBuffersFast(os, leaf, toHalf)) return;
  leaf.writeBuffers(os, toHalf);
}

/// A stream buffer that appends to a string it does not own. The chunk slots below keep their
/// strings' capacity from chunk to chunk: a fresh std::ostringstream per chunk grew by
/// reallocation and freed its memory each time, and on 2 threads the page faults and TLB
/// shootdowns of that churn made the uncompressed write 3x slower than on 1 (bench_nodes
/// write/fbm8/256/parallel-none, AMD EPYC VM: 178 ms against 54 ms).
class AppendBuf final : public std::streambuf {
 public:
  explicit AppendBuf(std::string& out) : mOut(out) {}

 protected:
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    mOut.append(s, static_cast<size_t>(n));
    return n;
  }
  int_type overflow(int_type c) override {
    if (!traits_type::eq_int_type(c, traits_type::eof())) mOut.push_back(traits_type::to_char_type(c));
    return traits_type::not_eof(c);
  }

 private:
  std::string& mOut;
};

template <typename TreeT>
void writeLeafBuffersInParallel(std::ostream& os, const TreeT& tree, bool toHalf) {
  using LeafT = typename TreeT::LeafNodeType;
  // The leaf iterator visits leaves in the order RootNode/InternalNode::writeBuffers does
  // (root table order, then child-mask order at each level); the byte-identity test holds it.
  std::vector<const LeafT*> leaves;
  leaves.reserve(tree.leafCount());
  for (auto it = tree.cbeginLeaf(); it; ++it) leaves.push_back(it.getLeaf());
  if (leaves.empty()) return;

  // Every chunk stream copies its OpenVDB state (iword/pword: compression, background pointer,
  // stream metadata; and the exception mask) from this prototype, never from `os`, which the
  // output stage writes meanwhile. The pointed-to StreamMetadata and background are only read
  // while buffers are written for these single-pass grid types.
  std::ostringstream prototype;
  prototype.copyfmt(os);

  const size_t perChunk = std::max<size_t>(1, kChunkBytes / sizeof(typename LeafT::ValueType) / LeafT::SIZE);
  const size_t chunks = (leaves.size() + perChunk - 1) / perChunk;
  const size_t threads = static_cast<size_t>(std::max(1, tbb::this_task_arena::max_concurrency()));
  const size_t tokens = std::min(kMaxTokens, kTokensPerThread * threads);

  // The chunks' bytes live in `slots`, not in the pipeline's tokens: when the output stage throws
  // (a failed write), TBB cancels the pipeline without destroying the objects in flight, and a
  // token that owned its string would leak it (LeakSanitizer found this on the fault tests).
  // At most `tokens` chunks are in flight and the stages at both ends are serial and in order,
  // so the live chunks are consecutive and chunk % tokens names a slot no other live chunk has.
  std::vector<std::string> slots(tokens);
  size_t next = 0;
  tbb::parallel_pipeline(
      tokens,
      tbb::make_filter<void, size_t>(tbb::filter_mode::serial_in_order,
                                     [&](tbb::flow_control& fc) -> size_t {
                                       if (next == chunks) {
                                         fc.stop();
                                         return 0;
                                       }
                                       return next++;
                                     }) &
          tbb::make_filter<size_t, size_t>(tbb::filter_mode::parallel,
                                           [&](size_t chunk) {
                                             std::string& slot = slots[chunk % tokens];
                                             slot.clear();
                                             AppendBuf buf(slot);
                                             std::ostream bytes(&buf);
                                             bytes.copyfmt(prototype);
                                             const size_t end = std::min(leaves.size(), (chunk + 1) * perChunk);
                                             for (size_t i = chunk * perChunk; i < end; ++i)
                                               writeLeafBuffers(bytes, *leaves[i], toHalf);
                                             return chunk;
                                           }) &
          tbb::make_filter<size_t, void>(tbb::filter_mode::serial_in_order, [&](size_t chunk) {
            // The real stream: the checked write layer below it (and its fault injection)
            // sees these writes exactly as it saw OpenVDB's own.
            const std::string& bytes = slots[chunk % tokens];
            os.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
          }));
}

template <typename TreeT>
class ParallelWriteGrid final : public openvdb::Grid<TreeT> {
 public:
  explicit ParallelWriteGrid(openvdb::Grid<TreeT>& grid) : openvdb::Grid<TreeT>(grid, openvdb::ShallowCopy()) {}
  void writeBuffers(std::ostream& os) const override {
    writeLeafBuffersInParallel(os, this->tree(), this->saveFloatAsHalf());
  }
};

template <typename GridT>
bool wrapAs(const openvdb::GridBase::Ptr& grid, openvdb::GridPtrVec& out) {
  // Point grids write their buffers in several passes through the stream metadata; they keep
  // OpenVDB's serial path.
  static_assert(!openvdb::HasMultiPassIO<GridT>::value, "single-pass buffer writes only");
  if (!grid->isType<GridT>()) return false;
  out.push_back(std::make_shared<ParallelWriteGrid<typename GridT::TreeType>>(static_cast<GridT&>(*grid)));
  return true;
}

}  // namespace

openvdb::GridPtrVec withParallelLeafWrites(const openvdb::GridPtrVec& grids) {
  openvdb::GridPtrVec out;
  out.reserve(grids.size());
  for (const auto& g : grids) {
    if (!g) {
      out.push_back(g);
      continue;
    }
    if (wrapAs<openvdb::FloatGrid>(g, out) || wrapAs<openvdb::DoubleGrid>(g, out) ||
        wrapAs<openvdb::Vec3SGrid>(g, out) || wrapAs<openvdb::Vec3DGrid>(g, out) ||
        wrapAs<openvdb::Int32Grid>(g, out))
      continue;
    out.push_back(g);
  }
  return out;
}

}  // namespace vdbake
