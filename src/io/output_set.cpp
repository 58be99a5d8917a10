#include "io/output_set.h"

#include <filesystem>
#include <map>

namespace vdbake {

AtomicFile& OutputSet::add(const std::string& target) {
  mFiles.push_back(std::make_unique<AtomicFile>(target));
  return *mFiles.back();
}

void OutputSet::commitAll() {
  for (auto& f : mFiles) f->finish();
  std::map<std::string, std::string> directories;  // directory -> the first file renamed into it
  for (auto& f : mFiles) {
    f->commit(/*syncDirectory=*/false);
    if (!f->inPlace()) directories.emplace(std::filesystem::path(f->tempPath()).parent_path().string(), f->target());
  }
  for (const auto& [dir, shownAs] : directories) syncDirectory(dir, shownAs);
}

}  // namespace vdbake
