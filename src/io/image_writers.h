// Image files for slice previews, written atomically through the checked write layer.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/slice.h"

namespace vdbake {

class AtomicFile;

/// Float EXR (ZIP compressed, 32-bit float channels). Throws std::runtime_error on failure.
void writeExr(const std::string& path, const SliceImage& image);
/// 8-bit RGB PNG. Throws std::runtime_error on failure.
void writePng(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb);
/// The same into a staged file (part of an OutputSet); the caller commits.
void writeExr(AtomicFile& out, const SliceImage& image);
void writePng(AtomicFile& out, int width, int height, const std::vector<uint8_t>& rgb);

}  // namespace vdbake
