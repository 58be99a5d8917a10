#include "field/expr_parser.h"

#include <string>

#include "field/expr_error.h"
#include "field/expr_lexer.h"
#include "util/limits.h"
#include "util/suggest.h"

namespace vdbake::field {

Ast::~Ast() {
  std::vector<AstPtr> pending = std::move(args);
  while (!pending.empty()) {
    AstPtr node = std::move(pending.back());
    pending.pop_back();
    for (AstPtr& arg : node->args) pending.push_back(std::move(arg));
    node->args.clear();  // `node` now dies with no children to recurse into
  }
}

int exprOpArity(ExprOp op) {
  if (op < ExprOp::kAdd) return 1;
  if (op < ExprOp::kSelect) return 2;
  return 3;
}

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kE = 2.71828182845904523536;

/// Names that are not fields, for did-you-mean.
const std::vector<std::string> kBuiltinNames = {"x", "y", "z", "r", "t", "p", "pi", "tau", "e"};

struct FunctionInfo {
  enum class Kind { kApply, kMakeVector, kLength, kDot };
  std::string_view name;
  std::string_view params;  ///< as shown in messages
  int arity;
  Kind kind;
  ExprOp op;  ///< for kApply
};

using FK = FunctionInfo::Kind;
const FunctionInfo kFunctions[] = {
    {"sin", "x", 1, FK::kApply, ExprOp::kSin},
    {"cos", "x", 1, FK::kApply, ExprOp::kCos},
    {"tan", "x", 1, FK::kApply, ExprOp::kTan},
    {"asin", "x", 1, FK::kApply, ExprOp::kAsin},
    {"acos", "x", 1, FK::kApply, ExprOp::kAcos},
    {"atan", "x", 1, FK::kApply, ExprOp::kAtan},
    {"atan2", "y, x", 2, FK::kApply, ExprOp::kAtan2},
    {"abs", "x", 1, FK::kApply, ExprOp::kAbs},
    {"sign", "x", 1, FK::kApply, ExprOp::kSign},
    {"floor", "x", 1, FK::kApply, ExprOp::kFloor},
    {"ceil", "x", 1, FK::kApply, ExprOp::kCeil},
    {"fract", "x", 1, FK::kApply, ExprOp::kFract},
    {"sqrt", "x", 1, FK::kApply, ExprOp::kSqrt},
    {"exp", "x", 1, FK::kApply, ExprOp::kExp},
    {"log", "x", 1, FK::kApply, ExprOp::kLog},
    {"pow", "a, b", 2, FK::kApply, ExprOp::kPow},
    {"min", "a, b", 2, FK::kApply, ExprOp::kMin},
    {"max", "a, b", 2, FK::kApply, ExprOp::kMax},
    {"clamp", "v, lo, hi", 3, FK::kApply, ExprOp::kClamp},
    {"lerp", "a, b, t", 3, FK::kApply, ExprOp::kLerp},
    {"mix", "a, b, t", 3, FK::kApply, ExprOp::kLerp},
    {"smoothstep", "e0, e1, v", 3, FK::kApply, ExprOp::kSmoothstep},
    {"step", "edge, v", 2, FK::kApply, ExprOp::kStep},
    {"mod", "a, b", 2, FK::kApply, ExprOp::kMod},
    {"vec3", "a, b, c", 3, FK::kMakeVector, ExprOp::kNeg},
    {"length", "v", 1, FK::kLength, ExprOp::kNeg},
    {"dot", "a, b", 2, FK::kDot, ExprOp::kNeg},
};

const FunctionInfo* findFunction(std::string_view name) {
  for (const FunctionInfo& f : kFunctions) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

struct BinaryInfo {
  TokenKind token;
  int precedence;  ///< higher binds tighter; the ternary sits below all of these
  ExprOp op;
  bool numbersOnly;  ///< comparisons and logic have no vector meaning
};

const BinaryInfo kBinaryOps[] = {
    {TokenKind::kOrOr, 1, ExprOp::kOr, true},
    {TokenKind::kAndAnd, 2, ExprOp::kAnd, true},
    {TokenKind::kEqualEqual, 3, ExprOp::kEqual, true},
    {TokenKind::kBangEqual, 3, ExprOp::kNotEqual, true},
    {TokenKind::kLess, 4, ExprOp::kLess, true},
    {TokenKind::kLessEqual, 4, ExprOp::kLessEqual, true},
    {TokenKind::kGreater, 4, ExprOp::kGreater, true},
    {TokenKind::kGreaterEqual, 4, ExprOp::kGreaterEqual, true},
    {TokenKind::kPlus, 5, ExprOp::kAdd, false},
    {TokenKind::kMinus, 5, ExprOp::kSub, false},
    {TokenKind::kStar, 6, ExprOp::kMul, false},
    {TokenKind::kSlash, 6, ExprOp::kDiv, false},
    {TokenKind::kPercent, 6, ExprOp::kMod, false},
};

const BinaryInfo* findBinary(TokenKind kind) {
  for (const BinaryInfo& b : kBinaryOps) {
    if (b.token == kind) return &b;
  }
  return nullptr;
}

std::string describe(const Token& token) {
  if (token.kind == TokenKind::kEnd) return "the end of the expression";
  return "`" + std::string(token.text) + "`";
}

std::string typeName(ExprType type) { return type == ExprType::kNumber ? "a number" : "a vector"; }

template <class... Args>
std::vector<AstPtr> argList(Args&&... args) {
  std::vector<AstPtr> list;
  (list.push_back(std::forward<Args>(args)), ...);
  return list;
}

AstPtr makeNode(Ast::Kind kind, ExprType type, std::vector<AstPtr> args = {}) {
  auto ast = std::make_unique<Ast>();
  ast->kind = kind;
  ast->type = type;
  ast->args = std::move(args);
  return ast;
}

AstPtr makeConstant(double value) {
  AstPtr ast = makeNode(Ast::Kind::kConstant, ExprType::kNumber);
  ast->value = value;
  return ast;
}

AstPtr makeIndexed(Ast::Kind kind, int index, std::vector<AstPtr> args = {}) {
  AstPtr ast = makeNode(kind, ExprType::kNumber, std::move(args));
  ast->index = index;
  return ast;
}

AstPtr makePositionVector() {
  return makeNode(Ast::Kind::kMakeVector, ExprType::kVector,
                  argList(makeIndexed(Ast::Kind::kPosition, 0),
                          makeIndexed(Ast::Kind::kPosition, 1),
                          makeIndexed(Ast::Kind::kPosition, 2)));
}

/// `op` on args; a vector if any argument is (numbers broadcast).
AstPtr makeApply(ExprOp op, std::vector<AstPtr> args) {
  ExprType type = ExprType::kNumber;
  for (const AstPtr& arg : args) {
    if (arg->type == ExprType::kVector) type = ExprType::kVector;
  }
  AstPtr ast = makeNode(Ast::Kind::kApply, type, std::move(args));
  ast->op = op;
  return ast;
}

AstPtr makeBuiltinVariable(std::string_view name) {
  if (name == "x") return makeIndexed(Ast::Kind::kPosition, 0);
  if (name == "y") return makeIndexed(Ast::Kind::kPosition, 1);
  if (name == "z") return makeIndexed(Ast::Kind::kPosition, 2);
  if (name == "r") {
    return makeNode(Ast::Kind::kLength, ExprType::kNumber, argList(makePositionVector()));
  }
  if (name == "t") return makeNode(Ast::Kind::kTime, ExprType::kNumber);
  if (name == "p") return makePositionVector();
  if (name == "pi") return makeConstant(kPi);
  if (name == "tau") return makeConstant(2.0 * kPi);
  if (name == "e") return makeConstant(kE);
  return nullptr;
}

class Parser {
 public:
  Parser(std::string_view source, const FieldLookup& lookup)
      : mTokens(tokenize(source)), mLookup(lookup) {}

  AstPtr run() {
    if (peek().kind == TokenKind::kEnd) throw ExprError(peek().offset, "empty expression");
    const size_t start = peek().offset;
    AstPtr ast = expression();
    if (peek().kind == TokenKind::kRightParen) throw ExprError(peek().offset, "unmatched `)`");
    if (peek().kind != TokenKind::kEnd) {
      throw ExprError(peek().offset,
                      "expected an operator or the end of the expression; got " + describe(peek()));
    }
    if (ast->type != ExprType::kNumber) {
      throw ExprError(start, "expression must be a number; got a vector — use length(...) or .x");
    }
    return ast;
  }

 private:
  const Token& peek() const { return mTokens[mPos]; }
  /// Consumes the current token; never moves past kEnd (the parser stops there).
  const Token& advance() { return mTokens[mPos++]; }

  /// One level of the parser's recursion (a parenthesis, call argument, `?:` branch or unary
  /// operator): the nesting limit keeps the stack it takes bounded.
  class Nesting {
   public:
    Nesting(Parser& parser, size_t offset) : mParser(parser) {
      if (++mParser.mDepth > limits::kMaxExprNesting) {
        throw ExprError(offset, "expression nests deeper than " + std::to_string(limits::kMaxExprNesting) +
                                    " levels");
      }
    }
    ~Nesting() { --mParser.mDepth; }
    Nesting(const Nesting&) = delete;
    Nesting& operator=(const Nesting&) = delete;

   private:
    Parser& mParser;
  };

  AstPtr expression() {
    const Nesting nesting(*this, peek().offset);
    AstPtr condition = binary(1);
    if (peek().kind != TokenKind::kQuestion) return condition;
    const Token& question = advance();
    if (condition->type != ExprType::kNumber) {
      throw ExprError(question.offset, "the condition of `?:` must be a number; got a vector");
    }
    AstPtr whenTrue = expression();
    if (peek().kind != TokenKind::kColon) {
      throw ExprError(peek().offset, "expected `:`; got " + describe(peek()));
    }
    advance();
    AstPtr whenFalse = expression();  // recursing here makes ?: right-associative
    if (whenTrue->type != whenFalse->type) {
      throw ExprError(question.offset, "both branches of `?:` must have the same type; got " +
                                           typeName(whenTrue->type) + " and " +
                                           typeName(whenFalse->type));
    }
    return makeApply(ExprOp::kSelect,
                     argList(std::move(condition), std::move(whenTrue), std::move(whenFalse)));
  }

  AstPtr binary(int minPrecedence) {
    AstPtr lhs = unary();
    for (const BinaryInfo* info = findBinary(peek().kind);
         info && info->precedence >= minPrecedence; info = findBinary(peek().kind)) {
      const Token& opToken = advance();
      AstPtr rhs = binary(info->precedence + 1);
      if (info->numbersOnly &&
          (lhs->type == ExprType::kVector || rhs->type == ExprType::kVector)) {
        throw ExprError(opToken.offset,
                        "`" + std::string(opToken.text) + "` needs numbers; got a vector");
      }
      lhs = makeApply(info->op, argList(std::move(lhs), std::move(rhs)));
    }
    return lhs;
  }

  AstPtr unary() {
    const TokenKind kind = peek().kind;
    if (kind != TokenKind::kPlus && kind != TokenKind::kMinus && kind != TokenKind::kBang) return postfix();
    const Nesting nesting(*this, peek().offset);
    switch (kind) {
      case TokenKind::kPlus:
        advance();
        return unary();
      case TokenKind::kMinus:
        advance();
        return makeApply(ExprOp::kNeg, argList(unary()));
      case TokenKind::kBang: {
        const Token& bang = advance();
        AstPtr operand = unary();
        if (operand->type != ExprType::kNumber) {
          throw ExprError(bang.offset, "`!` needs a number; got a vector");
        }
        return makeApply(ExprOp::kNot, argList(std::move(operand)));
      }
      default:
        return postfix();
    }
  }

  AstPtr postfix() {
    AstPtr value = primary();
    while (peek().kind == TokenKind::kDot) {
      const Token& dot = advance();
      const Token& name = peek();
      if (name.kind != TokenKind::kIdentifier) {
        throw ExprError(name.offset, "expected x, y or z after `.`; got " + describe(name));
      }
      const std::string swizzle = "`." + std::string(name.text) + "`";
      const int axis = name.text == "x" ? 0 : name.text == "y" ? 1 : name.text == "z" ? 2 : -1;
      if (axis < 0) {
        throw ExprError(dot.offset, "unknown component " + swizzle + "; use .x, .y or .z");
      }
      if (value->type != ExprType::kVector) {
        throw ExprError(dot.offset, swizzle + " needs a vector; got a number");
      }
      advance();
      value = makeIndexed(Ast::Kind::kComponent, axis, argList(std::move(value)));
    }
    return value;
  }

  AstPtr primary() {
    const Token& token = peek();
    switch (token.kind) {
      case TokenKind::kNumber:
        advance();
        return makeConstant(token.number);
      case TokenKind::kLeftParen: {
        advance();
        AstPtr inner = expression();
        expectClose(token, "expected `)`; got ");
        return inner;
      }
      case TokenKind::kIdentifier:
        advance();
        return peek().kind == TokenKind::kLeftParen ? call(token) : name(token);
      case TokenKind::kEnd:
        throw ExprError(token.offset, "unexpected end of expression");
      default:
        throw ExprError(token.offset, "expected an expression; got " + describe(token));
    }
  }

  /// Consumes the `)` matching `open`; an unclosed `(` is reported where it opens.
  void expectClose(const Token& open, const std::string& mismatch) {
    if (peek().kind == TokenKind::kEnd) throw ExprError(open.offset, "`(` is never closed");
    if (peek().kind != TokenKind::kRightParen) {
      throw ExprError(peek().offset, mismatch + describe(peek()));
    }
    advance();
  }

  AstPtr call(const Token& nameToken) {
    const FunctionInfo* f = findFunction(nameToken.text);
    if (!f) {
      std::vector<std::string> names;
      for (const FunctionInfo& candidate : kFunctions) names.emplace_back(candidate.name);
      throw ExprError(nameToken.offset, "unknown function `" + std::string(nameToken.text) + "`" +
                                            didYouMean(nameToken.text, names));
    }
    const Token& open = advance();
    std::vector<AstPtr> args;
    if (peek().kind != TokenKind::kRightParen) {
      args.push_back(expression());
      while (peek().kind == TokenKind::kComma) {
        advance();
        args.push_back(expression());
      }
    }
    expectClose(open, "expected `,` or `)`; got ");

    const std::string signature = std::string(f->name) + "(" + std::string(f->params) + ")";
    if (static_cast<int>(args.size()) != f->arity) {
      throw ExprError(nameToken.offset, signature + " takes " + std::to_string(f->arity) +
                                            (f->arity == 1 ? " argument" : " arguments") +
                                            "; got " + std::to_string(args.size()));
    }
    switch (f->kind) {
      case FK::kApply:
        return makeApply(f->op, std::move(args));
      case FK::kMakeVector:
        requireAll(args, ExprType::kNumber, nameToken.offset, signature + " takes numbers");
        return makeNode(Ast::Kind::kMakeVector, ExprType::kVector, std::move(args));
      case FK::kLength:
        requireAll(args, ExprType::kVector, nameToken.offset, signature + " takes a vector");
        return makeNode(Ast::Kind::kLength, ExprType::kNumber, std::move(args));
      case FK::kDot:
        requireAll(args, ExprType::kVector, nameToken.offset, signature + " takes vectors");
        return makeNode(Ast::Kind::kDot, ExprType::kNumber, std::move(args));
    }
    return nullptr;  // unreachable: the switch covers every kind
  }

  static void requireAll(const std::vector<AstPtr>& args, ExprType type, size_t offset,
                         const std::string& what) {
    for (size_t i = 0; i < args.size(); ++i) {
      if (args[i]->type != type) {
        throw ExprError(offset, what + "; argument " + std::to_string(i + 1) + " is " +
                                    typeName(args[i]->type));
      }
    }
  }

  AstPtr name(const Token& token) {
    if (AstPtr builtin = makeBuiltinVariable(token.text)) return builtin;
    const std::string text(token.text);
    if (const FunctionInfo* f = findFunction(token.text)) {
      throw ExprError(token.offset, "`" + text + "` is a function; call it as " + text + "(" +
                                        std::string(f->params) + ")");
    }
    if (mLookup.find) {
      if (const std::optional<int> index = mLookup.find(token.text)) {
        return makeIndexed(Ast::Kind::kField, *index);
      }
    }
    std::vector<std::string> candidates = mLookup.names;
    candidates.insert(candidates.end(), kBuiltinNames.begin(), kBuiltinNames.end());
    throw ExprError(token.offset, "unknown name `" + text + "`" + didYouMean(text, candidates));
  }

  std::vector<Token> mTokens;
  const FieldLookup& mLookup;
  size_t mPos = 0;
  size_t mDepth = 0;  ///< current Nesting levels
};

}  // namespace

AstPtr parseExpr(std::string_view source, const FieldLookup& lookup) {
  if (source.size() > limits::kMaxExprBytes) {
    throw ExprError(0, "the expression is " + std::to_string(source.size()) + " bytes long; at most " +
                           std::to_string(limits::kMaxExprBytes) + " are allowed");
  }
  return Parser(source, lookup).run();
}

}  // namespace vdbake::field
