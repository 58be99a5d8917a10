// Opening a .vdb named on the command line, with the errors a user should see.
#pragma once

#include <string>

#include "io/vdb_file.h"

namespace vdbake::cli {

/// Reads `path`; a missing or unreadable file is bad input (UsageError).
VdbContents openVdbArgument(const std::string& path);

}  // namespace vdbake::cli
