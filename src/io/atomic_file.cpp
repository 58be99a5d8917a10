#include "io/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace vdbake {

AtomicFile::AtomicFile(std::string target) : mTarget(std::move(target)) {
  const std::filesystem::path p(mTarget);
  // Same directory as the target, so the rename never crosses file systems; a leading dot keeps
  // half-written files out of Blender's sequence detection.
  mTemp = (p.parent_path() / ("." + p.filename().string() + ".tmp" + std::to_string(getpid()))).string();
}

AtomicFile::~AtomicFile() {
  if (!mCommitted) std::remove(mTemp.c_str());
}

void AtomicFile::commit() {
  if (std::rename(mTemp.c_str(), mTarget.c_str()) != 0)
    throw std::runtime_error("cannot move " + mTemp + " to " + mTarget + ": " + std::strerror(errno));
  mCommitted = true;
}

void makeDirectories(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create directory " + dir + ": " + ec.message());
  if (access(dir.c_str(), W_OK) != 0)
    throw std::runtime_error("cannot write to directory " + dir + ": " + std::strerror(errno));
}

}  // namespace vdbake
