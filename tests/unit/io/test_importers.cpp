// The importer table (io/importers.hpp): its rows, and a format a program adds with one row of
// its own (LoadOptions::extra_importers) without touching the library.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "csg/error.hpp"
#include "csg/io/importers.hpp"
#include "csg/io/load.hpp"
#include "csg_test.hpp"

namespace {

using csg::Scene;
using csg::io::Importer;
using csg::io::json;

// The example format: {"pins": [{"id": ..., "label": ..., "xyz": [x, y, z]}, ...], "name": ...},
// every pin a stationary item of one room.
bool detect_pins(const json& doc) { return doc.is_object() && doc.contains("pins") && doc["pins"].is_array(); }

void import_pins(const csg::io::ImportContext& c, const json* doc, const csg::io::SceneSink& emit) {
  Scene s;
  s.id = csg::io::json_file_stem(c.path);
  s.source = "pins";
  s.rooms.push_back({"room", c.options.room_type.empty() ? "kitchen" : c.options.room_type, {}});
  for (const json& p : (*doc)["pins"]) {
    if (!p.contains("xyz") || !p["xyz"].is_array() || p["xyz"].size() != 3)
      throw csg::Error(csg::ErrorCode::parse, c.name, "pins[].xyz", "expected [x, y, z]");
    csg::Object o;
    o.id = p.at("id").get<std::string>();
    o.category = p.at("label").get<std::string>();
    o.position = {p["xyz"][0].get<double>(), p["xyz"][1].get<double>(), p["xyz"][2].get<double>()};
    o.box.center = o.position;
    o.box.size = {0.5, 0.5, 0.5};
    o.room = "room";
    s.objects.push_back(o);
  }
  s.reindex();
  csg::io::SceneInfo info;
  info.count = 1;
  emit(std::move(s), info);
}

std::string pins_id(const json& doc) { return doc.value("name", std::string()); }

// The whole of what adding the format takes: this row.
const Importer kPins{.name = "pins",
    .description = "pin lists",
    .detect = detect_pins,
    .in_lines = true,
    .import = import_pins,
    .own_id = pins_id};

const char* kPinsDoc = R"({"pins": [{"id": "t", "label": "DiningTable", "xyz": [1, 0, 2]},
                                    {"id": "f", "label": "Fridge", "xyz": [3, 0, 0]}]})";

}  // namespace

TEST(Importers, TableNamesAreUniqueAndListedInTheFormatHelp) {
  std::set<std::string> names;
  const std::string help = csg::io::format_names();
  for (const Importer& i : csg::io::importers()) {
    EXPECT_TRUE(names.insert(i.name).second) << i.name;
    EXPECT_NE(help.find(i.name), std::string::npos) << i.name;
    EXPECT_EQ(csg::io::find_importer(i.name), &i);
    EXPECT_TRUE(i.import != nullptr) << i.name;
    EXPECT_TRUE(i.detect != nullptr || i.detect_folder != nullptr) << i.name << " can never be detected";
  }
  EXPECT_EQ(names.size(), 7u);
  EXPECT_EQ(help.rfind("auto, ", 0), 0u);
  EXPECT_EQ(csg::io::find_importer("auto"), nullptr);
  EXPECT_NO_THROW(csg::io::check_format("auto", "--format"));
  try {
    csg::io::check_format("pins", "--format");
    FAIL() << "an unknown format was accepted";
  } catch (const csg::Error& e) {
    EXPECT_EQ(e.code(), csg::ErrorCode::usage);
    EXPECT_EQ(e.field(), "--format");
    EXPECT_NE(std::string(e.what()).find("unknown format 'pins'"), std::string::npos) << e.what();
  }
  csg::io::LoadOptions unknown;
  unknown.format = "pins";
  EXPECT_THROW(csg::io::SceneLoader{unknown}, csg::Error);
}

TEST(Importers, AProgramsOwnFormatIsOneRow) {
  csg::test::TempDir tmp;
  const auto file = tmp / "kitchen_pins.json";
  csg::test::write_text(file, kPinsDoc);

  // Unknown to the library alone, by name and by content.
  EXPECT_THROW(csg::io::load_scenes(file.string()), csg::Error);
  EXPECT_EQ(csg::io::detect_document(json::parse(kPinsDoc)), nullptr);

  csg::io::LoadOptions opts;
  opts.extra_importers = {kPins};
  EXPECT_STREQ(csg::io::detect_format(file.string(), {}, opts.extra_importers).name, "pins");
  const std::vector<Scene> scenes = csg::io::load_scenes(file.string(), opts);
  ASSERT_EQ(scenes.size(), 1u);
  EXPECT_EQ(scenes[0].id, "kitchen_pins");
  ASSERT_EQ(scenes[0].objects.size(), 2u);
  EXPECT_EQ(scenes[0].get_object("f").category, "Fridge");
  EXPECT_DOUBLE_EQ(scenes[0].get_object("t").position.z(), 2.0);

  // Forced by name, and with the loader's options (room type) reaching the row.
  opts.format = "pins";
  opts.room_type = "living_room";
  EXPECT_EQ(csg::io::load_scenes(file.string(), opts).at(0).rooms.at(0).type, "living_room");

  // As JSON Lines: one scene per line, named by its own id or by the file stem and line; a bad
  // line is reported by line and reading goes on.
  const auto lines = tmp / "many.jsonl";
  csg::test::write_text(lines, json::parse(kPinsDoc).dump() + "\n" +
                                   R"({"name": "second", "pins": [{"id": "x", "label": "Sofa", "xyz": [0, 0]}]})" +
                                   "\n" + R"({"name": "third", "pins": []})" + "\n");
  opts.format = "auto";
  std::vector<std::string> ids;
  std::vector<std::string> errors;
  csg::io::SceneLoader(opts).for_each(
      lines.string(),
      [&](Scene&& s, const csg::io::SceneInfo& info) { ids.push_back(s.id + "@" + std::to_string(info.line)); },
      [&](const csg::Error& e) { errors.push_back(e.file() + " " + e.field()); });
  EXPECT_EQ(ids, (std::vector<std::string>{"many:1@1", "third@3"}));
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0], lines.string() + ":2 pins[].xyz");
}

TEST(Importers, WholeDocumentFormatsAreRefusedAsJsonLinesLines) {
  csg::test::TempDir tmp;
  const auto lines = tmp / "episodes.jsonl";
  csg::test::write_text(lines, R"({"FloorPlan1": [{"starting_poses": []}]})"
                               "\n");
  try {
    csg::io::load_scenes(lines.string());
    FAIL() << "a rearrangement document was read as a line";
  } catch (const csg::Error& e) {
    EXPECT_EQ(e.code(), csg::ErrorCode::usage);
    EXPECT_NE(std::string(e.what()).find("rearrangement input cannot be a line"), std::string::npos) << e.what();
  }
  // A folder-only format forced onto a file.
  const auto file = tmp / "scene.json";
  csg::test::write_text(file, kPinsDoc);
  csg::io::LoadOptions scannet;
  scannet.format = "scannet";
  EXPECT_THROW(csg::io::load_scenes(file.string(), scannet), csg::Error);
}
