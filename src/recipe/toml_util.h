// Reading typed values out of a toml++ tree with errors that point at the source.
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include <toml++/toml.h>

namespace vdbake {

/// Knows where each node came from: the recipe file, or a --set argument.
class SourceMap {
 public:
  explicit SourceMap(std::string path) : mPath(std::move(path)) {}
  /// Marks `node` and everything inside it as coming from a --set argument.
  void markOverride(const toml::node& node, const std::string& origin);
  bool isOverride(const toml::node& node) const { return mOverrides.count(&node) != 0; }
  /// "file:line:col" or "--set key=value".
  std::string where(const toml::node& node) const;
  std::string where(const toml::key& key) const;
  std::string where(const toml::source_region& region) const;
  const std::string& path() const { return mPath; }

 private:
  std::string mPath;
  std::map<const toml::node*, std::string> mOverrides;
};

/// Reads values, throwing RecipeError("<where>: <what>") on a wrong type or range.
class TomlReader {
 public:
  explicit TomlReader(const SourceMap& sources) : mSources(sources) {}
  [[noreturn]] void fail(const toml::node& node, const std::string& message) const;
  [[noreturn]] void fail(const toml::key& key, const std::string& message) const;

  /// Every key of `table` must be in `allowed`; otherwise an error with a did-you-mean.
  void checkKeys(const toml::table& table, const std::vector<std::string>& allowed,
                 const std::string& context) const;
  const toml::table& table(const toml::node& node, const std::string& what) const;
  double number(const toml::node& node, const std::string& what, double min, double max) const;
  int64_t integer(const toml::node& node, const std::string& what, int64_t min, int64_t max) const;
  bool boolean(const toml::node& node, const std::string& what) const;
  std::string string(const toml::node& node, const std::string& what) const;
  std::string choice(const toml::node& node, const std::string& what,
                     const std::vector<std::string>& choices) const;
  /// [a, b, c] or (when `allowScalar`) a single number meaning [a, a, a].
  std::array<double, 3> vec3(const toml::node& node, const std::string& what, double min, double max,
                             bool allowScalar) const;

  const SourceMap& sources() const { return mSources; }

 private:
  const SourceMap& mSources;
};

/// Type name of a node as a user would say it ("a string", "an array").
std::string describeType(const toml::node& node);

/// A recipe's text as a TOML tree, for everything that reads recipes (parse, `set`, a stored
/// recipe's name). RecipeError, located in `path`, for a text beyond limits::kMaxRecipeBytes,
/// tables nested deeper than limits::kMaxTomlDepth (checked first: toml++ recurses on them) or
/// bad TOML.
toml::table parseRecipeToml(const std::string& text, const std::string& path);

}  // namespace vdbake
