// Tokenizer of the `expr` field language.
#pragma once

#include <string_view>
#include <vector>

namespace vdbake::field {

enum class TokenKind {
  kNumber,
  kIdentifier,
  kLeftParen,
  kRightParen,
  kComma,
  kDot,
  kQuestion,
  kColon,
  kPlus,
  kMinus,
  kStar,
  kSlash,
  kPercent,
  kBang,
  kLess,
  kLessEqual,
  kGreater,
  kGreaterEqual,
  kEqualEqual,
  kBangEqual,
  kAndAnd,
  kOrOr,
  kEnd,  ///< always the last token; its offset is the source length
};

struct Token {
  TokenKind kind;
  size_t offset;          ///< byte offset into the source
  std::string_view text;  ///< the token's bytes in the source (empty for kEnd)
  double number = 0.0;    ///< value of a kNumber
};

/// Splits `source` into tokens ending with kEnd; throws ExprError on a character or number the
/// language does not have.
std::vector<Token> tokenize(std::string_view source);

}  // namespace vdbake::field
