// The readers under every input (docs/reliability.md, round three): a line is scanned once
// however long it is; a .gz input is read member by member, a corrupt or truncated member and
// trailing garbage are errors and the inflated size is capped by a ratio (also for JSON Lines);
// a JSON Lines file of no scene is an error; inputs are regular files (a folder, FIFO, device or
// link loop is an I/O error by name, and nothing is opened that could block).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <chrono>

#include "csg/io/files.hpp"
#include "csg/io/json.hpp"
#include "csg/io/lines.hpp"
#include "csg/io/load.hpp"
#include "csg_test.hpp"

namespace {

using namespace csg::test;
using csg::Error;
using csg::ErrorCode;

std::string gzip_bytes(const std::string& text) {
  uLongf n = compressBound(static_cast<uLong>(text.size())) + 64;
  std::string out(n, '\0');
  z_stream z{};
  deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
  z.avail_in = static_cast<uInt>(text.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  EXPECT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

std::vector<std::string> all_lines(const fs::path& p, const csg::Limits& limits = {}) {
  csg::io::LineReader in(p.string(), limits);
  std::vector<std::string> out;
  std::string line;
  while (in.next(line)) out.push_back(line);
  return out;
}

double seconds(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TEST(Readers, ALongLineIsScannedOnceNotOncePerBuffer) {
  TempDir tmp;
  // Lines far longer than the 64 KiB buffer, with CRLF ends, round-trip exactly.
  const std::string a(3'000'000, 'a'), b(200'000, 'b');
  write_text(tmp / "long.jsonl", a + "\r\n" + b + "\nshort\n" + a);
  EXPECT_EQ(all_lines(tmp / "long.jsonl"), (std::vector<std::string>{a, b, "short", a}));
#if !defined(CSG_SANITIZED)
  // Linear: four times the line is about four times the time (a rescan per 64 KiB read would be
  // sixteen times: 200 MiB took 11 s before).
  const std::string small(12 << 20, 'x'), big(48 << 20, 'x');
  write_text(tmp / "small.jsonl", small + "\n");
  write_text(tmp / "big.jsonl", big + "\n");
  (void)all_lines(tmp / "small.jsonl");  // warm the page cache
  const double ts = seconds([&] { (void)all_lines(tmp / "small.jsonl"); });
  const double tb = seconds([&] { (void)all_lines(tmp / "big.jsonl"); });
  EXPECT_LT(tb, 8 * ts + 0.25) << "12 MiB: " << ts << " s, 48 MiB: " << tb << " s";
#endif
}

TEST(Readers, EveryGzipMemberIsReadAndACorruptOneIsAnError) {
  TempDir tmp;
  const std::string one = gzip_bytes("a\nb\n"), two = gzip_bytes("c\nd\n");
  write_text(tmp / "two.jsonl.gz", one + two);  // cat a.gz b.gz: one text
  EXPECT_EQ(all_lines(tmp / "two.jsonl.gz"), (std::vector<std::string>{"a", "b", "c", "d"}));
  write_text(tmp / "zeros.jsonl.gz", one + std::string(100, '\0'));  // zero padding: ignored, as gzip does
  EXPECT_EQ(all_lines(tmp / "zeros.jsonl.gz"), (std::vector<std::string>{"a", "b"}));

  // The second member damaged: the first member's lines, then an error naming the member.
  std::string bad = two;
  bad[bad.size() / 2] ^= 0x55;
  bad[bad.size() / 2 + 1] ^= 0x55;
  write_text(tmp / "corrupt.jsonl.gz", one + bad);
  std::vector<std::string> got;
  Error e = catch_error([&] {
    csg::io::LineReader in((tmp / "corrupt.jsonl.gz").string());
    std::string line;
    while (in.next(line)) got.push_back(line);
  });
  EXPECT_EQ(e.code(), ErrorCode::parse) << e.what();
  EXPECT_NE(e.problem().find("member 2"), std::string::npos) << e.what();
  EXPECT_EQ(got, (std::vector<std::string>{"a", "b"}));

  // Trailing bytes that are no gzip member; the same through read_file (.json.gz).
  write_text(tmp / "trailing.jsonl.gz", one + "garbage");
  e = catch_error([&] { (void)all_lines(tmp / "trailing.jsonl.gz"); });
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_NE(e.problem().find("trailing data after gzip member 1"), std::string::npos) << e.what();
  write_text(tmp / "trailing.json.gz", gzip_bytes("{}") + "xyz");
  e = catch_error([&] { (void)csg::io::read_file((tmp / "trailing.json.gz").string()); });
  EXPECT_EQ(e.code(), ErrorCode::parse);
  // A member cut short.
  write_text(tmp / "cut.jsonl.gz", one + two.substr(0, two.size() - 6));
  e = catch_error([&] { (void)all_lines(tmp / "cut.jsonl.gz"); });
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_NE(e.problem().find("truncated gzip stream: member 2"), std::string::npos) << e.what();
  // A file named .gz without the gzip magic is read as it is (as zlib's gzopen did).
  write_text(tmp / "plain.jsonl.gz", "x\ny\n");
  EXPECT_EQ(all_lines(tmp / "plain.jsonl.gz"), (std::vector<std::string>{"x", "y"}));
}

TEST(Readers, AJsonLinesGzipBombIsRefusedAtARatioOfItsSize) {
  TempDir tmp;
  // 96 MiB of one line inflating from ~100 KB: refused at 64 MiB (the floor of the ratio cap),
  // whatever the line limit.
  const std::string text(96 << 20, 'x');
  write_text(tmp / "bomb.jsonl.gz", gzip_bytes(text));
  const Error e = catch_error([&] { (void)all_lines(tmp / "bomb.jsonl.gz"); });
  EXPECT_EQ(e.code(), ErrorCode::limit);
  EXPECT_NE(e.problem().find("times its compressed size"), std::string::npos) << e.what();
  // A stream of many members inflating within the cap reads whole.
  std::string members;
  for (int i = 0; i < 200; ++i) members += gzip_bytes("line " + std::to_string(i) + "\n");
  write_text(tmp / "many.jsonl.gz", members);
  EXPECT_EQ(all_lines(tmp / "many.jsonl.gz").size(), 200u);
}

TEST(Readers, AJsonLinesFileOfNoSceneIsAnError) {
  TempDir tmp;
  write_text(tmp / "empty.jsonl", "");
  write_text(tmp / "blank.jsonl", "\n  \n\t\n");
  write_text(tmp / "zero.jsonl.gz", "");
  write_text(tmp / "empty-member.jsonl.gz", gzip_bytes(""));
  csg::io::SceneLoader loader;
  for (const char* f : {"empty.jsonl", "blank.jsonl", "zero.jsonl.gz", "empty-member.jsonl.gz"}) {
    SCOPED_TRACE(f);
    const Error e = catch_error([&] { (void)loader.load((tmp / f).string()); });
    EXPECT_EQ(e.code(), ErrorCode::parse) << e.what();
    EXPECT_EQ(e.file(), (tmp / f).string());
  }
  EXPECT_NE(catch_error([&] { (void)loader.load((tmp / "blank.jsonl").string()); }).problem().find("only blank lines"),
      std::string::npos);
}

TEST(Readers, InputsAreRegularFilesAndNothingBlocks) {
  TempDir tmp;
  fs::create_directories(tmp / "folder.json");
  ASSERT_EQ(::mkfifo((tmp / "fifo.json").c_str(), 0600), 0);
  fs::create_symlink("loop2.json", tmp / "loop1.json");
  fs::create_symlink("loop1.json", tmp / "loop2.json");
  struct Case {
    std::string path, problem;
  };
  for (const Case& c : {Case{(tmp / "folder.json").string(), "is a folder"}, Case{(tmp / "fifo.json").string(), "FIFO"},
           Case{"/dev/zero", "character device"}, Case{"/dev/urandom", "character device"},
           Case{(tmp / "loop1.json").string(), "too many levels of symbolic links"},
           Case{(tmp / "none.json").string(), "no such file or folder"}}) {
    SCOPED_TRACE(c.path);
    for (const std::function<void()>& read :
        std::vector<std::function<void()>>{[&] { (void)csg::io::read_file(c.path); },
            [&] { csg::io::LineReader in(c.path); }, [&] { (void)csg::io::load_scenes(c.path); }}) {
      const Error e = catch_error(read);  // a FIFO would block here if it were opened
      EXPECT_EQ(e.code(), ErrorCode::io) << e.what();
      EXPECT_EQ(e.file(), c.path);
      EXPECT_NE(e.problem().find(c.problem), std::string::npos) << e.what();
    }
  }
  // The same file through a hard link has the same identity.
  write_text(tmp / "a.json", "{}");
  fs::create_hard_link(tmp / "a.json", tmp / "b.json");
  EXPECT_EQ(csg::io::file_id((tmp / "a.json").string()), csg::io::file_id((tmp / "b.json").string()));
  EXPECT_FALSE(csg::io::file_id((tmp / "none.json").string()));
}

TEST(Readers, ManyBadLinesAreReportedWithoutAnExceptionEach) {
  TempDir tmp;
  std::string text;
  for (int i = 0; i < 20000; ++i) text += "{\n";
  write_text(tmp / "bad.jsonl", text);
  std::size_t bad = 0;
  csg::io::SceneLoader loader;
  loader.for_each((tmp / "bad.jsonl").string(), [](csg::Scene&&, const csg::io::SceneInfo&) { FAIL(); },
      [&](const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::parse);
        ++bad;
      });
  EXPECT_EQ(bad, 20000u);
  csg::io::json j;
  const auto e = csg::io::try_parse_json("{", "x", {}, j);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->code(), ErrorCode::parse);
  EXPECT_TRUE(j.is_null());
  EXPECT_FALSE(csg::io::try_parse_json("[1]", "x", {}, j));
  EXPECT_EQ(j, csg::io::json::parse("[1]"));
  // An out-of-range number stays Error(invalid), as through parse_json.
  EXPECT_EQ(catch_error([] { (void)csg::io::parse_json("[1e400]", "n"); }).code(), ErrorCode::invalid);
}

// io::FileView against io::read_file, the reader it stands in for: the same bytes for a mapped
// file, an empty one and a .gz; the same errors (file named) for a missing file, a folder, a
// FIFO (never opened, so nothing blocks) and a file over the size limit; a mapping's readable
// tail is whole pages of zeros after the bytes.
TEST(Readers, FileViewReadsWhatReadFileReads) {
  TempDir tmp;
  const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  for (const std::size_t size : {std::size_t{1}, std::size_t{100}, page - 1, page, page + 1, 3 * page + 17}) {
    std::string text(size, '\0');
    for (std::size_t i = 0; i < size; ++i) text[i] = static_cast<char>('a' + (i * 7) % 26);
    const std::string path = (tmp / ("f" + std::to_string(size) + ".json")).string();
    write_text(path, text);
    const csg::io::FileView v(path);
    EXPECT_EQ(v.bytes(), csg::io::read_file(path)) << size;
    EXPECT_GE(v.readable(), v.bytes().size());
    if (v.readable() != v.bytes().size()) {  // mapped: the rest of the last page reads as zeros
      EXPECT_EQ(v.readable() % page, 0u) << size;
      EXPECT_LT(v.readable() - v.bytes().size(), page) << size;
      for (std::size_t i = v.bytes().size(); i < v.readable(); ++i) ASSERT_EQ(v.bytes().data()[i], '\0') << size;
    }
  }
  write_text(tmp / "empty.json", "");
  const csg::io::FileView empty((tmp / "empty.json").string());
  EXPECT_TRUE(empty.bytes().empty());
  EXPECT_EQ(empty.readable(), 0u);
  const std::string inner = "{\"a\": [1, 2, 3]}\n";
  write_text(tmp / "doc.json.gz", gzip_bytes(inner));
  const csg::io::FileView gz((tmp / "doc.json.gz").string());
  EXPECT_EQ(gz.bytes(), inner);
  EXPECT_EQ(gz.readable(), inner.size());
  // Errors: the same code as read_file's, naming the file.
  ASSERT_EQ(::mkfifo((tmp / "pipe.json").c_str(), 0600), 0);
  fs::create_directory(tmp / "folder.json");
  csg::Limits small;
  small.max_file_bytes = 50;
  write_text(tmp / "big.json", std::string(51, 'x'));
  const std::vector<std::pair<std::string, csg::Limits>> bad = {{(tmp / "missing.json").string(), {}},
      {(tmp / "folder.json").string(), {}}, {(tmp / "pipe.json").string(), {}}, {(tmp / "big.json").string(), small}};
  for (const auto& entry : bad) {
    const std::string& path = entry.first;
    const csg::Limits& limits = entry.second;
    const Error want = catch_error([&] { (void)csg::io::read_file(path, limits); });
    const Error got = catch_error([&] { const csg::io::FileView v(path, limits); });
    EXPECT_EQ(got.code(), want.code()) << path;
    EXPECT_EQ(got.file(), path);
    EXPECT_NE(std::string(got.what()).find(path), std::string::npos) << got.what();
  }
  EXPECT_EQ(
      catch_error([&] { const csg::io::FileView v((tmp / "big.json").string(), small); }).code(), ErrorCode::limit);
}

}  // namespace
