#include "cli/vdb_input.h"

#include <filesystem>

#include "cli/commands.h"

namespace vdbake::cli {

VdbContents openVdbArgument(const std::string& path) {
  if (!std::filesystem::exists(path)) throw UsageError(path + ": no such file");
  try {
    return readVdb(path);
  } catch (const std::runtime_error& e) {
    // The file the user named is not a readable VDB: bad input, not a failure of ours.
    throw UsageError(e.what());
  }
}

}  // namespace vdbake::cli
