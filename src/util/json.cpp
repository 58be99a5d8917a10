#include "util/json.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace vdbake::json {

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (const unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out + "\"";
}

void Writer::beforeValue() {
  if (mDone) throw std::logic_error("json::Writer: a value after the document ended");
  if (mStack.empty()) return;
  Level& l = mStack.back();
  if (l.scope == Scope::kObject) {
    if (!l.keyPending) throw std::logic_error("json::Writer: a value in an object needs a key first");
    l.keyPending = false;
    return;
  }
  if (!l.first) mOut += ',';
  l.first = false;
}

Writer& Writer::beginObject() {
  beforeValue();
  mOut += '{';
  mStack.push_back({Scope::kObject});
  return *this;
}

Writer& Writer::beginArray() {
  beforeValue();
  mOut += '[';
  mStack.push_back({Scope::kArray});
  return *this;
}

Writer& Writer::end() {
  if (mStack.empty() || mStack.back().keyPending) throw std::logic_error("json::Writer: unbalanced end()");
  mOut += mStack.back().scope == Scope::kObject ? '}' : ']';
  mStack.pop_back();
  if (mStack.empty()) mDone = true;
  return *this;
}

Writer& Writer::key(const std::string& name) {
  if (mStack.empty() || mStack.back().scope != Scope::kObject || mStack.back().keyPending)
    throw std::logic_error("json::Writer: a key outside an object");
  Level& l = mStack.back();
  if (!l.first) mOut += ',';
  l.first = false;
  l.keyPending = true;
  mOut += quote(name);
  mOut += ':';
  return *this;
}

Writer& Writer::value(const std::string& s) {
  beforeValue();
  mOut += quote(s);
  if (mStack.empty()) mDone = true;
  return *this;
}

Writer& Writer::value(const char* s) { return value(std::string(s)); }

Writer& Writer::value(double v) {
  if (!std::isfinite(v)) return null();
  beforeValue();
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  mOut += buf;
  if (mStack.empty()) mDone = true;
  return *this;
}

Writer& Writer::value(int64_t v) {
  beforeValue();
  mOut += std::to_string(v);
  if (mStack.empty()) mDone = true;
  return *this;
}

Writer& Writer::value(uint64_t v) {
  beforeValue();
  mOut += std::to_string(v);
  if (mStack.empty()) mDone = true;
  return *this;
}

Writer& Writer::value(bool b) {
  beforeValue();
  mOut += b ? "true" : "false";
  if (mStack.empty()) mDone = true;
  return *this;
}

Writer& Writer::null() {
  beforeValue();
  mOut += "null";
  if (mStack.empty()) mDone = true;
  return *this;
}

Writer& Writer::raw(const std::string& json) {
  beforeValue();
  mOut += json;
  if (mStack.empty()) mDone = true;
  return *this;
}

const std::string& Writer::str() const {
  if (!mStack.empty() || !mDone) throw std::logic_error("json::Writer: the document is not closed");
  return mOut;
}

}  // namespace vdbake::json
