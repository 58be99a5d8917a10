#include "cli/vdb_input.h"

#include <filesystem>

#include "cli/commands.h"

namespace vdbake::cli {

VdbContents openVdbArgument(const std::string& path) {
  if (!std::filesystem::exists(path)) throw UsageError(path + ": no such file");
  return readVdb(path);
}

}  // namespace vdbake::cli
