#include "io/vdb_file.h"

#include <stdexcept>

#include "io/atomic_file.h"
#include "io/vdb_check.h"

namespace vdbake {

void writeVdb(const std::string& path, const openvdb::GridPtrVec& grids, const openvdb::MetaMap& fileMeta) {
  AtomicFile out(path);
  try {
    openvdb::io::File file(out.tempPath());
    file.setCompression(openvdb::io::COMPRESS_BLOSC | openvdb::io::COMPRESS_ACTIVE_MASK);
    file.write(grids, fileMeta);
    file.close();
  } catch (const openvdb::Exception& e) {
    throw std::runtime_error("cannot write " + path + ": " + e.what());
  }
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
