// The codecs a .nvdb may store float grids with, by name (io/nanovdb_writer.h writes them).
// Light: `--nanovdb-codec`'s choices are declared from it without OpenVDB or NanoVDB.
#pragma once

#include <optional>
#include <string>

namespace vdbake {

enum class NanoCodec { kFloat, kFp16, kFp8, kFp4, kFpN };

/// "float", "fp16", "fp8", "fp4", "fpN"; nullopt for any other name.
std::optional<NanoCodec> nanoCodecNamed(const std::string& name);
const char* nanoCodecName(NanoCodec codec);
/// The names, as a message lists them: "float, fp16, fp8, fp4, fpN".
std::string nanoCodecNames();

}  // namespace vdbake
