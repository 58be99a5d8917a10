// writeLeafBuffersFast (io/fast_leaf_buffers.h) writes the bytes LeafNode::writeBuffers writes,
// for float and vec3 leaves of every shape and compression the .vdb writer meets, and declines
// the rest.
#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <type_traits>

#include <gtest/gtest.h>

#include "io/fast_leaf_buffers.h"

namespace vdbake {
namespace {

using Leaf = openvdb::FloatTree::LeafNodeType;
using VecLeaf = openvdb::Vec3STree::LeafNodeType;
namespace io = openvdb::io;

struct Stream {
  std::ostringstream os;
  Stream(uint32_t compression, const void* background) {
    io::setDataCompression(os, compression);
    io::setGridBackgroundValuePtr(os, background);
  }
};

// A float's value as the leaf's value type: the float itself, or a vec3 of it and two others.
template <typename ValueT>
ValueT valueOf(float v) {
  if constexpr (std::is_same_v<ValueT, float>) {
    return v;
  } else {
    return ValueT(v, -0.5f * v, v * v * 1e-5f);
  }
}

enum class Shape { kFull, kPartialBackground, kPartialMinusZero, kPartialOther, kEmpty, kConstant };

template <typename LeafT>
LeafT makeLeaf(Shape shape, float backgroundValue, unsigned seed) {
  using ValueT = typename LeafT::ValueType;
  const ValueT background = valueOf<ValueT>(backgroundValue);
  LeafT leaf(openvdb::Coord(8 * static_cast<int>(seed), 0, 16), background, false);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> value(-70000.0f, 70000.0f);  // past half's range too
  for (openvdb::Index i = 0; i < LeafT::SIZE; ++i) {
    const bool on = shape == Shape::kFull || shape == Shape::kConstant || (shape != Shape::kEmpty && rng() % 3 != 0);
    const float v = shape == Shape::kConstant ? 0.25f : (rng() % 7 == 0 ? value(rng) * 1e-9f : value(rng));
    if (on) {
      leaf.setValueOn(i, valueOf<ValueT>(v));
    } else {
      const ValueT inactive = shape == Shape::kPartialMinusZero && backgroundValue == 0.0f && i % 2
                                  ? valueOf<ValueT>(-0.0f)
                              : shape == Shape::kPartialOther && i % 5 == 0 ? valueOf<ValueT>(backgroundValue + 1.0f)
                                                                            : background;
      leaf.setValueOff(i, inactive);
    }
  }
  return leaf;
}

template <typename LeafT>
int checkAgainstOpenVdb() {
  using ValueT = typename LeafT::ValueType;
  const uint32_t compressions[] = {io::COMPRESS_NONE, io::COMPRESS_ACTIVE_MASK, io::COMPRESS_BLOSC,
                                   io::COMPRESS_BLOSC | io::COMPRESS_ACTIVE_MASK};
  const Shape shapes[] = {Shape::kFull, Shape::kPartialBackground, Shape::kPartialMinusZero, Shape::kPartialOther,
                          Shape::kConstant};
  int fast = 0;
  for (uint32_t c : compressions)
    for (float backgroundValue : {0.0f, 0.5f})
      for (bool toHalf : {false, true})
        for (Shape shape : shapes)
          for (unsigned seed = 1; seed <= 3; ++seed) {
            const LeafT leaf = makeLeaf<LeafT>(shape, backgroundValue, seed);
            const ValueT background = valueOf<ValueT>(backgroundValue);
            Stream ours(c, &background), theirs(c, &background);
            leaf.writeBuffers(theirs.os, toHalf);
            const bool took = writeLeafBuffersFast(ours.os, leaf, toHalf);
            const std::string what = std::string(openvdb::typeNameAsString<ValueT>()) + ", compression " +
                                     io::compressionToString(c) + ", background " + std::to_string(backgroundValue) +
                                     ", half " + std::to_string(toHalf) + ", shape " +
                                     std::to_string(static_cast<int>(shape));
            // Under active-mask compression, inactive values that are not the background are
            // OpenVDB's to write (selection masks); without it every value is written as is.
            const bool declines = shape == Shape::kPartialOther && (c & io::COMPRESS_ACTIVE_MASK);
            EXPECT_EQ(took, !declines) << what;
            if (!took) {
              EXPECT_TRUE(ours.os.str().empty()) << what;
              continue;
            }
            ++fast;
            EXPECT_EQ(ours.os.str(), theirs.os.str()) << what;
          }
  return fast;
}

TEST(FastLeafBuffers, WritesTheBytesOfLeafNodeWriteBuffers) {
  EXPECT_GT(checkAgainstOpenVdb<Leaf>(), 100);
  EXPECT_GT(checkAgainstOpenVdb<VecLeaf>(), 100);
}

TEST(FastLeafBuffers, LeavesZipAndEmptyLeavesToOpenVdb) {
  const float background = 0.0f;
  const Leaf full = makeLeaf<Leaf>(Shape::kFull, background, 4);
  Stream zip(io::COMPRESS_ZIP | io::COMPRESS_ACTIVE_MASK, &background);
  EXPECT_FALSE(writeLeafBuffersFast(zip.os, full, false));
  const Leaf empty = makeLeaf<Leaf>(Shape::kEmpty, background, 5);
  Stream blosc(io::COMPRESS_BLOSC | io::COMPRESS_ACTIVE_MASK, &background);
  EXPECT_FALSE(writeLeafBuffersFast(blosc.os, empty, true));
  EXPECT_TRUE(zip.os.str().empty() && blosc.os.str().empty());
}

}  // namespace
}  // namespace vdbake
