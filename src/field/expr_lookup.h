// How an expression names other fields: given to the parser, which resolves every name that is
// not built in, and to compileExpr (expr_node.h), whose caller knows the recipe's fields.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vdbake::field {

/// Resolves a field name to its program index (nullopt if no such field). `names` lists all field
/// names, for did-you-mean. An empty `find` means there are no fields.
struct FieldLookup {
  std::function<std::optional<int>(std::string_view)> find;
  std::vector<std::string> names;
};

}  // namespace vdbake::field
