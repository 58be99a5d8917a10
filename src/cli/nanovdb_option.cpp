#include "cli/nanovdb_option.h"

#include "cli/commands.h"

namespace vdbake::cli {

void addNanoCodecOption(CLI::App& cmd, std::string& value) {
  // Checked by nanoCodecOption, not CLI11: the message names every codec on one line.
  cmd.add_option("--nanovdb-codec", value,
                 "How the .nvdb stores float grids: float (default: the .vdb's values), fp16, fp8, fp4 (bits per voxel "
                 "between each leaf's minimum and maximum) or fpN (the fewest bits the --target-error budget allows); "
                 "vector and color grids stay float");
}

NanoCodec nanoCodecOption(const std::string& value) {
  if (value.empty()) return NanoCodec::kFloat;
  if (const auto c = nanoCodecNamed(value)) return *c;
  throw UsageError("--nanovdb-codec " + value + ": no such codec; the codecs are " + nanoCodecNames());
}

}  // namespace vdbake::cli
