#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace vdbake {

/// FNV-1a 64-bit: cheap, stable across platforms; identifies recipe text, not a security hash.
uint64_t fnv1a64(std::string_view data, uint64_t h = 0xcbf29ce484222325ull);
std::string toHex(uint64_t v);
/// Folds the contents of the file at `path` (and its length) into `h`. Returns false when the
/// file cannot be read.
bool fnv1a64File(const std::string& path, uint64_t* h);

}  // namespace vdbake
