// Conservative intervals of an `expr` field over a world box, by interval arithmetic over its
// compiled program (the rules, and how NaN and infinities are handled, are in expr_bounds.cpp).
#pragma once

#include <cstdint>
#include <vector>

#include "field/expr_parser.h"
#include "field/node.h"

namespace vdbake::field {

/// Where an op of the compiled program reads an argument from.
struct ExprBoundsOperand {
  enum class Kind : uint8_t { kPosition, kTime, kField, kConstant, kRegister };
  Kind kind = Kind::kConstant;
  int index = 0;       ///< axis (0 = x), field program index or register
  double value = 0.0;  ///< for kConstant
};

/// One op, in execution order: dst = op(args), or with `copy` dst = args[0].
struct ExprBoundsStep {
  bool copy = false;
  ExprOp op = ExprOp::kNeg;
  ExprBoundsOperand args[3];
  int dst = -1;  ///< register, or -1 for the node's result
};

/// The batch program as the bounds evaluator sees it. Registers are reused as in the batch
/// program, so two arguments of one step naming the same register hold the same value (x*x is
/// a square, which keeps r = |p| tight).
struct ExprBoundsProgram {
  std::vector<ExprBoundsStep> steps;
  int registerCount = 0;
};

/// An interval holding every value the program takes in the box, after the baker's rule that
/// NaN and infinities (also float overflow) become 0. Never has NaN ends.
Interval exprProgramBounds(const ExprBoundsProgram& program, const BoundsContext& box);

}  // namespace vdbake::field
