// The one error of the `expr` language (grammar in expr_node.h): thrown by the lexer, the parser
// and the compiler, located by its byte offset into the expression's source.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace vdbake::field {

/// Error in an expression: byte offset into the source string and a one-line message.
struct ExprError : std::runtime_error {
  size_t offset;
  ExprError(size_t off, const std::string& msg) : std::runtime_error(msg), offset(off) {}
};

}  // namespace vdbake::field
