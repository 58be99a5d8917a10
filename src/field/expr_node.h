// The `expr` field language: an arithmetic expression over position, time and other fields,
// compiled to a flat program of 512-lane batch ops.
//
//   (1 + sin(8*x + f/0.2)) / 2        length(p - vec3(0, 1, 0)) < 0.5 ? 1 : 0
//
// Grammar, loosest binding first (all binary operators are left-associative):
//   expr     := or ['?' expr ':' expr]            per-lane select; both branches are evaluated
//   or       := and {'||' and}
//   and      := equality {'&&' equality}
//   equality := compare {('==' | '!=') compare}
//   compare  := sum {('<' | '<=' | '>' | '>=') sum}
//   sum      := product {('+' | '-') product}
//   product  := unary {('*' | '/' | '%') unary}     % is floored: a - b*floor(a/b)
//   unary    := ('+' | '-' | '!') unary | postfix
//   postfix  := primary {'.' ('x' | 'y' | 'z')}
//   primary  := number | name | name '(' [expr {',' expr}] ')' | '(' expr ')'
// Values are numbers or vectors (vec3); arithmetic and the componentwise functions mix them by
// broadcasting the number. The whole expression must be a number.
#pragma once

#include <cstddef>
#include <string_view>

#include "field/expr_error.h"
#include "field/expr_lookup.h"
#include "field/node.h"

namespace vdbake::field {

/// Compiles `source`; throws ExprError. The node's dependencies() are the field indices it reads.
/// Built-in names (x y z r t p pi tau e) take precedence over fields of the same name.
FieldNodePtr compileExpr(std::string_view source, const FieldLookup& lookup);

/// Number of batch ops a node from compileExpr runs per block, after constant folding and
/// sharing of repeated subexpressions; for diagnostics and tests.
size_t exprOpCount(const FieldNode& exprNode);

}  // namespace vdbake::field
