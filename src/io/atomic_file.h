// Atomic file output: write to a temporary file beside the target, check every step (each
// write, the final flush, fsync, close), then rename over the target and fsync the directory.
// A failed or interrupted write never leaves a truncated file where a good one was: on any error
// the target is untouched and the temporary removed, and the error names the target and the
// cause ("cannot write out/a.vdb: No space left on device"). A target that is a character device
// or a FIFO (/dev/stdout, a pipe) is written in place instead, never replaced.
#pragma once

#include <memory>
#include <string>

#include "io/checked_writer.h"

namespace vdbake {

class AtomicFile {
 public:
  explicit AtomicFile(std::string target);
  ~AtomicFile();  ///< removes the temporary file unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// The path the user asked for (what every message names).
  const std::string& target() const { return mTarget; }
  /// Where to write, for callers that open the file themselves (the target itself when in place).
  const std::string& tempPath() const { return mTemp; }
  /// True for a character device or FIFO target: written directly, no temporary, no rename.
  bool inPlace() const { return mInPlace; }

  /// Creates the temporary (or opens the special file) and returns the checked writer every
  /// byte should go through. Throws std::runtime_error naming the target.
  CheckedWriter& open();
  /// The writer open() returned; null before.
  CheckedWriter* writer() { return mWriter.get(); }

  /// Makes the written bytes durable in the temporary: drains the writer, fsyncs (unless
  /// durable writes are off), closes, each checked. Throws std::runtime_error naming the target.
  void finish();
  /// finish(), then renames the temporary onto the target and (with `syncDirectory`) fsyncs the
  /// directory so the rename survives a crash. Throws std::runtime_error naming the target.
  void commit(bool syncDirectory = true);

  /// Throws "cannot write TARGET: CAUSE", the cause being the writer's first errno when a write
  /// failed (a format library's own message about it would be vaguer), else `detail`.
  [[noreturn]] void fail(const std::string& detail) const;

 private:
  std::string mTarget;
  std::string mTemp;
  std::string mRenameTo;  ///< the target, or the file it links to
  bool mInPlace = false;
  bool mCommitted = false;
  bool mFinished = false;
  int mFd = -1;
  int mSignalSlot = -1;
  std::unique_ptr<CheckedWriter> mWriter;
};

/// True when `path` is a character device or FIFO: AtomicFile writes it in place (commands that
/// print a summary send it to stderr then, since the file may be their stdout).
bool writesInPlace(const std::string& path);

/// fsyncs a directory (after renames into it). Throws std::runtime_error naming `shownAs`.
void syncDirectory(const std::string& dir, const std::string& shownAs);

/// Durable writes (fsync before rename, fsync of the directory after) are on by default;
/// `bake --no-fsync` turns them off for preview bakes. The write checks are never skipped.
void setDurableWrites(bool on);
bool durableWrites();

/// Creates `dir` and its parents; throws std::runtime_error with the reason on failure.
void makeDirectories(const std::string& dir);

}  // namespace vdbake
