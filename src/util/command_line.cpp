#include "util/command_line.h"

#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <system_error>

namespace vdbake {
namespace {

constexpr int kEnd = -1;

class Parser {
 public:
  explicit Parser(std::string_view text) : mText(text) {}

  std::vector<std::string> arguments() {
    skipSpace();
    if (peek() != '[') fail("expected [: a command line is a JSON array of strings, e.g. [\"bake\", \"marble.toml\"]");
    ++mPos;
    std::vector<std::string> args;
    skipSpace();
    if (peek() == ']') {
      ++mPos;
    } else {
      for (;;) {
        skipSpace();
        if (peek() != '"') fail("expected a string (every argument is a JSON string)");
        args.push_back(string());
        skipSpace();
        const int c = peek();
        ++mPos;
        if (c == ']') break;
        if (c != ',') { --mPos; fail("expected , or ] after an argument"); }
      }
    }
    skipSpace();
    if (peek() != kEnd) fail("expected the end of the line after the closing ]");
    return args;
  }

 private:
  int peek() const { return mPos < mText.size() ? static_cast<unsigned char>(mText[mPos]) : kEnd; }

  void skipSpace() {
    while (peek() == ' ' || peek() == '\t' || peek() == '\r') ++mPos;
  }

  /// `what` at the current byte, e.g. "byte 7: expected a string, found `x`".
  [[noreturn]] void fail(const std::string& what) const {
    const int c = peek();
    std::string found;
    if (c == kEnd) {
      found = "the end of the line";
    } else if (c > 0x20 && c < 0x7f) {
      found = std::string("`") + static_cast<char>(c) + "`";
    } else {
      char hex[16];
      std::snprintf(hex, sizeof hex, "byte 0x%02x", c);
      found = hex;
    }
    throw CommandLineError("command line byte " + std::to_string(mPos + 1) + ": " + what + ", found " + found);
  }

  /// The string starting at the opening quote under mPos; leaves mPos after its closing quote.
  std::string string() {
    ++mPos;
    std::string out;
    for (;;) {
      const int c = peek();
      if (c == kEnd) fail("unterminated string");
      if (c == '"') {
        ++mPos;
        return out;
      }
      if (c == '\\') {
        escape(out);
      } else if (c < 0x20) {
        fail("a control character in a string (JSON needs it escaped)");
      } else if (c < 0x80) {
        out += static_cast<char>(c);
        ++mPos;
      } else {
        utf8(out);
      }
    }
  }

  void escape(std::string& out) {
    ++mPos;
    const int c = peek();
    const char* const simple = "\"\"\\\\//b\bf\fn\nr\rt\t";
    for (const char* p = simple; *p; p += 2) {
      if (c == *p) {
        out += p[1];
        ++mPos;
        return;
      }
    }
    if (c != 'u') fail("an unknown escape (JSON knows \\\" \\\\ \\/ \\b \\f \\n \\r \\t \\uXXXX)");
    ++mPos;
    uint32_t code = hex4();
    if (code >= 0xdc00 && code <= 0xdfff) fail("a low surrogate without a high one before it");
    if (code >= 0xd800 && code <= 0xdbff) {
      if (peek() != '\\' || mPos + 1 >= mText.size() || mText[mPos + 1] != 'u') fail("a high surrogate without \\u and a low one after it");
      mPos += 2;
      const uint32_t low = hex4();
      if (low < 0xdc00 || low > 0xdfff) fail("a high surrogate not followed by a low one");
      code = 0x10000 + ((code - 0xd800) << 10) + (low - 0xdc00);
    }
    if (code == 0) fail("\\u0000: an argument cannot hold a NUL byte");
    appendUtf8(out, code);
  }

  /// Four hex digits (the XXXX of \uXXXX).
  uint32_t hex4() {
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) {
      const int c = peek();
      int d;
      if (c >= '0' && c <= '9') d = c - '0';
      else if (c >= 'a' && c <= 'f') d = c - 'a' + 10;
      else if (c >= 'A' && c <= 'F') d = c - 'A' + 10;
      else fail("expected four hex digits after \\u");
      v = v * 16 + static_cast<uint32_t>(d);
      ++mPos;
    }
    return v;
  }

  static void appendUtf8(std::string& out, uint32_t code) {
    if (code < 0x80) {
      out += static_cast<char>(code);
    } else if (code < 0x800) {
      out += static_cast<char>(0xc0 | (code >> 6));
      out += static_cast<char>(0x80 | (code & 0x3f));
    } else if (code < 0x10000) {
      out += static_cast<char>(0xe0 | (code >> 12));
      out += static_cast<char>(0x80 | ((code >> 6) & 0x3f));
      out += static_cast<char>(0x80 | (code & 0x3f));
    } else {
      out += static_cast<char>(0xf0 | (code >> 18));
      out += static_cast<char>(0x80 | ((code >> 12) & 0x3f));
      out += static_cast<char>(0x80 | ((code >> 6) & 0x3f));
      out += static_cast<char>(0x80 | (code & 0x3f));
    }
  }

  /// One well-formed UTF-8 sequence (Unicode 3.9, table 3-7: no overlong forms, no surrogates,
  /// nothing above U+10FFFF), copied as it is.
  void utf8(std::string& out) {
    const int lead = peek();
    int continuation;
    int lo = 0x80, hi = 0xbf;  // the allowed range of the second byte
    if (lead >= 0xc2 && lead <= 0xdf) continuation = 1;
    else if (lead == 0xe0) continuation = 2, lo = 0xa0;
    else if (lead == 0xed) continuation = 2, hi = 0x9f;
    else if (lead >= 0xe1 && lead <= 0xef) continuation = 2;
    else if (lead == 0xf0) continuation = 3, lo = 0x90;
    else if (lead == 0xf4) continuation = 3, hi = 0x8f;
    else if (lead >= 0xf1 && lead <= 0xf3) continuation = 3;
    else fail("not UTF-8");
    const size_t start = mPos++;
    for (int i = 0; i < continuation; ++i) {
      const int c = peek();
      if (c < (i == 0 ? lo : 0x80) || c > (i == 0 ? hi : 0xbf)) fail("not UTF-8");
      ++mPos;
    }
    out.append(mText.substr(start, mPos - start));
  }

  std::string_view mText;
  size_t mPos = 0;
};

}  // namespace

std::vector<std::string> parseCommandLine(std::string_view text) { return Parser(text).arguments(); }

std::optional<std::string> readLine(int fd, size_t maxBytes) {
  std::string line;
  for (;;) {
    char c;
    const ssize_t n = ::read(fd, &c, 1);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::system_error(errno, std::generic_category(), "cannot read the command line");
    }
    if (n == 0) {
      if (line.empty()) return std::nullopt;
      throw CommandLineError("the input ended after " + std::to_string(line.size()) + " bytes, before the command line's newline");
    }
    if (c == '\n') return line;
    if (line.size() == maxBytes)
      throw CommandLineError("the command line is longer than " + std::to_string(maxBytes) + " bytes");
    line += c;
  }
}

}  // namespace vdbake
