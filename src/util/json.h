// One writer for every JSON vdbake prints for programs: `list --json`, `info --json`,
// `recipe --json`, `bake --progress json` (one object a line), `farm --plan json`.
// Conventions (docs/cli.md, "Machine-readable output"): UTF-8, keys in the order written, numbers
// that round-trip (%.17g; non-finite numbers become null), no trailing commas.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace vdbake::json {

/// Builds one JSON document into a string. Calls nest like the document:
///   Writer w; w.beginObject(); w.key("a").value(1.0); w.key("b").beginArray(); ... w.end(); w.end();
/// Misuse (a value where a key is due, unbalanced ends) throws std::logic_error.
class Writer {
 public:
  Writer& beginObject();
  Writer& beginArray();
  Writer& end();  ///< closes the innermost object or array
  Writer& key(const std::string& name);
  Writer& value(const std::string& s);
  Writer& value(const char* s);
  Writer& value(double v);
  Writer& value(int64_t v);
  Writer& value(uint64_t v);
  Writer& value(int v) { return value(static_cast<int64_t>(v)); }
  Writer& value(bool b);
  Writer& null();
  /// Inserts an already serialised JSON value (from another Writer) as the next value.
  Writer& raw(const std::string& json);

  /// The document; throws std::logic_error unless every object and array is closed.
  const std::string& str() const;

 private:
  void beforeValue();
  enum class Scope { kObject, kArray };
  struct Level {
    Scope scope;
    bool first = true;
    bool keyPending = false;
  };
  std::string mOut;
  std::vector<Level> mStack;
  bool mDone = false;
};

/// `s` as a quoted JSON string (escapes quotes, backslashes and control characters).
std::string quote(const std::string& s);

}  // namespace vdbake::json
