// The one place vdbake's file bytes reach the kernel: buffered, positioned writes to a file
// descriptor where every write(2) is checked (short writes resumed, EINTR retried) and the first
// error sticks, so a format library that ignores a failed write cannot turn it into a truncated
// file reported as written. AtomicFile owns the descriptor; the format adapters (std::streambuf
// for OpenVDB and CSV, Imf::OStream for EXR, libpng's write callback) sit on top.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace vdbake {

class CheckedWriter {
 public:
  /// `inMemory`: keep every byte until drain() and write them in one sequential pass, for
  /// targets that cannot seek (pipes, terminals, devices) while EXR and VDB seek back to
  /// patch their offset tables.
  CheckedWriter(int fd, bool inMemory);
  CheckedWriter(const CheckedWriter&) = delete;
  CheckedWriter& operator=(const CheckedWriter&) = delete;

  /// Writes at the current position and advances it. False once any write has failed.
  bool write(const void* data, size_t size) noexcept;
  /// Moves the position (for back-patching); false once any write has failed.
  bool seek(uint64_t position) noexcept;
  uint64_t tell() const { return mPos; }
  /// One past the last byte written: the file's size.
  uint64_t size() const { return mEnd; }
  /// Writes every byte still buffered. False on failure (or on an earlier one).
  bool drain() noexcept;
  /// errno of the first failure, 0 while everything succeeded.
  int error() const { return mError; }

 private:
  bool fail(int err) noexcept;
  bool writeBuffer() noexcept;

  int mFd;
  bool mInMemory;
  std::vector<char> mBuffer;  ///< the bytes from mBufferStart on (all of them when in memory)
  uint64_t mBufferStart = 0;
  uint64_t mPos = 0;
  uint64_t mEnd = 0;
  int mError = 0;
};

}  // namespace vdbake
