#include "io/atomic_file.h"

#include <fcntl.h>
#include <limits.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "io/fault_injection.h"
#include "io/temp_name.h"
#include "io/temp_registry.h"

namespace vdbake {
namespace {

std::atomic<bool> gDurable{true};

[[noreturn]] void failWith(const std::string& target, int err) {
  throw std::runtime_error("cannot write " + target + ": " + std::strerror(err));
}

/// close(2), checked; EINTR still closed the descriptor on Linux (retrying would close another).
int closeChecked(int fd) {
  if (const int e = injectedFault(FaultPoint::kClose)) {
    ::close(fd);
    return e;
  }
  return ::close(fd) != 0 && errno != EINTR ? errno : 0;
}

int fsyncChecked(int fd) {
  if (const int e = injectedFault(FaultPoint::kFsync)) return e;
  while (::fsync(fd) != 0)
    if (errno != EINTR) return errno;
  return 0;
}

}  // namespace

AtomicFile::AtomicFile(std::string target) : mTarget(std::move(target)) {
  checkFaultInjectionSpec();
  mInPlace = writesInPlace(mTarget);
  if (mInPlace) {
    mTemp = mTarget;
    return;
  }
  // A symlink to a file: replace the file it points to, not the link.
  mRenameTo = mTarget;
  char resolved[PATH_MAX];
  struct stat st {};
  if (::lstat(mTarget.c_str(), &st) == 0 && S_ISLNK(st.st_mode) && ::realpath(mTarget.c_str(), resolved))
    mRenameTo = resolved;
  mTemp = temporaryPathFor(mRenameTo);
  mSignalSlot = registerTemporary(mTemp);
}

AtomicFile::~AtomicFile() {
  if (mFd >= 0) ::close(mFd);
  if (!mCommitted && !mInPlace) std::remove(mTemp.c_str());
  forgetTemporary(mSignalSlot);
}

CheckedWriter& AtomicFile::open() {
  if (mWriter) return *mWriter;
  const int flags = mInPlace ? O_WRONLY | O_CLOEXEC : O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC;
  mFd = ::open(mTemp.c_str(), flags, 0666);
  if (mFd < 0) failWith(mTarget, errno);
  mWriter = std::make_unique<CheckedWriter>(mFd, mInPlace);
  return *mWriter;
}

void AtomicFile::fail(const std::string& detail) const {
  if (mWriter && mWriter->error()) failWith(mTarget, mWriter->error());
  throw std::runtime_error("cannot write " + mTarget + ": " + detail);
}

void AtomicFile::finish() {
  if (mFinished) return;
  if (!mWriter) {
    // The caller wrote tempPath() itself; reopen it so it is fsynced like the rest.
    if (mInPlace) {
      mFinished = true;
      return;
    }
    mFd = ::open(mTemp.c_str(), O_RDONLY | O_CLOEXEC);
    if (mFd < 0) failWith(mTarget, errno);
  } else if (!mWriter->drain()) {
    failWith(mTarget, mWriter->error());
  }
  // Devices and pipes have nothing to sync (fsync says EINVAL); regular files must reach the
  // disk before the rename, or a crash could leave the new name on empty blocks.
  if (!mInPlace && durableWrites())
    if (const int e = fsyncChecked(mFd)) failWith(mTarget, e);
  const int fd = mFd;
  mFd = -1;
  if (const int e = closeChecked(fd)) failWith(mTarget, e);
  mFinished = true;
}

void AtomicFile::commit(bool syncDir) {
  finish();
  if (mInPlace) {
    mCommitted = true;
    return;
  }
  int e = injectedFault(FaultPoint::kRename);
  if (!e && std::rename(mTemp.c_str(), mRenameTo.c_str()) != 0) e = errno;
  if (e) failWith(mTarget, e);
  mCommitted = true;
  forgetTemporary(mSignalSlot);
  mSignalSlot = -1;
  if (syncDir) syncDirectory(std::filesystem::path(mTemp).parent_path().string(), mTarget);
}

bool writesInPlace(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode));
}

void syncDirectory(const std::string& dir, const std::string& shownAs) {
  if (!durableWrites()) return;
  int e = injectedFault(FaultPoint::kDirSync);
  if (!e) {
    const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) {
      e = errno;
    } else {
      int rc;
      do rc = ::fsync(fd);
      while (rc != 0 && errno == EINTR);
      // Some file systems cannot fsync a directory (EINVAL); the rename is then as durable as
      // they make it, which is not this file's error.
      if (rc != 0 && errno != EINVAL) e = errno;
      ::close(fd);
    }
  }
  if (e) throw std::runtime_error("cannot write " + shownAs + ": syncing its directory: " + std::strerror(e));
}

void setDurableWrites(bool on) { gDurable.store(on); }
bool durableWrites() { return gDurable.load(); }

void makeDirectories(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create directory " + dir + ": " + ec.message());
  if (access(dir.c_str(), W_OK) != 0)
    throw std::runtime_error("cannot write to directory " + dir + ": " + std::strerror(errno));
}

}  // namespace vdbake
