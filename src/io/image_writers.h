// Image files for slice previews, written atomically.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/slice.h"

namespace vdbake {

/// Float EXR (ZIP compressed, 32-bit float channels). Throws std::runtime_error on failure.
void writeExr(const std::string& path, const SliceImage& image);
/// 8-bit RGB PNG. Throws std::runtime_error on failure.
void writePng(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb);

}  // namespace vdbake
