#include "io/vdb_file.h"

#include <stdexcept>

#include "io/atomic_file.h"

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
  try {
    openvdb::io::File file(path);
    file.open(/*delayLoad=*/false);  // info reports real memory, slices touch every leaf anyway
    VdbContents c;
    c.meta = file.getMetadata();
    c.grids = *file.getGrids();
    file.close();
    return c;
  } catch (const openvdb::Exception& e) {
    throw std::runtime_error("cannot read " + path + ": " + e.what());
  }
}

openvdb::MetaMap::Ptr readVdbMetadata(const std::string& path) {
  try {
    openvdb::io::File file(path);
    file.open(false);
    auto m = file.getMetadata();
    file.close();
    return m;
  } catch (const openvdb::Exception&) {
    return nullptr;
  }
}

}  // namespace vdbake
