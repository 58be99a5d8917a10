#include "util/vdb_check.h"

#include <cstring>
#include <fstream>

#include "util/input_file.h"

namespace vdbake {
namespace {

constexpr int64_t kVdbMagic = 0x56444220;  // " BDV": OPENVDB_MAGIC
constexpr uint32_t kOldestVersion = 221;     // OpenVDB 10 refuses older files
constexpr uint32_t kNewestVersion = 224;
constexpr uint32_t kGridInstancing = 216;    // descriptors name an instance parent from here on
constexpr uint32_t kPerGridCompression = 222;
constexpr uint32_t kMaxEntries = 1u << 20;   // metadata entries or grids: far beyond any real file

/// Reads the file's framing with every length checked against the bytes that remain.
class Reader {
 public:
  Reader(const std::string& path) : mPath(path), mIn(openRegular(path)) {
    if (!mIn) throw VdbFileError(path + ": cannot open");
    mIn.seekg(0, std::ios::end);
    mSize = static_cast<uint64_t>(mIn.tellg());
    mIn.seekg(0);
  }

  /// A directory would read as a damaged file and a FIFO would block the open: name the kind.
  static std::ifstream openRegular(const std::string& path) {
    const std::string kind = nonRegularFileKind(path);
    if (!kind.empty()) throw VdbFileError(path + ": it is " + kind + ", not a .vdb file");
    return std::ifstream(path, std::ios::binary);
  }

  [[noreturn]] void fail(const std::string& why) const {
    throw VdbFileError(mPath + ": damaged .vdb file: " + why + " (at byte " + std::to_string(mPos) + " of " +
                       std::to_string(mSize) + ")");
  }

  template <typename T>
  T scalar(const char* what) {
    T v;
    bytes(&v, sizeof v, what);
    return v;
  }

  void bytes(void* out, uint64_t n, const char* what) {
    if (n > mSize - mPos) fail(std::string("truncated in ") + what);
    mIn.read(static_cast<char*>(out), static_cast<std::streamsize>(n));
    if (!mIn) fail(std::string("unreadable ") + what);
    mPos += n;
  }

  void skip(uint64_t n, const char* what) {
    if (n > mSize - mPos) fail(std::string(what) + " of " + std::to_string(n) + " bytes runs past the end");
    mPos += n;
    mIn.seekg(static_cast<std::streamoff>(mPos));
  }

  /// OpenVDB's strings: a 32-bit length, then the bytes.
  std::string string(const char* what, uint64_t limit) {
    const uint32_t n = scalar<uint32_t>(what);
    if (n > limit) fail(std::string(what) + " of " + std::to_string(n) + " bytes is implausibly long");
    if (n > mSize - mPos) fail(std::string(what) + " of " + std::to_string(n) + " bytes runs past the end");
    std::string s(n, '\0');
    bytes(s.data(), n, what);
    return s;
  }

  /// A MetaMap: a count, then (name, type name, 32-bit size, payload) per entry.
  void metadata(const char* what) {
    const int32_t count = scalar<int32_t>(what);
    if (count < 0 || static_cast<uint32_t>(count) > kMaxEntries)
      fail(std::string(what) + " count " + std::to_string(count) + " is implausible");
    for (int32_t i = 0; i < count; ++i) {
      string("metadata name", 1 << 16);
      string("metadata type", 256);
      const uint32_t size = scalar<uint32_t>("metadata size");
      skip(size, "a metadata value");
    }
  }

  void seek(uint64_t pos) {
    mPos = pos;
    mIn.seekg(static_cast<std::streamoff>(pos));
  }
  uint64_t pos() const { return mPos; }
  uint64_t size() const { return mSize; }

 private:
  std::string mPath;
  std::ifstream mIn;
  uint64_t mSize = 0;
  uint64_t mPos = 0;
};

}  // namespace

void checkVdbFile(const std::string& path) {
  Reader r(path);
  if (r.size() < 8 || r.scalar<int64_t>("the magic number") != kVdbMagic) r.fail("not a VDB file (no VDB magic number)");
  const uint32_t version = r.scalar<uint32_t>("the file version");
  if (version < kOldestVersion || version > kNewestVersion)
    r.fail("file format version " + std::to_string(version) + " (this OpenVDB reads " + std::to_string(kOldestVersion) +
           " to " + std::to_string(kNewestVersion) + ")");
  r.scalar<uint32_t>("the library version");
  r.scalar<uint32_t>("the library version");
  const char hasOffsets = r.scalar<char>("the header");
  if (version < kPerGridCompression) r.scalar<char>("the header");
  char uuid[36];
  r.bytes(uuid, sizeof uuid, "the file's UUID");
  for (char c : uuid)
    if (!(c == '-' || (c >= '0' && c <= '9') || (c >= 'A' && c <= 'F') || (c >= 'a' && c <= 'f')))
      r.fail("the header's UUID is not hexadecimal");
  r.metadata("the file metadata");
  if (hasOffsets != 1) r.fail("no grid offsets (a streamed file; vdbake reads only files)");
  const int32_t grids = r.scalar<int32_t>("the grid count");
  if (grids <= 0 || static_cast<uint32_t>(grids) > kMaxEntries)
    r.fail(grids == 0 ? std::string("it holds no grid") : "grid count " + std::to_string(grids) + " is implausible");
  for (int32_t g = 0; g < grids; ++g) {
    r.string("a grid name", 1 << 16);
    r.string("a grid type", 256);
    if (version >= kGridInstancing) r.string("a grid's instance parent", 1 << 16);
    const int64_t gridPos = r.scalar<int64_t>("a grid offset");
    const int64_t blockPos = r.scalar<int64_t>("a grid offset");
    const int64_t endPos = r.scalar<int64_t>("a grid offset");
    const int64_t here = static_cast<int64_t>(r.pos()), size = static_cast<int64_t>(r.size());
    // An instance (a grid sharing another's tree) has no data block: blockPos is 0.
    if (gridPos != here || endPos < gridPos || endPos > size || (blockPos != 0 && (blockPos < gridPos || blockPos > endPos)))
      r.fail("grid " + std::to_string(g + 1) + "'s offsets [" + std::to_string(gridPos) + ", " + std::to_string(endPos) +
             "] do not lie in order inside the file");
    if (version >= kPerGridCompression) r.scalar<uint32_t>("a grid's compression flags");
    r.metadata("a grid's metadata");
    r.string("a grid's transform type", 256);
    if (static_cast<int64_t>(r.pos()) > (blockPos != 0 ? blockPos : endPos))
      r.fail("grid " + std::to_string(g + 1) + "'s metadata runs into its data");
    r.seek(static_cast<uint64_t>(endPos));
  }
}

}  // namespace vdbake
