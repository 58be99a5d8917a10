#include "util/input_file.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace vdbake {
namespace {

std::string kindOf(mode_t mode) {
  if (S_ISREG(mode)) return {};
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

std::string notAFile(const std::string& kind) { return "it is " + kind + ", not a file"; }

/// Closes the descriptor on every path out of readRegularFile.
class Descriptor {
 public:
  explicit Descriptor(int fd) : mFd(fd) {}
  ~Descriptor() {
    if (mFd >= 0) ::close(mFd);
  }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  int get() const { return mFd; }

 private:
  int mFd;
};

}  // namespace

std::string nonRegularFileKind(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return {};
  return kindOf(st.st_mode);
}

std::string readRegularFile(const std::string& path, size_t maxBytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputFileError(std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw InputFileError(notAFile(kindOf(st.st_mode)));
  // O_NONBLOCK: should the path be swapped for a FIFO after the stat, the open still returns,
  // and the fstat below refuses it.
  const Descriptor fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK));
  if (fd.get() < 0) throw InputFileError(std::strerror(errno));
  if (::fstat(fd.get(), &st) != 0) throw InputFileError(std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw InputFileError(notAFile(kindOf(st.st_mode)));
  const auto tooLarge = [&](uint64_t size) {
    return InputFileError("it is " + std::to_string(size) + " bytes; at most " + std::to_string(maxBytes) +
                          " are read");
  };
  if (static_cast<uint64_t>(st.st_size) > maxBytes) throw tooLarge(static_cast<uint64_t>(st.st_size));
  std::string text;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd.get(), buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputFileError(std::strerror(errno));
    if (n == 0) break;
    if (text.size() + static_cast<size_t>(n) > maxBytes) throw tooLarge(text.size() + static_cast<size_t>(n));
    text.append(buffer, static_cast<size_t>(n));
  }
  return text;
}

}  // namespace vdbake
