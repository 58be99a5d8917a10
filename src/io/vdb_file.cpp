#include "io/vdb_file.h"

#include <ostream>
#include <stdexcept>

#include "io/atomic_file.h"
#include "io/checked_streambuf.h"
#include "io/parallel_leaf_writer.h"
#include "util/vdb_check.h"

namespace vdbake {
namespace {

// openvdb::io::File writes through a std::ofstream whose failures it never checks after the
// open; openvdb::io::Stream would write the non-seekable layout (without the grid offsets
// io::File records). The archive's own seekable write onto our checked stream is what
// File::write does, minus the unchecked ofstream. The grids go in as shallow copies whose leaf
// buffers compress on every thread (io/parallel_leaf_writer.h); the bytes are File::write's.
class SeekableArchive : public openvdb::io::Archive {
 public:
  void writeTo(std::ostream& os, const openvdb::GridPtrVec& grids, const openvdb::MetaMap& meta) const {
    openvdb::io::Archive::write(os, grids, /*seekable=*/true, meta);
  }
};

}  // namespace

void writeVdb(AtomicFile& out, const openvdb::GridPtrVec& grids, const openvdb::MetaMap& fileMeta,
              const VdbWriteOptions& options) {
  CheckedStreamBuf buf(out.open());
  std::ostream os(&buf);
  os.exceptions(std::ios::badbit | std::ios::failbit);  // the first failed write stops the archive
  try {
    SeekableArchive archive;
    archive.setCompression(archiveCompression(grids, options.compression));
    archive.writeTo(os, options.leafWrites == LeafWrites::kParallel ? withParallelLeafWrites(grids) : grids, fileMeta);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    out.fail(e.what());
  }
}

void writeVdb(const std::string& path, const openvdb::GridPtrVec& grids, const openvdb::MetaMap& fileMeta,
              const VdbWriteOptions& options) {
  AtomicFile out(path);
  writeVdb(out, grids, fileMeta, options);
  out.commit();
}

VdbContents readVdb(const std::string& path) {
  checkVdbFile(path);
  try {
    openvdb::io::File file(path);
    file.open(/*delayLoad=*/false);  // info reports real memory, slices touch every leaf anyway
    VdbContents c;
    c.meta = file.getMetadata();
    c.grids = *file.getGrids();
    file.close();
    return c;
  } catch (const openvdb::Exception& e) {
    throw VdbFileError("cannot read " + path + ": " + e.what());
  } catch (const std::bad_alloc&) {
    // The framing was sound, so a count inside the voxel data is damaged.
    throw VdbFileError(path + ": damaged .vdb file: its voxel data asks for more memory than there is");
  } catch (const std::exception& e) {
    throw VdbFileError(path + ": damaged .vdb file: " + e.what());
  }
}

openvdb::MetaMap::Ptr readVdbMetadata(const std::string& path) {
  try {
    checkVdbFile(path);
    openvdb::io::File file(path);
    file.open(false);
    auto m = file.getMetadata();
    file.close();
    return m;
  } catch (const std::exception&) {  // damaged, or not there: not up to date
    return nullptr;
  }
}

}  // namespace vdbake
