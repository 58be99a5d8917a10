#include "field/expr_lexer.h"

#include <charconv>
#include <string>

#include "field/expr_error.h"

namespace vdbake::field {
namespace {

bool isDigit(char c) { return c >= '0' && c <= '9'; }
bool isIdentStart(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool isIdentChar(char c) { return isIdentStart(c) || isDigit(c); }

class Lexer {
 public:
  explicit Lexer(std::string_view source) : mSource(source) {}

  std::vector<Token> run() {
    std::vector<Token> tokens;
    while (true) {
      while (mPos < mSource.size() && isSpace(mSource[mPos])) ++mPos;
      if (mPos == mSource.size()) break;
      tokens.push_back(next());
    }
    tokens.push_back({TokenKind::kEnd, mSource.size(), {}});
    return tokens;
  }

 private:
  static bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

  bool at(size_t pos, char c) const { return pos < mSource.size() && mSource[pos] == c; }

  Token make(TokenKind kind, size_t length) {
    Token token{kind, mPos, mSource.substr(mPos, length)};
    mPos += length;
    return token;
  }

  Token next() {
    const char c = mSource[mPos];
    if (isDigit(c) || (c == '.' && mPos + 1 < mSource.size() && isDigit(mSource[mPos + 1]))) {
      return number();
    }
    if (isIdentStart(c)) {
      size_t end = mPos + 1;
      while (end < mSource.size() && isIdentChar(mSource[end])) ++end;
      return make(TokenKind::kIdentifier, end - mPos);
    }
    const bool twoCharEqual = at(mPos + 1, '=');
    switch (c) {
      case '(': return make(TokenKind::kLeftParen, 1);
      case ')': return make(TokenKind::kRightParen, 1);
      case ',': return make(TokenKind::kComma, 1);
      case '.': return make(TokenKind::kDot, 1);
      case '?': return make(TokenKind::kQuestion, 1);
      case ':': return make(TokenKind::kColon, 1);
      case '+': return make(TokenKind::kPlus, 1);
      case '-': return make(TokenKind::kMinus, 1);
      case '*': return make(TokenKind::kStar, 1);
      case '/': return make(TokenKind::kSlash, 1);
      case '%': return make(TokenKind::kPercent, 1);
      case '!': return twoCharEqual ? make(TokenKind::kBangEqual, 2) : make(TokenKind::kBang, 1);
      case '<': return twoCharEqual ? make(TokenKind::kLessEqual, 2) : make(TokenKind::kLess, 1);
      case '>':
        return twoCharEqual ? make(TokenKind::kGreaterEqual, 2) : make(TokenKind::kGreater, 1);
      case '=':
        if (twoCharEqual) return make(TokenKind::kEqualEqual, 2);
        throw ExprError(mPos, "`=` is not an operator; did you mean `==`?");
      case '&':
        if (at(mPos + 1, '&')) return make(TokenKind::kAndAnd, 2);
        throw ExprError(mPos, "`&` is not an operator; did you mean `&&`?");
      case '|':
        if (at(mPos + 1, '|')) return make(TokenKind::kOrOr, 2);
        throw ExprError(mPos, "`|` is not an operator; did you mean `||`?");
      case '^': throw ExprError(mPos, "`^` is not an operator; use pow(a, b)");
      default: break;
    }
    // Quote the whole UTF-8 sequence so the message stays valid text.
    size_t end = mPos + 1;
    while (end < mSource.size() && (static_cast<unsigned char>(mSource[end]) & 0xC0) == 0x80) ++end;
    throw ExprError(mPos, "unexpected character `" + std::string(mSource.substr(mPos, end - mPos)) +
                              "`");
  }

  // digits [. digits] [(e|E) [+|-] digits], or . digits [exponent]
  Token number() {
    size_t end = mPos;
    while (end < mSource.size() && isDigit(mSource[end])) ++end;
    if (at(end, '.')) {
      ++end;
      while (end < mSource.size() && isDigit(mSource[end])) ++end;
    }
    if (at(end, 'e') || at(end, 'E')) {
      ++end;
      if (at(end, '+') || at(end, '-')) ++end;
      if (end >= mSource.size() || !isDigit(mSource[end])) {
        throw ExprError(mPos, "malformed number `" + std::string(mSource.substr(mPos, end - mPos)) +
                                  "`: the exponent has no digits");
      }
      while (end < mSource.size() && isDigit(mSource[end])) ++end;
    }
    const std::string_view text = mSource.substr(mPos, end - mPos);
    double value = 0.0;
    // from_chars, not strtod: the decimal point must not depend on the locale.
    const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
    if (result.ec == std::errc::result_out_of_range) {
      throw ExprError(mPos, "number `" + std::string(text) + "` is out of range");
    }
    Token token = make(TokenKind::kNumber, text.size());
    token.number = value;
    return token;
  }

  std::string_view mSource;
  size_t mPos = 0;
};

}  // namespace

std::vector<Token> tokenize(std::string_view source) { return Lexer(source).run(); }

}  // namespace vdbake::field
