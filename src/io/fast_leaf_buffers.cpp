#include "io/fast_leaf_buffers.h"

#include <cstdint>

#include "noise/half_float.h"

namespace vdbake {
namespace {

/// Floats per value: 1 for a float leaf, 3 for a vec3 leaf (OpenVDB stores a Vec3<half> as its
/// three halves in order, and Blosc shuffles by the whole value's size).
template <typename ValueT>
constexpr size_t kComponents = sizeof(ValueT) / sizeof(float);

template <typename LeafT>
bool writeFast(std::ostream& os, const LeafT& leaf, bool toHalf) {
  using ValueT = typename LeafT::ValueType;
  constexpr size_t kC = kComponents<ValueT>;
  namespace io = openvdb::io;
  const uint32_t compression = io::getDataCompression(os);
  const auto& mask = leaf.valueMask();
  if (leaf.buffer().isOutOfCore() || (compression & io::COMPRESS_ZIP) || mask.isOff()) return false;

  const ValueT* values = leaf.buffer().data();
  alignas(64) ValueT active[LeafT::SIZE];
  size_t count = LeafT::SIZE;
  int8_t metadata = io::NO_MASK_AND_ALL_VALS;  // without active-mask compression: every value
  if (compression & io::COMPRESS_ACTIVE_MASK) {
    // io::MaskCompress: with every inactive value equal to the background (or none inactive),
    // only the active values are written, in voxel order, and no selection mask.
    ValueT background = openvdb::zeroVal<ValueT>();
    if (const void* bg = io::getGridBackgroundValuePtr(os)) background = *static_cast<const ValueT*>(bg);
    metadata = io::NO_MASK_OR_INACTIVE_VALS;
    if (!mask.isOn()) {
      count = 0;
      for (uint32_t w = 0; w < LeafT::NodeMaskType::WORD_COUNT; ++w) {
        const uint64_t on = mask.template getWord<uint64_t>(w);
        for (uint64_t off = ~on; off; off &= off - 1)
          if (!openvdb::math::isExactlyEqual(values[w * 64 + __builtin_ctzll(off)], background)) return false;
        for (uint64_t bits = on; bits; bits &= bits - 1) active[count++] = values[w * 64 + __builtin_ctzll(bits)];
      }
      values = active;
    }
  }

  leaf.valueMask().save(os);
  os.write(reinterpret_cast<const char*>(&metadata), 1);
  // io::HalfWriter / io::writeData: the values (as halves), Blosc-compressed when asked.
  alignas(64) uint16_t halves[LeafT::SIZE * kC];
  const char* bytes = reinterpret_cast<const char*>(values);
  size_t valueSize = sizeof(ValueT);
  if (toHalf) {
    noise::floatToHalf(reinterpret_cast<const float*>(values), halves, count * kC);
    bytes = reinterpret_cast<const char*>(halves);
    valueSize = kC * sizeof(uint16_t);
  }
  if (compression & io::COMPRESS_BLOSC) {
    io::bloscToStream(os, bytes, valueSize, count);
  } else {
    os.write(bytes, static_cast<std::streamsize>(valueSize * count));
  }
  return true;
}

}  // namespace

bool writeLeafBuffersFast(std::ostream& os, const openvdb::FloatTree::LeafNodeType& leaf, bool toHalf) {
  return writeFast(os, leaf, toHalf);
}

bool writeLeafBuffersFast(std::ostream& os, const openvdb::Vec3STree::LeafNodeType& leaf, bool toHalf) {
  static_assert(sizeof(openvdb::Vec3s) == 3 * sizeof(float) &&
                sizeof(openvdb::math::Vec3<openvdb::math::half>) == 3 * sizeof(uint16_t));
  return writeFast(os, leaf, toHalf);
}

}  // namespace vdbake
