// A command line passed as data rather than as argv: one line holding a JSON array of strings,
// `["bake", "-", "--recipe-name", "My Text"]`, as `vdbake --standby` reads it from stdin. The
// writer is another program (the Blender add-on), but the reader treats the bytes as hostile:
// the line is bounded, read without consuming a byte past its newline (the rest of the stream
// belongs to the command), and parsed strictly.
#pragma once

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace vdbake {

/// A malformed command line; the message says what and at which byte (1-based).
struct CommandLineError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The arguments of `text`, one JSON array of strings (RFC 8259: UTF-8, the escapes \" \\ \/ \b
/// \f \n \r \t \uXXXX with surrogate pairs, whitespace between tokens) and nothing else: no
/// other value types, no trailing comma, nothing after the `]`. Refused besides what JSON
/// refuses: a NUL (\u0000; an argument cannot hold one) and a lone surrogate. Throws
/// CommandLineError.
std::vector<std::string> parseCommandLine(std::string_view text);

/// Reads one line from the file descriptor `fd` (a pipe), one byte per read(2) so that not a
/// byte after the '\n' is consumed, and returns it without the '\n'. std::nullopt when the
/// stream ends before its first byte. Throws CommandLineError when it ends mid-line or the line
/// exceeds `maxBytes` (it stops reading there), std::system_error when read(2) fails.
std::optional<std::string> readLine(int fd, size_t maxBytes);

}  // namespace vdbake
