// The compressions a .vdb may be written with, by name (io/vdb_compression.h chooses the
// archive flags). Light: `--compression`'s choices are declared from it without OpenVDB.
#pragma once

#include <string>
#include <vector>

namespace vdbake {

enum class VdbCompression { kAuto, kBlosc, kNone };

/// "auto", "blosc", "none".
const char* compressionName(VdbCompression c);
/// The inverse of compressionName; false for any other text.
bool parseCompression(const std::string& text, VdbCompression& out);
/// The compression an option value names (its choices checked); empty is auto.
VdbCompression compressionOf(const std::string& value);
/// Every name, auto first (the default).
std::vector<std::string> compressionNames();

}  // namespace vdbake
