#include "recipe/toml_depth.h"

#include <string>
#include <vector>

namespace vdbake {
namespace {

bool isBareKeyChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
         c == '+';  // '+' only so exponents (1e+5) stay inside one run, like the rest of a number
}

class Scanner {
 public:
  Scanner(std::string_view text, size_t limit) : mText(text), mLimit(limit) {}

  /// Offset of the first place nesting exceeds the limit, or npos.
  size_t run() {
    while (mPos < mText.size()) {
      const char c = mText[mPos];
      if (c == '\n') {
        newline();
        ++mPos;
      } else if (c == ' ' || c == '\t' || c == '\r') {
        ++mPos;
      } else if (c == '#') {
        while (mPos < mText.size() && mText[mPos] != '\n') ++mPos;
      } else if (c == '[' && mLineStart && mContainers.empty()) {
        if (header()) return mError;
      } else if (step(c)) {
        return mError;
      }
    }
    return std::string_view::npos;
  }

 private:
  /// The depth keys have here: inside the innermost open inline value, else under the header.
  size_t base() const { return mContainers.empty() ? mHeaderDepth : mContainers.back().depth; }
  bool inArray() const { return !mContainers.empty() && mContainers.back().array; }

  void newline() {
    mLineStart = true;
    mSegments = 0;
    mAfterEquals = false;
  }

  bool fail(size_t at) {
    mError = at;
    return true;
  }

  /// One character of a key or value; true when the limit is exceeded.
  bool step(char c) {
    mLineStart = false;
    if (c == '"' || c == '\'') {
      const size_t at = mPos;
      skipString();
      return startOrContinueRun(at);
    }
    if (isBareKeyChar(c)) {
      const size_t at = mPos;
      while (mPos < mText.size() && isBareKeyChar(mText[mPos])) ++mPos;
      return startOrContinueRun(at);
    }
    ++mPos;
    if (c == '.') {
      mDotPending = true;  // the next segment of the run counts one level more
      return false;
    }
    const bool afterEquals = mAfterEquals;
    mAfterEquals = false;
    const size_t keySegments = afterEquals ? mKeySegments : 0;
    mSegments = 0;
    mDotPending = false;
    switch (c) {
      case '=':
        mKeySegments = mKeySegmentsOfRun;
        mAfterEquals = true;
        return false;
      case '{': {
        const size_t depth = base() + keySegments + (afterEquals ? 0 : 1);
        mContainers.push_back({depth, false});
        return depth > mLimit && fail(mPos - 1);
      }
      case '[': {
        const size_t depth = base() + keySegments + 1;
        mContainers.push_back({depth, true});
        return depth > mLimit && fail(mPos - 1);
      }
      case '}':
      case ']':
        if (!mContainers.empty()) mContainers.pop_back();
        return false;
      default:  // ',' and anything TOML does not allow here
        return false;
    }
  }

  /// A bare or quoted segment at `at`: the first of a run, or the next after a dot.
  bool startOrContinueRun(size_t at) {
    if (mSegments == 0 || mDotPending) ++mSegments;
    mDotPending = false;
    mKeySegmentsOfRun = mSegments;
    if (mAfterEquals || inArray()) {
      // A value (a number or string) after `=` or in an array: not a key.
      mAfterEquals = false;
      mSegments = 0;
      return false;
    }
    return base() + mSegments > mLimit && fail(at);
  }

  /// `[a.b]` or `[[a.b]]` at the start of a line: the depth of the keys that follow.
  bool header() {
    ++mPos;
    bool arrayOfTables = false;
    if (mPos < mText.size() && mText[mPos] == '[') {
      arrayOfTables = true;
      ++mPos;
    }
    size_t segments = 0;
    bool dot = true;
    while (mPos < mText.size() && mText[mPos] != ']' && mText[mPos] != '\n') {
      const char c = mText[mPos];
      const size_t at = mPos;
      if (c == '.') {
        dot = true;
        ++mPos;
        continue;
      }
      if (c == '"' || c == '\'') skipString();
      else if (isBareKeyChar(c)) while (mPos < mText.size() && isBareKeyChar(mText[mPos])) ++mPos;
      else {
        ++mPos;  // whitespace, or a syntax error for toml++ to report
        continue;
      }
      if (dot) ++segments;
      dot = false;
      if (segments + (arrayOfTables ? 1 : 0) > mLimit) return fail(at);
    }
    while (mPos < mText.size() && mText[mPos] == ']') ++mPos;
    mHeaderDepth = segments + (arrayOfTables ? 1 : 0);
    mLineStart = false;
    return false;
  }

  /// Moves past the string starting at mPos (basic or literal, single or triple quoted).
  void skipString() {
    const char quote = mText[mPos];
    const bool triple = mText.compare(mPos, 3, std::string(3, quote)) == 0;
    mPos += triple ? 3 : 1;
    while (mPos < mText.size()) {
      const char c = mText[mPos];
      if (c == '\\' && quote == '"') {
        mPos += 2;
        continue;
      }
      if (c == '\n' && !triple) return;  // unterminated: toml++ reports it
      if (c == quote && (!triple || mText.compare(mPos, 3, std::string(3, quote)) == 0)) {
        mPos += triple ? 3 : 1;
        // A triple-quoted string may end in one or two quotes of its own before the delimiter.
        for (int extra = 0; triple && extra < 2 && mPos < mText.size() && mText[mPos] == quote; ++extra) ++mPos;
        return;
      }
      ++mPos;
    }
  }

  std::string_view mText;
  size_t mLimit;
  size_t mPos = 0;
  size_t mError = std::string_view::npos;
  bool mLineStart = true;
  size_t mHeaderDepth = 0;
  struct Container {
    size_t depth;  ///< of the keys or elements inside
    bool array;
  };
  std::vector<Container> mContainers;  ///< each open `{` / `[` around the current position
  size_t mSegments = 0;             ///< segments of the current dotted run
  size_t mKeySegmentsOfRun = 0;
  size_t mKeySegments = 0;  ///< segments of the key before the last `=`
  bool mDotPending = false;
  bool mAfterEquals = false;
};

}  // namespace

TextPosition findTomlNestingBeyond(std::string_view text, size_t limit) {
  const size_t at = Scanner(text, limit).run();
  TextPosition p;
  if (at == std::string_view::npos) return p;
  p.line = 1;
  size_t lineStart = 0;
  for (size_t i = 0; i < at; ++i)
    if (text[i] == '\n') {
      ++p.line;
      lineStart = i + 1;
    }
  p.column = static_cast<uint32_t>(at - lineStart + 1);
  return p;
}

}  // namespace vdbake
