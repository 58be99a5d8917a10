#include "recipe/string_location.h"

#include <cstdlib>

namespace vdbake {
namespace {

size_t utf8Length(unsigned long codepoint) {
  return codepoint < 0x80 ? 1 : codepoint < 0x800 ? 2 : codepoint < 0x10000 ? 3 : 4;
}

bool isTomlSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

}  // namespace

TextPosition locateInTomlString(const std::string& text, uint32_t line, uint32_t column, size_t offset) {
  if (line == 0) return {};
  size_t i = 0;
  for (uint32_t l = 1; l < line; ++l) {
    i = text.find('\n', i);
    if (i == std::string::npos) return {};
    ++i;
  }
  i += column - 1;
  if (i >= text.size() || (text[i] != '"' && text[i] != '\'')) return {};
  const bool literal = text[i] == '\'';
  const bool triple = text.compare(i, 3, literal ? "'''" : "\"\"\"") == 0;
  i += triple ? 3 : 1;
  if (triple && text.compare(i, 2, "\r\n") == 0) i += 2;
  else if (triple && i < text.size() && text[i] == '\n') ++i;

  for (size_t decoded = 0; decoded < offset && i < text.size();) {
    const char c = text[i];
    if (!literal && c == '\\' && i + 1 < text.size()) {
      const char n = text[i + 1];
      if (n == 'u' || n == 'U') {
        const size_t digits = n == 'u' ? 4 : 8;
        decoded += utf8Length(std::strtoul(text.substr(i + 2, digits).c_str(), nullptr, 16));
        i += 2 + digits;
      } else if (isTomlSpace(n)) {  // line-ending backslash: it and the whitespace after vanish
        ++i;
        while (i < text.size() && isTomlSpace(text[i])) ++i;
      } else {
        decoded += 1;
        i += 2;
      }
    } else if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') {
      decoded += 1;
      i += 2;
    } else {
      decoded += 1;
      i += 1;
    }
  }
  // A line-ending backslash right at the offset decodes to nothing: the character is after it.
  while (!literal && i + 1 < text.size() && text[i] == '\\' && isTomlSpace(text[i + 1])) {
    ++i;
    while (i < text.size() && isTomlSpace(text[i])) ++i;
  }
  TextPosition pos{1, 1};
  for (size_t k = 0; k < i && k < text.size(); ++k) {
    if (text[k] == '\n') {
      ++pos.line;
      pos.column = 1;
    } else if (text[k] != '\r') {
      ++pos.column;
    }
  }
  return pos;
}

}  // namespace vdbake
