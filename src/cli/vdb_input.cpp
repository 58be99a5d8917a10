#include "cli/vdb_input.h"

#include <filesystem>

#include "cli/commands.h"

namespace vdbake::cli {

VdbContents openVdbArgument(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw UsageError(path + ": no such file");
  if (!std::filesystem::is_regular_file(path, ec)) throw UsageError(path + ": not a regular file");
  // A damaged or unreadable file propagates as VdbFileError: a broken file, exit 1.
  return readVdb(path);
}

}  // namespace vdbake::cli
