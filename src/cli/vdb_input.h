// Opening a .vdb named on the command line, with the errors a user should see.
#pragma once

#include <string>

#include "io/vdb_file.h"

namespace vdbake::cli {

/// Reads `path`; a missing file is bad input (UsageError), an unreadable one a runtime error.
VdbContents openVdbArgument(const std::string& path);

}  // namespace vdbake::cli
