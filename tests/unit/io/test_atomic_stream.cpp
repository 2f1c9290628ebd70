// io::AtomicStream: an output streamed into a temporary file and renamed into place by commit().
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "csg/error.hpp"
#include "csg/io/atomic_file.hpp"
#include "csg_test.hpp"

namespace {

using csg::io::AtomicStream;
using namespace csg::test;

std::size_t files_in(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

}  // namespace

TEST(AtomicStream, CommitReplacesTheFileWithEverythingAppended) {
  TempDir tmp;
  const fs::path out = tmp / "out.jsonl";
  write_text(out, "old\n");
  std::string want;
  {
    AtomicStream s(out.string());
    // More than the 1 MiB buffer, in pieces small and large, so some text is on disk before commit.
    for (int k = 0; k < 3000; ++k) {
      const std::string line = std::to_string(k) + std::string(500, 'x') + "\n";
      s.append(line);
      want += line;
    }
    const std::string big(3 << 20, 'y');
    s.append(big);
    want += big;
    EXPECT_EQ(s.size(), want.size());
    EXPECT_EQ(read_text(out), "old\n");  // nothing replaced before commit
    s.commit();
  }
  EXPECT_EQ(read_text(out), want);
  EXPECT_EQ(files_in(tmp.path()), 1u);  // no temporary file left
}

TEST(AtomicStream, WithoutCommitTheOldFileStaysAndNoTemporaryIsLeft) {
  TempDir tmp;
  const fs::path out = tmp / "out.jsonl";
  write_text(out, "old\n");
  {
    AtomicStream s(out.string());
    s.append(std::string(2 << 20, 'z'));  // partly flushed to the temporary file
  }
  EXPECT_EQ(read_text(out), "old\n");
  EXPECT_EQ(files_in(tmp.path()), 1u);
}

TEST(AtomicStream, TruncateTakesBackTextInTheBufferAndOnDisk) {
  TempDir tmp;
  const fs::path out = tmp / "out.txt";
  AtomicStream s(out.string());
  s.append("keep;");
  s.append("drop");
  s.truncate(5);
  EXPECT_EQ(s.size(), 5u);
  const std::string big(3 << 20, 'b');  // goes to disk
  s.append(big);
  s.truncate(5 + 10);
  s.append("end");
  s.commit();
  EXPECT_EQ(read_text(out), "keep;" + big.substr(0, 10) + "end");
}

TEST(AtomicStream, AFolderIsRefusedByName) {
  TempDir tmp;
  try {
    AtomicStream s(tmp.path().string());
    FAIL() << "a folder was opened as an output";
  } catch (const csg::Error& e) {
    EXPECT_EQ(e.code(), csg::ErrorCode::io);
    EXPECT_EQ(e.file(), tmp.path().string());
  }
}
