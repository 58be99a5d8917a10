// The .vdb files a command names: one file, several (a shell's glob), a directory holding one
// frame sequence, or a pattern ("out/flame_####.vdb", "out/flame_*.vdb"). A frame's number is
// the last number of its file name (flame_0012.vdb is frame 12), as Blender and Houdini read
// sequences. File names only: nothing is opened here.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace vdbake {

/// The inputs do not make one sequence (none found, two sequences in a directory, a frame
/// missing or given twice): bad input.
struct SequenceError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct SequenceFile {
  int64_t frame = 0;  ///< 0 for a file whose name has no frame number
  std::string path;
};

struct VdbSequence {
  std::string stem;   ///< the name without its frame number: "flame" for flame_0012.vdb
  std::string dir;    ///< where the files are
  bool numbered = false;  ///< the names carry frame numbers
  std::vector<SequenceFile> files;  ///< in frame order, consecutive frames
};

/// Resolves the inputs to one sequence. Throws SequenceError.
VdbSequence findVdbSequence(const std::vector<std::string>& inputs);

}  // namespace vdbake
