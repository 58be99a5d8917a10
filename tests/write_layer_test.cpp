// The checked write layer's pieces: positioned writes and back-patching across the buffer,
// temporary names, the output set.
#include <fcntl.h>
#include <limits.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "io/atomic_file.h"
#include "io/checked_writer.h"
#include "io/output_set.h"
#include "io/temp_name.h"

namespace vdbake {
namespace {

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class WriteLayer : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = std::filesystem::temp_directory_path() / ("vdbake_write_layer_" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::filesystem::path dir;
};

TEST_F(WriteLayer, BackPatchesAcrossTheBufferInBothModes) {
  // 200 KiB spans several 64 KiB buffers; the patch lands in bytes already written to the file.
  std::string expected(200 * 1024, 'a');
  for (size_t i = 0; i < expected.size(); ++i) expected[i] = static_cast<char>('a' + i % 26);
  for (bool inMemory : {false, true}) {
    const std::string path = (dir / (inMemory ? "mem" : "file")).string();
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ASSERT_GE(fd, 0);
    CheckedWriter w(fd, inMemory);
    std::string body = expected;
    body.replace(1000, 8, "XXXXXXXX");  // written wrong first, patched below
    ASSERT_TRUE(w.write(body.data(), body.size()));
    ASSERT_TRUE(w.seek(1000));
    ASSERT_TRUE(w.write(expected.data() + 1000, 8));
    ASSERT_TRUE(w.seek(w.size()));
    ASSERT_TRUE(w.write("end", 3));
    ASSERT_TRUE(w.drain());
    EXPECT_EQ(w.size(), expected.size() + 3);
    ::close(fd);
    EXPECT_EQ(readAll(path), expected + "end") << (inMemory ? "in memory" : "buffered");
  }
}

TEST_F(WriteLayer, FirstErrorSticks) {
  const int fd = ::open("/dev/full", O_WRONLY);
  if (fd < 0) GTEST_SKIP() << "no /dev/full";
  CheckedWriter w(fd, /*inMemory=*/false);
  std::string big(300 * 1024, 'x');
  EXPECT_FALSE(w.write(big.data(), big.size()));
  EXPECT_EQ(w.error(), ENOSPC);
  EXPECT_FALSE(w.write("y", 1));
  EXPECT_FALSE(w.drain());
  ::close(fd);
}

TEST_F(WriteLayer, TemporaryNamesSayWhoWroteThem) {
  const std::string target = (dir / "flame_0001.vdb").string();
  const std::string a = temporaryPathFor(target), b = temporaryPathFor(target);
  EXPECT_NE(a, b);
  EXPECT_EQ(std::filesystem::path(a).parent_path(), dir);
  TemporaryOwner owner;
  ASSERT_TRUE(parseTemporaryName(std::filesystem::path(a).filename().string(), &owner));
  EXPECT_EQ(owner.host, temporaryHostName());
  EXPECT_EQ(owner.pid, getpid());
  EXPECT_FALSE(parseTemporaryName("flame_0001.vdb", &owner));
  EXPECT_FALSE(parseTemporaryName(".flame.vdb.tmp1234", &owner));  // the old format is not ours to judge
  // A target name near NAME_MAX still gets a temporary name the file system accepts.
  const std::string longName = (dir / (std::string(NAME_MAX - 4, 'n') + ".vdb")).string();
  const std::string t = temporaryPathFor(longName);
  EXPECT_LE(std::filesystem::path(t).filename().string().size(), static_cast<size_t>(NAME_MAX));
  ASSERT_TRUE(parseTemporaryName(std::filesystem::path(t).filename().string(), &owner));
}

TEST_F(WriteLayer, OutputSetRenamesNothingUntilAllAreWritten) {
  const std::string a = (dir / "a.txt").string(), b = (dir / "b.txt").string();
  { std::ofstream(a) << "old a"; }
  { std::ofstream(b) << "old b"; }
  {
    OutputSet set;
    AtomicFile& fa = set.add(a);
    ASSERT_TRUE(fa.open().write("new a", 5));
    AtomicFile& fb = set.add(b);
    fb.open();
    // b fails before commitAll (as a full disk would): the set is dropped unrenamed.
  }
  EXPECT_EQ(readAll(a), "old a");
  EXPECT_EQ(readAll(b), "old b");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()), 2);
  {
    OutputSet set;
    ASSERT_TRUE(set.add(a).open().write("new a", 5));
    ASSERT_TRUE(set.add(b).open().write("new b", 5));
    set.commitAll();
  }
  EXPECT_EQ(readAll(a), "new a");
  EXPECT_EQ(readAll(b), "new b");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()), 2);
}

TEST_F(WriteLayer, ASymlinkedTargetReplacesTheFileNotTheLink) {
  const std::string real = (dir / "real.txt").string(), link = (dir / "link.txt").string();
  { std::ofstream(real) << "old"; }
  std::filesystem::create_symlink(real, link);
  AtomicFile f(link);
  ASSERT_TRUE(f.open().write("new", 3));
  f.commit();
  EXPECT_TRUE(std::filesystem::is_symlink(link));
  EXPECT_EQ(readAll(real), "new");
}

}  // namespace
}  // namespace vdbake
