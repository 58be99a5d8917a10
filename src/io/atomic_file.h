// Atomic file output: write to a temporary file beside the target, then rename over it. A
// failed or interrupted write never leaves a truncated file where a good one was.
#pragma once

#include <string>

namespace vdbake {

class AtomicFile {
 public:
  explicit AtomicFile(std::string target);
  ~AtomicFile();  ///< removes the temporary file unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// Where to write.
  const std::string& tempPath() const { return mTemp; }
  /// Renames the temporary file onto the target. Throws std::runtime_error on failure.
  void commit();

 private:
  std::string mTarget;
  std::string mTemp;
  bool mCommitted = false;
};

/// Creates `dir` and its parents; throws std::runtime_error with the reason on failure.
void makeDirectories(const std::string& dir);

}  // namespace vdbake
