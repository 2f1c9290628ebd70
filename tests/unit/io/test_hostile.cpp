// The library's defences against hostile input and unlucky output paths: one JSON entry point
// with a depth and size limit, gzip inflation capped by a ratio, and atomic writes that never
// replace a device, FIFO or symbolic link.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <thread>

#include "csg/io/atomic_file.hpp"
#include "csg/io/json.hpp"
#include "csg/io/load.hpp"
#include "csg_test.hpp"

namespace {

using namespace csg::test;

std::string deep(std::size_t n, char open = '[', char close = ']') {
  return std::string(n, open) + std::string(n, close);
}

TEST(HostileJson, DeepNestingIsALimitNotAStackOverflow) {
  const csg::Error e = catch_error([] { (void)csg::io::parse_json(deep(200'000), "deep.json"); });
  EXPECT_EQ(e.code(), csg::ErrorCode::limit);
  EXPECT_EQ(e.file(), "deep.json");
  EXPECT_NE(e.problem().find("nested more than 512 levels"), std::string::npos) << e.what();
  // Objects count as well as arrays.
  std::string objects;
  for (int i = 0; i < 1000; ++i) objects += "{\"a\":";
  objects += "1" + std::string(1000, '}');
  EXPECT_EQ(catch_error([&] { (void)csg::io::parse_json(objects, "o.json"); }).code(), csg::ErrorCode::limit);
}

TEST(HostileJson, DepthAtTheLimitParsesAndBracketsInStringsDoNotCount) {
  EXPECT_NO_THROW((void)csg::io::parse_json(deep(512), "ok.json"));
  EXPECT_EQ(catch_error([] { (void)csg::io::parse_json(deep(513), "x.json"); }).code(), csg::ErrorCode::limit);
  const std::string text = "[\"" + std::string(5000, '[') + "\\\"[[[\"]";
  EXPECT_NO_THROW((void)csg::io::parse_json(text, "s.json"));
  csg::Limits l;
  l.max_json_depth = 2;
  EXPECT_NO_THROW((void)csg::io::parse_json("[[1]]", "two.json", l));
  EXPECT_EQ(catch_error([&] { (void)csg::io::parse_json("[[[1]]]", "three.json", l); }).code(), csg::ErrorCode::limit);
}

TEST(HostileJson, SizeBudgetAppliesToTextsNotReadFromFiles) {
  csg::Limits l;
  l.max_file_bytes = 10;
  const csg::Error e = catch_error([&] { (void)csg::io::parse_json("[1, 2, 3, 4, 5, 6]", "reply", l); });
  EXPECT_EQ(e.code(), csg::ErrorCode::limit);
  EXPECT_NE(e.problem().find("exceeds the limit of 10 bytes"), std::string::npos) << e.what();
}

// The duplicate-rejecting reader builds its tree from SAX events itself: it must give the tree
// nlohmann's own parser gives, and the same errors.
TEST(JsonDuplicates, RejectingReaderBuildsTheSameTree) {
  using csg::io::DuplicateKeys;
  const std::vector<std::string> docs = {"1", "-2", "3.5", "true", "null", "\"s\"", "[]", "{}", "[[[]], {}]",
      R"({"b": [1, {"c": null, "a": [true, false, 1e3, -0.0, 18446744073709551615]}], "a": "\u00e9x"})",
      R"([{"k": 1}, {"k": 2}, [{"k": {"k": []}}]])"};
  for (const std::string& d : docs) {
    const csg::io::json want = nlohmann::json::parse(d);
    const csg::io::json got = csg::io::parse_json(d, "t.json", {}, DuplicateKeys::reject);
    EXPECT_EQ(got, want) << d;
    EXPECT_EQ(got.dump(), want.dump()) << d;  // the same number types too
  }
}

TEST(JsonDuplicates, ARepeatedKeyIsNamedByItsPath) {
  using csg::io::DuplicateKeys;
  auto field = [](const std::string& d) {
    return catch_error([&] { (void)csg::io::parse_json(d, "d.json", {}, DuplicateKeys::reject); });
  };
  csg::Error e = field(R"({"a": 1, "a": 2})");
  EXPECT_EQ(e.code(), csg::ErrorCode::invalid);
  EXPECT_EQ(e.file(), "d.json");
  EXPECT_EQ(e.field(), "a");
  EXPECT_EQ(field(R"({"x": {"y": [0, {"z": 1}, {"z": 1, "w": 2, "z": 3}]}})").field(), "x.y[2].z");
  EXPECT_EQ(field(R"([{"m": {}}, {"m": {"q": 1, "q": 1}}])").field(), "[1].m.q");
  // The first repeat is the one reported; equal keys in different objects are no repeat.
  EXPECT_EQ(field(R"({"p": {"a": 1, "a": 1}, "q": {"b": 1, "b": 1}})").field(), "p.a");
  EXPECT_NO_THROW((void)csg::io::parse_json(
      R"({"a": {"a": {"a": 1}}, "b": [{"a": 1}, {"a": 2}]})", "ok.json", {}, DuplicateKeys::reject));
  // keep_last: JSON's usual reading.
  EXPECT_EQ(csg::io::parse_json(R"({"a": 1, "a": 2})", "k.json")["a"], 2);
}

TEST(JsonDuplicates, MalformedTextGivesTheSameErrorEitherWay) {
  using csg::io::DuplicateKeys;
  for (const std::string d : {"{\"a\": }", "[1, 2", "", "  ", "[1e400]", "{\"a\" 1}", "tru"}) {
    const csg::Error keep = catch_error([&] { (void)csg::io::parse_json(d, "m.json"); });
    const csg::Error rej = catch_error([&] { (void)csg::io::parse_json(d, "m.json", {}, DuplicateKeys::reject); });
    EXPECT_EQ(rej.code(), keep.code()) << d;
    EXPECT_EQ(std::string(rej.what()), std::string(keep.what())) << d;
  }
}

TEST(HostileGzip, ABombIsRefusedAtARatioOfItsSize) {
  TempDir tmp;
  const fs::path p = tmp / "bomb.json.gz";
  ASSERT_EQ(run("head -c 104857600 /dev/zero | gzip -c > " + quote(p.string())).exit_code, 0);
  const csg::Error e = catch_error([&] { (void)csg::io::read_file(p.string()); });
  EXPECT_EQ(e.code(), csg::ErrorCode::limit);
  EXPECT_NE(e.problem().find("gzip bomb"), std::string::npos) << e.what();
  // A plain ratio of real data (5-20x) is far below the cap.
  const fs::path ok = tmp / "ok.json.gz";
  ASSERT_EQ(run("head -c 3000000 /dev/zero | tr '\\0' 'a' | gzip -c > " + quote(ok.string())).exit_code, 0);
  csg::Limits l;
  l.max_inflate_ratio = 0;  // off: only max_file_bytes
  EXPECT_EQ(csg::io::read_file(ok.string(), l).size(), 3000000u);
  EXPECT_EQ(csg::io::read_file(ok.string()).size(), 3000000u);  // under the 64 MiB floor
}

TEST(AtomicWrite, NeverReplacesADevice) {
  csg::io::write_file_atomic("/dev/null", "discarded\n");
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  const csg::Error e = catch_error([] { csg::io::write_file_atomic("/dev/full", "no room\n"); });
  EXPECT_EQ(e.code(), csg::ErrorCode::io);
  EXPECT_NE(e.problem().find("write failed"), std::string::npos) << e.what();
  EXPECT_TRUE(fs::is_character_file("/dev/full"));
}

TEST(AtomicWrite, StreamsIntoAFifo) {
  TempDir tmp;
  const fs::path fifo = tmp / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] { got = read_text(fifo); });
  csg::io::write_file_atomic(fifo.string(), "through the pipe\n");
  reader.join();
  EXPECT_EQ(got, "through the pipe\n");
  EXPECT_TRUE(fs::is_fifo(fifo));
}

TEST(AtomicWrite, FollowsSymlinksAndKeepsThem) {
  TempDir tmp;
  fs::create_directories(tmp / "sub");
  write_text(tmp / "sub/real.txt", "old");
  fs::create_symlink("sub/real.txt", tmp / "link");
  csg::io::write_file_atomic((tmp / "link").string(), "new");
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(tmp / "link")));
  EXPECT_EQ(read_text(tmp / "sub/real.txt"), "new");
  // A loop of links is an error, not a hang.
  fs::create_symlink("b", tmp / "a");
  fs::create_symlink("a", tmp / "b");
  EXPECT_EQ(catch_error([&] { csg::io::write_file_atomic((tmp / "a").string(), "x"); }).code(), csg::ErrorCode::io);
  // A folder is refused, not replaced.
  EXPECT_EQ(catch_error([&] { csg::io::write_file_atomic((tmp / "sub").string(), "x"); }).code(), csg::ErrorCode::io);
  EXPECT_TRUE(fs::is_directory(tmp / "sub"));
  // No temporary file is left behind anywhere.
  for (const auto& e : fs::recursive_directory_iterator(tmp.path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

TEST(ExpandInputs, SkipsFifosAndDevicesInAFolder) {
  TempDir tmp;
  write_text(tmp / "a.json", "{}");
  ASSERT_EQ(::mkfifo((tmp / "b.json").c_str(), 0600), 0);
  fs::create_symlink("/dev/zero", tmp / "c.json");
  std::vector<std::string> skipped;
  const auto files = csg::io::expand_inputs(tmp.path().string(), &skipped);
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(fs::path(files[0]).filename(), "a.json");
  EXPECT_EQ(skipped.size(), 2u);
}

}  // namespace
