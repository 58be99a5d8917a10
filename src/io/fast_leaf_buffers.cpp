#include "io/fast_leaf_buffers.h"

#include <cstdint>

#include "noise/half_float.h"

namespace vdbake {

bool writeLeafBuffersFast(std::ostream& os, const openvdb::FloatTree::LeafNodeType& leaf, bool toHalf) {
  using LeafT = openvdb::FloatTree::LeafNodeType;
  namespace io = openvdb::io;
  const uint32_t compression = io::getDataCompression(os);
  const auto& mask = leaf.valueMask();
  if (leaf.buffer().isOutOfCore() || (compression & io::COMPRESS_ZIP) || mask.isOff()) return false;

  const float* values = leaf.buffer().data();
  alignas(64) float active[LeafT::SIZE];
  size_t count = LeafT::SIZE;
  int8_t metadata = io::NO_MASK_AND_ALL_VALS;  // without active-mask compression: every value
  if (compression & io::COMPRESS_ACTIVE_MASK) {
    // io::MaskCompress: with every inactive value equal to the background (or none inactive),
    // only the active values are written, in voxel order, and no selection mask.
    float background = 0.0f;
    if (const void* bg = io::getGridBackgroundValuePtr(os)) background = *static_cast<const float*>(bg);
    metadata = io::NO_MASK_OR_INACTIVE_VALS;
    if (!mask.isOn()) {
      count = 0;
      for (uint32_t w = 0; w < LeafT::NodeMaskType::WORD_COUNT; ++w) {
        const uint64_t on = mask.getWord<uint64_t>(w);
        for (uint64_t off = ~on; off; off &= off - 1)
          if (!(values[w * 64 + __builtin_ctzll(off)] == background)) return false;  // MaskCompress::eq
        for (uint64_t bits = on; bits; bits &= bits - 1) active[count++] = values[w * 64 + __builtin_ctzll(bits)];
      }
      values = active;
    }
  }

  leaf.valueMask().save(os);
  os.write(reinterpret_cast<const char*>(&metadata), 1);
  // io::HalfWriter / io::writeData: the values (as halves), Blosc-compressed when asked.
  alignas(64) uint16_t halves[LeafT::SIZE];
  const char* bytes = reinterpret_cast<const char*>(values);
  size_t valueSize = sizeof(float);
  if (toHalf) {
    noise::floatToHalf(values, halves, count);
    bytes = reinterpret_cast<const char*>(halves);
    valueSize = sizeof(uint16_t);
  }
  if (compression & io::COMPRESS_BLOSC) {
    io::bloscToStream(os, bytes, valueSize, count);
  } else {
    os.write(bytes, static_cast<std::streamsize>(valueSize * count));
  }
  return true;
}

}  // namespace vdbake
