// JSON Lines inputs (ProcTHOR-10K's one-house-per-line files) through SceneLoader: streaming, ids,
// per-line errors, gzip, folder expansion; and the procthor_more files counted against an
// independent walk over their raw lines.
#include <gtest/gtest.h>
#include <zlib.h>

#include <functional>
#include <iostream>
#include <set>

#include "csg/io/json.hpp"
#include "csg/io/lines.hpp"
#include "csg/io/load.hpp"
#include "csg/io/procthor.hpp"
#include "csg_test.hpp"

namespace {

using csg::Error;
using csg::ErrorCode;
using csg::Role;
using csg::Scene;
using csg::io::json;
using namespace csg::test;

const fs::path kFixture = source_dir() / "tests/data/jsonl";

void write_gzip(const fs::path& path, const std::string& text) {
  gzFile f = gzopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  ASSERT_EQ(gzwrite(f, text.data(), static_cast<unsigned>(text.size())), static_cast<int>(text.size()));
  gzclose(f);
}

struct Streamed {
  std::vector<Scene> scenes;
  std::vector<csg::io::SceneInfo> infos;
  std::vector<Error> errors;
};

Streamed stream(const std::string& path, csg::io::LoadOptions opts = {}) {
  Streamed out;
  csg::io::SceneLoader loader(opts);
  loader.for_each(
      path,
      [&](Scene&& s, const csg::io::SceneInfo& info) {
        out.scenes.push_back(std::move(s));
        out.infos.push_back(info);
      },
      [&](const Error& e) { out.errors.push_back(e); });
  return out;
}

TEST(LineReader, ReadsPlainAndGzipLinesAndCountsThem) {
  TempDir tmp;
  const std::string text = "first\r\n\nthird\nlast without newline";
  write_text(tmp / "a.txt", text);
  write_gzip(tmp / "a.txt.gz", text);
  for (const char* name : {"a.txt", "a.txt.gz"}) {
    csg::io::LineReader in((tmp / name).string());
    std::vector<std::string> lines;
    std::string line;
    while (in.next(line)) lines.push_back(line);
    EXPECT_EQ(lines, (std::vector<std::string>{"first", "", "third", "last without newline"})) << name;
    EXPECT_EQ(in.line_number(), 4u);
  }
}

TEST(LineReader, LongLineTruncatedGzipAndMissingFile) {
  TempDir tmp;
  write_text(tmp / "long.jsonl", "short\n" + std::string(100, 'x') + "\n");
  csg::io::LineReader in((tmp / "long.jsonl").string(), 50);
  std::string line;
  ASSERT_TRUE(in.next(line));
  Error e = catch_error([&] { in.next(line); });
  EXPECT_EQ(e.code(), ErrorCode::limit);
  EXPECT_EQ(e.file(), (tmp / "long.jsonl").string() + ":2");

  // A gzip stream cut in half: the lines before the cut are read, then the stream is refused.
  std::string many;
  for (int i = 0; i < 20000; ++i)
    many += "{\"line\": " + std::to_string(i) + ", \"pad\": \"" + std::to_string(i * 7919) + "\"}\n";
  write_gzip(tmp / "full.jsonl.gz", many);
  const std::string gz = read_text(tmp / "full.jsonl.gz");
  write_text(tmp / "cut.jsonl.gz", gz.substr(0, gz.size() / 2));
  csg::io::LineReader cut((tmp / "cut.jsonl.gz").string());
  std::size_t n = 0;
  e = catch_error([&] {
    while (cut.next(line)) ++n;
  });
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_NE(e.problem().find("gzip"), std::string::npos) << e.what();
  EXPECT_GT(n, 0u);
  EXPECT_LT(n, 20000u);

  e = catch_error([&] { csg::io::LineReader missing((tmp / "none.jsonl").string()); });
  EXPECT_EQ(e.code(), ErrorCode::io);
}

TEST(JsonLines, EveryLineIsAHouseABadLineFailsOnlyItself) {
  const std::string path = (kFixture / "houses.jsonl").string();
  const Streamed r = stream(path);
  // Lines: 1 house, 2 blank, 3 a house whose position.x is a string, 4 a house with its own id.
  ASSERT_EQ(r.scenes.size(), 2u);
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.scenes[0].id, "houses:1");
  EXPECT_EQ(r.infos[0].line, 1u);
  EXPECT_EQ(r.scenes[1].id, "house-own-id");
  EXPECT_EQ(r.infos[1].line, 4u);
  EXPECT_EQ(r.errors[0].code(), ErrorCode::parse);
  EXPECT_EQ(r.errors[0].file(), path + ":3");
  EXPECT_EQ(r.errors[0].field(), "objects[0].position.x");
  for (const Scene& s : r.scenes) EXPECT_EQ(s.source, "procthor");

  // Line 1: the Static mug is a pickup-sized type, so movable; the Static painting is not.
  const Scene& a = r.scenes[0];
  EXPECT_EQ(a.get_object("Mug|1").role, Role::movable);
  EXPECT_EQ(a.get_object("Painting|1").role, Role::stationary);
  EXPECT_EQ(a.get_object("TP|1").role, Role::movable);
  EXPECT_EQ(r.infos[0].static_made_movable, 1u);
  // Line 4: two Objaverse assets the database lacks, imported and flagged.
  const Scene& b = r.scenes[1];
  EXPECT_EQ(r.infos[1].unknown_assets_imported, 2u);
  EXPECT_TRUE(b.get_object("ObjaLighter|1").asset_unknown);
  EXPECT_EQ(b.get_object("ObjaLighter|1").category, "lighter");
  EXPECT_EQ(b.get_object("ObjaLighter|1").role, Role::movable);  // a child of the dresser
  EXPECT_EQ(b.get_object("ObjaLighter|1").parent, "Dresser|1");
  EXPECT_EQ(b.get_object("ObjaPainting|1").role, Role::stationary);  // kinematic
  EXPECT_FALSE(b.get_object("Dresser|1").asset_unknown);

  // load(): the first bad line throws, naming it.
  const Error e = catch_error([&] { csg::io::load_scenes(path); });
  EXPECT_EQ(e.file(), path + ":3");
}

TEST(JsonLines, GzipFileFolderExpansionAndDetection) {
  TempDir tmp;
  const std::string text = read_text(kFixture / "houses.jsonl");
  write_gzip(tmp / "train.jsonl.gz", text);
  write_text(tmp / "val.jsonl", text);
  write_text(tmp / "notes.txt", "not a scene");
  csg::io::LoadOptions opts;
  opts.asset_db = (kFixture / "asset-database.json").string();
  const Streamed r = stream((tmp / "train.jsonl.gz").string(), opts);
  ASSERT_EQ(r.scenes.size(), 2u);
  EXPECT_EQ(r.scenes[0].id, "train:1");
  EXPECT_EQ(r.errors.at(0).file(), (tmp / "train.jsonl.gz").string() + ":3");

  const auto inputs = csg::io::expand_inputs(tmp.path().string());
  ASSERT_EQ(inputs.size(), 2u);
  EXPECT_EQ(fs::path(inputs[0]).filename(), "train.jsonl.gz");
  EXPECT_EQ(fs::path(inputs[1]).filename(), "val.jsonl");
  EXPECT_STREQ(csg::io::detect_format((tmp / "val.jsonl").string()).name, "procthor");
  EXPECT_TRUE(csg::io::is_scene_lines((tmp / "val.jsonl").string()));
  write_text(tmp / "list.jsonl", "{\"scene\": \"a.json\", \"targets\": [\"mug\"]}\n");
  EXPECT_FALSE(csg::io::is_scene_lines((tmp / "list.jsonl").string()));
}

TEST(JsonLines, UnknownAssetPolicies) {
  const std::string path = (kFixture / "houses.jsonl").string();
  csg::io::LoadOptions opts;
  opts.unknown_assets = csg::io::UnknownAssets::skip;
  Streamed r = stream(path, opts);
  ASSERT_EQ(r.scenes.size(), 2u);
  EXPECT_EQ(r.infos[1].unknown_assets_skipped, 2u);
  EXPECT_EQ(r.infos[1].unknown_assets_imported, 0u);
  EXPECT_FALSE(r.scenes[1].has_object("ObjaLighter|1"));
  EXPECT_EQ(r.scenes[1].objects.size(), 1u);

  opts.unknown_assets = csg::io::UnknownAssets::error;
  r = stream(path, opts);
  ASSERT_EQ(r.scenes.size(), 1u);  // line 4 now fails too
  ASSERT_EQ(r.errors.size(), 2u);
  EXPECT_EQ(r.errors[1].file(), path + ":4");
  EXPECT_EQ(r.errors[1].field(), "objects[0].children[0].assetId");
  EXPECT_EQ(r.errors[1].code(), ErrorCode::invalid);
}

// ---- the public procthor_more files ----------------------------------------------------------------

TEST(ProcthorMoreData, EveryHouseOfEveryFileImports) {
  CSG_REQUIRE_DATA("procthor_more");
  const auto db = csg::io::AssetDatabase::load((data_dir() / "procthor/asset-database.json").string());
  std::vector<fs::path> files;
  for (const auto& set : fs::directory_iterator(data_dir() / "procthor_more"))
    if (set.is_directory())
      for (const auto& f : fs::directory_iterator(set.path()))
        if (csg::io::is_json_lines_path(f.path().string())) files.push_back(f.path());
  std::sort(files.begin(), files.end());
  ASSERT_EQ(files.size(), 8u);
  std::size_t all_houses = 0, all_objects = 0, all_unknown = 0;
  for (const fs::path& f : files) {
    // Independent count: every line parsed on its own, objects walked through their children.
    std::size_t raw_houses = 0, raw_rooms = 0, raw_objects = 0, raw_unknown = 0;
    std::set<std::string> unknown_types;
    csg::io::LineReader in(f.string());
    std::string line;
    while (in.next(line)) {
      if (line.empty()) continue;
      const json h = json::parse(line);
      ++raw_houses;
      raw_rooms += h.at("rooms").size();
      std::function<void(const json&)> walk = [&](const json& o) {
        ++raw_objects;
        if (!db.has(o.at("assetId").get<std::string>())) ++raw_unknown;
        if (o.contains("children"))
          for (const json& c : o["children"]) walk(c);
      };
      for (const json& o : h.at("objects")) walk(o);
    }
    const Streamed r = stream(f.string());
    EXPECT_TRUE(r.errors.empty()) << f << ": " << (r.errors.empty() ? "" : r.errors[0].what());
    std::size_t rooms = 0, objects = 0, flagged = 0, imported = 0;
    for (std::size_t k = 0; k < r.scenes.size(); ++k) {
      rooms += r.scenes[k].rooms.size();
      objects += r.scenes[k].objects.size();
      imported += r.infos[k].unknown_assets_imported;
      for (const csg::Object& o : r.scenes[k].objects) {
        flagged += o.asset_unknown;
        EXPECT_FALSE(o.room.empty()) << r.scenes[k].id << " " << o.id;
      }
    }
    EXPECT_EQ(r.scenes.size(), raw_houses) << f;
    EXPECT_EQ(rooms, raw_rooms) << f;
    EXPECT_EQ(objects, raw_objects) << f;
    EXPECT_EQ(flagged, raw_unknown) << f;
    EXPECT_EQ(imported, raw_unknown) << f;
    std::cout << "[procthor_more] " << f.parent_path().filename().string() << "/" << f.filename().string() << ": "
              << r.scenes.size() << " houses, " << rooms << " rooms, " << objects << " objects, " << flagged
              << " unknown assets imported\n";
    all_houses += r.scenes.size();
    all_objects += objects;
    all_unknown += flagged;
  }
  // data README: 60 + 300 + 600 houses; 5,396 + 35,910 + 13,745 objects.
  EXPECT_EQ(all_houses, 960u);
  EXPECT_EQ(all_objects, 5396u + 35910u + 13745u);
  std::cout << "[procthor_more] all: " << all_houses << " houses, " << all_objects << " objects, " << all_unknown
            << " unknown assets imported\n";
}

}  // namespace
