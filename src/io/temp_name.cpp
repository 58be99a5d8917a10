#include "io/temp_name.h"

#include <limits.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <random>
#include <regex>

namespace vdbake {
namespace {

constexpr const char* kMarker = ".tmp.";
constexpr time_t kStaleSeconds = 24 * 3600;

bool processGone(long long pid) {
  if (pid <= 0 || pid > INT_MAX) return true;
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;  // EPERM: alive, another user's
}

}  // namespace

std::string temporaryHostName() {
  char host[256] = {};
  if (::gethostname(host, sizeof host - 1) != 0 || !host[0]) return "localhost";
  std::string s(host);
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-') c = '-';
  return s;
}

std::string temporaryPathFor(const std::string& target) {
  const std::filesystem::path p(target);
  static thread_local std::mt19937_64 rng{std::random_device{}() ^ (static_cast<uint64_t>(::getpid()) << 32)};
  char random[17];
  std::snprintf(random, sizeof random, "%016llx", static_cast<unsigned long long>(rng()));
  const std::string suffix = std::string(kMarker) + temporaryHostName() + "." + std::to_string(::getpid()) + "." + random;
  std::string name = p.filename().string();
  const size_t room = NAME_MAX - 1 - suffix.size();  // 1: the leading dot
  if (name.size() > room) name.resize(room);
  return (p.parent_path() / ("." + name + suffix)).string();
}

bool parseTemporaryName(const std::string& fileName, TemporaryOwner* owner) {
  static const std::regex kPattern(R"(^\..*\.tmp\.([A-Za-z0-9-]+)\.([0-9]{1,10})\.[0-9a-f]{16}$)");
  std::smatch m;
  if (!std::regex_match(fileName, m, kPattern)) return false;
  owner->host = m[1];
  owner->pid = std::stoll(m[2]);
  return true;
}

int sweepStaleTemporaries(const std::string& dir) {
  std::error_code ec;
  std::filesystem::directory_iterator it(dir, ec), end;
  if (ec) return 0;
  const std::string host = temporaryHostName();
  const time_t now = std::time(nullptr);
  int removed = 0;
  for (; it != end; it.increment(ec)) {
    if (ec) break;
    TemporaryOwner owner;
    if (!parseTemporaryName(it->path().filename().string(), &owner)) continue;
    struct stat st {};
    if (::lstat(it->path().c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;
    const bool stale = (owner.host == host && processGone(owner.pid)) || now - st.st_mtime > kStaleSeconds;
    if (stale && ::unlink(it->path().c_str()) == 0) ++removed;
  }
  return removed;
}

}  // namespace vdbake
