#include "io/checked_writer.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "io/fault_injection.h"

namespace vdbake {
namespace {

// Small enough that a test file of a few hundred KiB takes several write(2) calls (the fault
// hook counts them), large enough that syscalls cost nothing next to compression.
constexpr size_t kBufferBytes = 64 * 1024;

/// write(2) (or pwrite(2) at `offset` when >= 0) of all `size` bytes; errno-style result.
int writeAll(int fd, const char* data, size_t size, int64_t offset) noexcept {
  while (size > 0) {
    if (const int e = injectedFault(FaultPoint::kWrite)) return e;
    const ssize_t n = offset >= 0 ? ::pwrite(fd, data, size, offset) : ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (n == 0) return ENOSPC;  // no progress and no error: treat as a full device, never spin
    data += n;
    size -= static_cast<size_t>(n);
    if (offset >= 0) offset += n;
  }
  return 0;
}

}  // namespace

CheckedWriter::CheckedWriter(int fd, bool inMemory) : mFd(fd), mInMemory(inMemory) {
  if (!mInMemory) mBuffer.reserve(kBufferBytes);
}

bool CheckedWriter::fail(int err) noexcept {
  if (!mError) mError = err;
  return false;
}

bool CheckedWriter::writeBuffer() noexcept {
  if (mBuffer.empty()) return true;
  const int e = writeAll(mFd, mBuffer.data(), mBuffer.size(), mInMemory ? -1 : static_cast<int64_t>(mBufferStart));
  if (e) return fail(e);
  mBufferStart += mBuffer.size();
  mBuffer.clear();
  return true;
}

bool CheckedWriter::write(const void* data, size_t size) noexcept {
  if (mError) return false;
  const char* p = static_cast<const char*>(data);
  try {
    if (mInMemory) {
      if (mBuffer.size() < mPos + size) mBuffer.resize(mPos + size);
      std::memcpy(mBuffer.data() + mPos, p, size);
      mPos += size;
    } else {
      // The buffer holds one contiguous run; a write elsewhere (after a seek) starts a new one.
      if (mPos != mBufferStart + mBuffer.size()) {
        if (!writeBuffer()) return false;
        mBufferStart = mPos;
      }
      while (size > 0) {
        const size_t take = std::min(size, kBufferBytes - mBuffer.size());
        mBuffer.insert(mBuffer.end(), p, p + take);
        p += take;
        size -= take;
        mPos += take;
        if (mBuffer.size() == kBufferBytes && !writeBuffer()) return false;
      }
    }
  } catch (const std::bad_alloc&) {
    return fail(ENOMEM);
  }
  mEnd = std::max(mEnd, mPos);
  return true;
}

bool CheckedWriter::seek(uint64_t position) noexcept {
  if (mError) return false;
  mPos = position;
  return true;
}

bool CheckedWriter::drain() noexcept {
  if (mError) return false;
  if (const int e = injectedFault(FaultPoint::kFlush)) return fail(e);
  if (mInMemory) mBuffer.resize(mEnd);
  return writeBuffer();
}

}  // namespace vdbake
