#include "cli/nanovdb_option.h"

#include "job/bake_request.h"

namespace vdbake::cli {

void addNanoCodecOption(CLI::App& cmd, std::string& value) {
  // Checked by job::requestedNanoCodec, not CLI11: the message names every codec on one line.
  cmd.add_option("--nanovdb-codec", value, job::bakeOption("nanovdb_codec").help);
}

}  // namespace vdbake::cli
