// Files replaced as one set: a bake's .vdb and its previews, a slice's EXR and PNG, tradeoff's
// CSV and plot. Every file is written and made durable in its temporary first; only when all
// of them succeeded are they renamed into place (in the order added), so a failure anywhere
// leaves every earlier file as it was and no temporary behind.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "io/atomic_file.h"

namespace vdbake {

class OutputSet {
 public:
  /// Stages `target`; write it through the returned file (its writer or tempPath()).
  AtomicFile& add(const std::string& target);
  /// finish() on every file, then the renames, then one fsync per directory. Throws
  /// std::runtime_error naming the file that failed; nothing is renamed if a finish fails.
  void commitAll();

 private:
  std::vector<std::unique_ptr<AtomicFile>> mFiles;
};

}  // namespace vdbake
