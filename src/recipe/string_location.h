// Maps an offset inside a decoded TOML string back to a line and column of the recipe file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace vdbake {

struct TextPosition {
  uint32_t line = 0;  ///< 1-based; 0 when the string could not be located
  uint32_t column = 0;
};

/// `text` is the whole recipe, (line, column) where the string value starts (its opening
/// quote), `offset` a byte offset into the decoded value. Follows TOML's decoding: basic and
/// literal strings, triple quotes and the newline trimmed after them, escapes (\n, \uXXXX,
/// \UXXXXXXXX), line-ending backslashes, CRLF.
TextPosition locateInTomlString(const std::string& text, uint32_t line, uint32_t column, size_t offset);

}  // namespace vdbake
