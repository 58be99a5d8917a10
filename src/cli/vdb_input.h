// Opening a .vdb named on the command line, with the errors a user should see.
#pragma once

#include <string>

#include "io/vdb_file.h"

namespace vdbake::cli {

/// Reads `path`; a missing path or one that is not a regular file is bad input (UsageError), a
/// damaged or unreadable file a broken one (VdbFileError, exit 1).
VdbContents openVdbArgument(const std::string& path);

}  // namespace vdbake::cli
