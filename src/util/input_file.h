// Input files that cannot hang or flood vdbake: a recipe, mesh or level-set path that is a
// FIFO, a device or a directory is refused before it is opened (a FIFO would block the open
// until a writer appears, /dev/zero would be read forever), and a file larger than the reader
// allows is refused before it is read.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace vdbake {

/// What `path` names when it is not a regular file (after symlinks): "a directory", "a FIFO
/// (named pipe)", "a character device", "a block device" or "a socket"; "" for a regular file
/// or when it does not exist (opening it then says why). stat() never blocks.
std::string nonRegularFileKind(const std::string& path);

/// Why a file could not be read, e.g. "No such file or directory", "it is a directory, not a
/// file", "it is 52428800 bytes; at most 16777216 are read".
struct InputFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The whole of the regular file `path`, at most `maxBytes` of it. Never opens a FIFO or device
/// and never blocks. Throws InputFileError.
std::string readRegularFile(const std::string& path, size_t maxBytes);

}  // namespace vdbake
