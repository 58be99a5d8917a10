#include "cli/compression_option.h"

#include "job/bake_request.h"

namespace vdbake::cli {

void addCompressionOption(CLI::App& cmd, std::string& value) {
  // The bake option's declaration: merge writes what a bake would.
  const job::BakeOption& o = job::bakeOption("compression");
  cmd.add_option(o.flag, value, o.help)->check(CLI::IsMember(o.choices()));
}

}  // namespace vdbake::cli
