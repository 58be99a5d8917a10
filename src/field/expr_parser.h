// Parser and type checker of the `expr` field language (grammar in expr_node.h).
#pragma once

#include <memory>
#include <string_view>
#include <vector>

#include "field/expr_lookup.h"

namespace vdbake::field {

/// Scalar operations; on vectors they apply per component. Comparisons and logic give 1 or 0.
enum class ExprOp {
  // one argument
  kNeg, kNot, kSin, kCos, kTan, kAsin, kAcos, kAtan, kAbs, kSign, kFloor, kCeil, kFract, kSqrt,
  kExp, kLog,
  // two arguments
  kAdd, kSub, kMul, kDiv, kMod, kLess, kLessEqual, kGreater, kGreaterEqual, kEqual, kNotEqual,
  kAnd, kOr, kAtan2, kPow, kMin, kMax, kStep,
  // three arguments
  kSelect, kClamp, kLerp, kSmoothstep,
};

/// Number of arguments of an op.
int exprOpArity(ExprOp op);

enum class ExprType { kNumber, kVector };

/// A type-checked expression tree.
struct Ast {
  enum class Kind {
    kConstant,   ///< `value`
    kPosition,   ///< world position component `index` (0 = x)
    kTime,       ///< EvalSettings::time
    kField,      ///< field with program index `index`
    kApply,      ///< `op` on args, per component when the type is a vector
    kMakeVector, ///< vec3 of three number args
    kLength,     ///< length of one vector arg
    kDot,        ///< dot product of two vector args
    kComponent,  ///< component `index` of one vector arg
  };
  Kind kind;
  ExprType type = ExprType::kNumber;
  double value = 0.0;
  int index = 0;
  ExprOp op = ExprOp::kNeg;
  std::vector<std::unique_ptr<Ast>> args;

  Ast() = default;
  /// Frees the subtree without recursion: a flat sum of 100k terms is a tree 100k deep.
  ~Ast();
  Ast(const Ast&) = delete;
  Ast& operator=(const Ast&) = delete;
};
using AstPtr = std::unique_ptr<Ast>;

/// Parses and type-checks `source`; the result is a number. Throws ExprError, also for a source
/// longer than limits::kMaxExprBytes or nesting deeper than limits::kMaxExprNesting.
AstPtr parseExpr(std::string_view source, const FieldLookup& lookup);

}  // namespace vdbake::field
