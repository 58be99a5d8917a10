#include "io/vdb_sequence.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <regex>

namespace vdbake {
namespace {

namespace fs = std::filesystem;

struct Named {
  std::string prefix;  ///< name before the frame number, with its directory ("out/flame_")
  bool numbered = false;
  int64_t frame = 0;
  std::string path;
};

Named parse(const std::string& path) {
  static const std::regex numbered(R"(^(.*?)([0-9]+)$)");
  const fs::path p(path);
  const std::string stem = p.stem().string();
  Named n;
  n.path = path;
  std::smatch m;
  if (std::regex_match(stem, m, numbered) && m[2].length() <= 9) {
    n.numbered = true;
    n.frame = std::stoll(m[2]);
    n.prefix = (p.parent_path() / m[1].str()).string();
  } else {
    n.prefix = (p.parent_path() / stem).string();
  }
  return n;
}

/// A farm part or a region bake is a piece of a volume, not a frame of one.
bool isPiece(const std::string& name) {
  static const std::regex piece(R"(\.part[0-9]+of[0-9]+|\.region)");
  return std::regex_search(name, piece);
}

bool isVdb(const fs::directory_entry& e) { return e.is_regular_file() && e.path().extension() == ".vdb"; }

std::vector<std::string> inDirectory(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (isVdb(e) && !isPiece(e.path().filename().string())) out.push_back(e.path().string());
  if (ec) throw SequenceError("cannot list " + dir + ": " + ec.message());
  if (out.empty()) throw SequenceError(dir + " holds no .vdb file");
  return out;
}

/// `pattern`'s file name with # (one or more: a frame number), * and ? matched in its directory.
std::vector<std::string> matching(const std::string& pattern) {
  const fs::path p(pattern);
  const std::string dir = p.parent_path().empty() ? "." : p.parent_path().string();
  if (dir.find_first_of("#*?") != std::string::npos)
    throw SequenceError(pattern + ": only the file name may hold a pattern (# * ?), not its directory");
  std::string re;
  const std::string name = p.filename().string();
  for (size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    if (c == '#') {
      while (i + 1 < name.size() && name[i + 1] == '#') ++i;
      re += "[0-9]+";
    } else if (c == '*') {
      re += ".*";
    } else if (c == '?') {
      re += ".";
    } else {
      if (std::string("\\^$.|+()[]{}").find(c) != std::string::npos) re += '\\';
      re += c;
    }
  }
  const std::regex match(re);
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (isVdb(e) && std::regex_match(e.path().filename().string(), match))
      out.push_back((p.parent_path() / e.path().filename()).string());
  if (ec) throw SequenceError("cannot list " + dir + ": " + ec.message());
  if (out.empty()) throw SequenceError(pattern + " matches no .vdb file");
  return out;
}

std::string shown(const Named& n) { return n.numbered ? n.prefix + "####.vdb" : n.prefix + ".vdb"; }

}  // namespace

VdbSequence findVdbSequence(const std::vector<std::string>& inputs) {
  if (inputs.empty()) throw SequenceError("no input .vdb given");
  std::vector<Named> files;
  for (const auto& in : inputs) {
    std::vector<std::string> paths;
    if (fs::is_directory(in)) {
      paths = inDirectory(in);
    } else if (in.find_first_of("#*?") != std::string::npos && !fs::exists(in)) {
      paths = matching(in);
    } else if (!fs::exists(in)) {
      throw SequenceError(in + ": no such file");
    } else if (!fs::is_regular_file(in)) {
      throw SequenceError(in + ": not a regular file");
    } else {
      paths = {in};
    }
    for (const auto& p : paths) files.push_back(parse(p));
  }
  // One sequence: one prefix, all numbered or a single still.
  std::map<std::string, std::vector<Named>> groups;
  for (auto& f : files) groups[(f.numbered ? "#" : "=") + f.prefix].push_back(f);
  if (groups.size() > 1) {
    std::string names;
    for (const auto& [key, g] : groups) names += (names.empty() ? "" : ", ") + shown(g.front());
    throw SequenceError("the inputs hold more than one volume (" + names + "): convert one at a time, naming it with a pattern");
  }
  std::vector<Named>& g = groups.begin()->second;
  VdbSequence s;
  const fs::path prefix(g.front().prefix);
  s.dir = prefix.parent_path().string();
  s.stem = prefix.filename().string();
  s.numbered = g.front().numbered;
  if (!s.numbered) {
    if (g.size() > 1) throw SequenceError(g.front().path + " is named twice");
    s.files.push_back({0, g.front().path});
    return s;
  }
  while (!s.stem.empty() && (s.stem.back() == '_' || s.stem.back() == '.' || s.stem.back() == '-')) s.stem.pop_back();
  if (s.stem.empty()) s.stem = "volume";
  std::sort(g.begin(), g.end(), [](const Named& a, const Named& b) { return a.frame < b.frame; });
  for (size_t i = 1; i < g.size(); ++i) {
    if (g[i].frame == g[i - 1].frame)
      throw SequenceError(shown(g[i]) + ": frame " + std::to_string(g[i].frame) + " is given twice (" + g[i - 1].path +
                          ", " + g[i].path + ")");
    if (g[i].frame != g[i - 1].frame + 1)
      throw SequenceError(shown(g[i]) + ": frame " + std::to_string(g[i - 1].frame + 1) + " is missing (the sequence runs from " +
                          std::to_string(g.front().frame) + " to " + std::to_string(g.back().frame) + ")");
  }
  for (const auto& f : g) s.files.push_back({f.frame, f.path});
  return s;
}

}  // namespace vdbake
