#include "io/usda_writer.h"

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "io/atomic_file.h"

namespace vdbake {
namespace {

/// Shortest text that reads back as the same double.
std::string number(double v) {
  char buf[32];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

/// A USD string literal: quotes, backslashes and control characters escaped.
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c == '\n') {
      out += "\\n";
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

/// `vdb` relative to the directory of `layerPath`, as an anchored USD asset path (@./a.vdb@;
/// @@@...@@@ when the path holds an @).
std::string assetPath(const std::string& vdb, const std::string& layerPath) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::absolute(fs::path(layerPath)).lexically_normal().parent_path();
  fs::path rel = fs::absolute(fs::path(vdb)).lexically_normal().lexically_relative(dir);
  std::string p = rel.empty() ? fs::absolute(vdb).lexically_normal().string() : rel.generic_string();
  if (!rel.empty() && p.rfind("../", 0) != 0) p = "./" + p;
  for (unsigned char c : p)
    if (c < 0x20 || c == 0x7f) throw UsdPathError("cannot name " + vdb + " in a USD layer: its path holds a control character");
  if (p.find("@@@") != std::string::npos) throw UsdPathError("cannot name " + vdb + " in a USD layer: its path holds @@@");
  return p.find('@') == std::string::npos ? "@" + p + "@" : "@@@" + p + "@@@";
}

std::string tuple(const double v[3]) { return "(" + number(v[0]) + ", " + number(v[1]) + ", " + number(v[2]) + ")"; }

}  // namespace

std::string usdIdentifier(const std::string& name) {
  std::string id;
  for (unsigned char c : name) id += std::isalnum(c) || c == '_' ? static_cast<char>(c) : '_';
  if (id.empty() || std::isdigit(static_cast<unsigned char>(id[0]))) id = "_" + id;
  return id;
}

std::string usdaText(const UsdVolumeLayer& layer, const std::string& layerPath) {
  const std::string prim = usdIdentifier(layer.name);
  std::ostringstream o;
  o << "#usda 1.0\n(\n";
  o << "    customLayerData = {\n";
  o << "        string generator = " << quoted(std::string("vdbake ") + VDBAKE_VERSION_STRING) << "\n";
  o << "        dictionary vdbake = {\n";
  if (layer.animated) {
    o << "            bool loop = " << (layer.loop ? 1 : 0) << "\n";  // the recipe's frames cycle seamlessly
  }
  o << "            string recipe = " << quoted(layer.name) << "\n";
  if (!layer.recipePath.empty()) o << "            string recipePath = " << quoted(layer.recipePath) << "\n";
  o << "        }\n";
  o << "    }\n";
  o << "    defaultPrim = " << quoted(prim) << "\n";
  if (layer.animated && !layer.frames.empty()) {
    o << "    endTimeCode = " << layer.frames.back().frame << "\n";
    o << "    framesPerSecond = " << number(layer.fps) << "\n";
  }
  o << "    metersPerUnit = " << number(layer.metersPerUnit) << "\n";
  if (layer.animated && !layer.frames.empty()) {
    o << "    startTimeCode = " << layer.frames.front().frame << "\n";
    o << "    timeCodesPerSecond = " << number(layer.fps) << "\n";
  }
  o << "    upAxis = " << quoted(layer.upAxis) << "\n";
  o << ")\n\n";
  o << "def Volume " << quoted(prim) << "\n{\n";
  if (layer.hasExtent) o << "    float3[] extent = [" << tuple(layer.extentMin) << ", " << tuple(layer.extentMax) << "]\n";
  std::vector<std::string> fieldPrims;
  for (const auto& f : layer.fields) {
    std::string id = usdIdentifier(f.gridName), unique = id;
    for (int n = 2;; ++n) {  // two grid names may make one identifier ("a-b", "a_b")
      bool taken = false;
      for (const auto& p : fieldPrims) taken = taken || p == unique;
      if (!taken) break;
      unique = id + "_" + std::to_string(n);
    }
    fieldPrims.push_back(unique);
  }
  for (const auto& p : fieldPrims) o << "    rel field:" << p << " = </" << prim << "/" << p << ">\n";
  for (size_t i = 0; i < layer.fields.size(); ++i) {
    const UsdVolumeField& f = layer.fields[i];
    o << "\n    def OpenVDBAsset " << quoted(fieldPrims[i]) << "\n    {\n";
    o << "        token fieldDataType = " << quoted(f.dataType) << "\n";
    o << "        token fieldName = " << quoted(f.gridName) << "\n";
    if (layer.animated) {
      o << "        asset filePath.timeSamples = {\n";
      for (const auto& fr : layer.frames) o << "            " << fr.frame << ": " << assetPath(fr.vdbPath, layerPath) << ",\n";
      o << "        }\n";
    } else if (!layer.frames.empty()) {
      o << "        asset filePath = " << assetPath(layer.frames.front().vdbPath, layerPath) << "\n";
    }
    if (!f.roleHint.empty()) o << "        token vectorDataRoleHint = " << quoted(f.roleHint) << "\n";
    o << "    }\n";
  }
  o << "}\n";
  return o.str();
}

void writeUsda(AtomicFile& out, const UsdVolumeLayer& layer) {
  const std::string text = usdaText(layer, out.target());
  if (!out.open().write(text.data(), text.size())) out.fail("write failed");
}

}  // namespace vdbake
