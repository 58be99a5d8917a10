// `vdbake --standby`: a vdbake started before its command is known. It loads its OpenVDB module
// (cli/openvdb_module.h) and libraries and runs their static initialisation (about 80 ms, most
// of it the dynamic loader binding Debian's libopenvdb's 65 k symbols), then blocks until one
// command line arrives on stdin and runs it exactly as if it had been given as arguments: the
// same parser, dispatch, exit codes and signal handling; the rest of stdin is that command's
// stdin. The Blender add-on keeps one ready so that a live preview's bake does not wait for
// vdbake to start.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace vdbake::cli {

/// For `vdbake --help`.
extern const char kStandbyHelp[];

/// True for `vdbake --standby` alone; UsageError for --standby followed by anything (the
/// command comes on stdin, not after it).
bool isStandby(int argc, char** argv);

/// Blocks until the command line arrives on stdin (fd 0) and returns its arguments (argv
/// without the program name), having consumed nothing after its newline. std::nullopt when
/// stdin ends first (the standby was closed unused). Throws vdbake::CommandLineError for a
/// malformed line, std::system_error when stdin cannot be read.
std::optional<std::vector<std::string>> readStandbyCommand();

}  // namespace vdbake::cli
