// Spark-DSG scene graphs: the hand-made current-format fixture (tests/data/spark_dsg/office_dsg.json,
// expectations worked out from the numbers in make_fixture.py), a legacy document, label files,
// errors, the writer's round trip, and the two public examples counted against their raw JSON.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "csg/io/json.hpp"
#include "csg/io/load.hpp"
#include "csg/io/scene_json.hpp"
#include "csg/io/spark_dsg.hpp"
#include "csg_test.hpp"

namespace {

using csg::Error;
using csg::ErrorCode;
using csg::Relation;
using csg::Role;
using csg::Scene;
using csg::Vec2;
using csg::io::json;
using namespace csg::test;

const fs::path kFixture = source_dir() / "tests/data/spark_dsg/office_dsg.json";

Scene fixture() { return csg::io::import_spark_dsg(kFixture.string()); }

TEST(SparkDsg, ImportsTheCurrentFormatFixture) {
  const Scene s = fixture();
  EXPECT_EQ(s.id, "office_dsg");
  EXPECT_EQ(s.source, "spark-dsg");
  ASSERT_EQ(s.rooms.size(), 2u);
  EXPECT_EQ(s.rooms[0].id, "kitchen_room");  // the room names, all set and distinct
  EXPECT_EQ(s.rooms[0].type, "kitchen");     // _l4p0 in its {"label": name} form
  EXPECT_EQ(s.rooms[1].type, "office");
  ASSERT_EQ(s.objects.size(), 8u);  // the agent (layer 2, partition 97) is not an object

  // Categories from _l2p0 (Spark-DSG's [label, name] pairs); a label it does not name.
  EXPECT_EQ(s.get_object("table_1").category, "table");
  EXPECT_EQ(s.get_object("mug_1").category, "mug");
  EXPECT_EQ(s.get_object("thing_1").category, "label_99");
  // Roles from the built-in category rule.
  EXPECT_EQ(s.get_object("mug_1").role, Role::movable);
  EXPECT_EQ(s.get_object("book_1").role, Role::movable);
  for (const char* id : {"table_1", "chair_1", "shelf_1", "lamp_1", "plant_1", "thing_1"})
    EXPECT_EQ(s.get_object(id).role, Role::stationary) << id;

  // Boxes: AABB as given; the shelf's OBB (1.0 x 0.4 turned 45°) → its corners' AABB, (1.0 + 0.4) / √2.
  const csg::Object& table = s.get_object("table_1");
  EXPECT_NEAR(table.box.size.x(), 1.2, 1e-12);
  EXPECT_NEAR(table.box.center.z(), 0.375, 1e-12);
  const csg::Object& shelf = s.get_object("shelf_1");
  EXPECT_NEAR(shelf.box.size.x(), 1.4 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(shelf.box.size.y(), 1.4 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(shelf.box.size.z(), 1.8, 1e-9);

  // Support: the mug's bottom is the table's top; the book's noisy box reaches 15 cm into the
  // shelf's top (the scan-noise rule: its centre is in the shelf's top band, it rises above).
  EXPECT_EQ(s.get_object("mug_1").parent, "table_1");
  EXPECT_EQ(s.get_object("mug_1").relation, Relation::on);
  EXPECT_EQ(s.get_object("book_1").parent, "shelf_1");
  EXPECT_EQ(s.get_object("book_1").relation, Relation::on);

  // Rooms of objects: through their places; the lamp's place has none but leads to office places;
  // the plant's place reaches no room.
  EXPECT_EQ(s.get_object("table_1").room, "kitchen_room");
  EXPECT_EQ(s.get_object("chair_1").room, "kitchen_room");
  EXPECT_EQ(s.get_object("shelf_1").room, "office_room");
  EXPECT_EQ(s.get_object("lamp_1").room, "office_room");
  EXPECT_EQ(s.get_object("plant_1").room, "");

  // Polygons: hull of the places and of the objects' footprints; the chair (x 3.9..4.4,
  // y 1.25..1.75) pushes the kitchen out beyond its places at x = 4.
  const std::vector<Vec2> kitchen = {{0, 0}, {4, 0}, {4.4, 1.25}, {4.4, 1.75}, {4, 3}, {0, 3}};
  ASSERT_EQ(s.rooms[0].polygon.size(), kitchen.size());
  for (std::size_t k = 0; k < kitchen.size(); ++k) EXPECT_LT((s.rooms[0].polygon[k] - kitchen[k]).norm(), 1e-12) << k;
  const std::vector<Vec2> office = {{4, 0}, {8, 0}, {8, 3}, {4, 3}};
  ASSERT_EQ(s.rooms[1].polygon.size(), office.size());
  for (std::size_t k = 0; k < office.size(); ++k) EXPECT_LT((s.rooms[1].polygon[k] - office[k]).norm(), 1e-12) << k;
}

TEST(SparkDsg, WriterRoundTripsTheFixture) {
  TempDir tmp;
  const Scene a = fixture();
  // The same file name, so that the scene id (the file's stem) is the same.
  const std::string out = (tmp / "office_dsg.json").string();
  csg::io::save_spark_dsg(a, out);
  const json written = csg::io::read_json_file(out);
  EXPECT_EQ(written["SPARK_DSG_header"]["version"]["minor"], 1);
  EXPECT_TRUE(csg::io::is_spark_dsg_document(written));
  const Scene b = csg::io::import_spark_dsg(out);
  EXPECT_EQ(csg::io::scene_to_json(a).dump(1), csg::io::scene_to_json(b).dump(1));
  // And the writer is a fixed point: writing the re-import gives the same file.
  EXPECT_TRUE(json::parse(csg::io::spark_dsg_to_json(b).dump()) == written);
}

TEST(SparkDsg, WriterKeepsSymbolIdsAndNamesOfUnnamedGraphs) {
  // Object names repeated: the ids are the node symbols, and the names survive the round trip.
  json doc = csg::io::read_json_file(kFixture.string());
  for (auto& n : doc["nodes"])
    if (n["layer"] == 2 && n["partition"] == 0 && n["attributes"]["type"] == "ObjectNodeAttributes")
      n["attributes"]["name"] = "thing";
  const Scene a = csg::io::import_spark_dsg_json(doc, "unnamed_dsg.json");
  EXPECT_TRUE(a.has_object("O(0)"));
  EXPECT_TRUE(a.has_object("O(7)"));
  EXPECT_EQ(a.get_object("O(3)").name, "thing");
  const Scene b = csg::io::import_spark_dsg_json(json::parse(csg::io::spark_dsg_to_json(a).dump()), "unnamed_dsg.json");
  EXPECT_EQ(csg::io::scene_to_json(a).dump(), csg::io::scene_to_json(b).dump());
}

json legacy_doc() {
  // Legacy layout: no header, layer_ids, no partitions, min/max boxes; an agent in layer 2.
  const std::uint64_t O = std::uint64_t{'O'} << 56, p = std::uint64_t{'p'} << 56, R = std::uint64_t{'R'} << 56,
                      a = std::uint64_t{'a'} << 56;
  json doc = json::parse(R"js({"directed": false, "multigraph": false, "layer_ids": [2, 3, 4, 5], "mesh_layer_id": 1,
                             "nodes": [], "edges": []})js");
  auto node = [&](std::uint64_t id, int layer, json attrs) {
    doc["nodes"].push_back({{"id", id}, {"layer", layer}, {"attributes", std::move(attrs)}});
  };
  node(O + 3, 2, json::parse(R"js({"type": "ObjectNodeAttributes", "name": "O(3)", "position": [1.0, 1.0, 0.4],
      "semantic_label": 16, "bounding_box": {"type": "AABB", "min": [0.5, 0.6, 0.0], "max": [1.5, 1.4, 0.8],
      "world_P_center": [1.0, 1.0, 0.4], "world_R_center": {"w": 1.0, "x": 0.0, "y": 0.0, "z": 0.0}}})js"));
  node(O + 4, 2, json::parse(R"js({"type": "ObjectNodeAttributes", "name": "O(4)", "position": [1.0, 1.0, 0.85],
      "semantic_label": 2, "bounding_box": {"type": "AABB", "min": [0.9, 0.9, 0.8], "max": [1.1, 1.1, 0.9]}})js"));
  node(a, 2, json::parse(R"js({"type": "AgentNodeAttributes", "position": [0, 0, 0]})js"));
  node(p + 1, 3, json::parse(R"js({"type": "PlaceNodeAttributes", "position": [0.0, 0.0, 1.0]})js"));
  node(p + 2, 3, json::parse(R"js({"type": "PlaceNodeAttributes", "position": [3.0, 0.0, 1.0]})js"));
  node(p + 3, 3, json::parse(R"js({"type": "PlaceNodeAttributes", "position": [3.0, 2.0, 1.0]})js"));
  node(R, 4,
      json::parse(
          R"js({"type": "RoomNodeAttributes", "name": "R(0)", "position": [1.5, 1, 1], "semantic_label": 0})js"));
  // The last edge goes to a node the file lacks: it is dropped.
  for (const auto& [s, t] : std::vector<std::pair<std::uint64_t, std::uint64_t>>{
           {O + 3, p + 1}, {O + 4, p + 1}, {R, p + 1}, {R, p + 2}, {R, p + 3}, {p + 1, O + 77}})
    doc["edges"].push_back({{"source", s}, {"target", t}});
  return doc;
}

TEST(SparkDsg, ImportsTheLegacyFormatWithGivenLabels) {
  csg::io::SparkDsgOptions opts;
  opts.object_labels = {{2, "books"}, {16, "table"}};
  const Scene s = csg::io::import_spark_dsg_json(legacy_doc(), "dir/legacy_dsg.json", opts);
  EXPECT_EQ(s.id, "legacy_dsg");
  ASSERT_EQ(s.objects.size(), 2u);
  const csg::Object& table = s.get_object("O(3)");
  EXPECT_EQ(table.category, "table");
  EXPECT_NEAR(table.box.size.x(), 1.0, 1e-12);  // max - min
  EXPECT_NEAR(table.box.size.y(), 0.8, 1e-12);
  const csg::Object& books = s.get_object("O(4)");
  EXPECT_EQ(books.category, "books");
  EXPECT_EQ(books.role, Role::movable);            // "books" is an alias of book
  EXPECT_NEAR(books.box.center.z(), 0.85, 1e-12);  // no world_P_center: (min + max) / 2
  EXPECT_EQ(books.parent, "O(3)");
  ASSERT_EQ(s.rooms.size(), 1u);
  EXPECT_EQ(s.rooms[0].type, "unknown");  // legacy files name no room labels
  EXPECT_EQ(table.room, "R(0)");
  // Without labels the objects are named by their label numbers.
  EXPECT_EQ(csg::io::import_spark_dsg_json(legacy_doc(), "legacy_dsg.json").get_object("O(3)").category, "label_16");
}

TEST(SparkDsg, RefusesBrokenGraphsByField) {
  auto err = [](const json& doc) { return catch_error([&] { csg::io::import_spark_dsg_json(doc, "g.json"); }); };
  json d = legacy_doc();
  d.erase("layer_ids");
  Error e = err(d);
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_EQ(e.field(), "layer_keys");

  d = legacy_doc();
  d["layer_ids"] = {3, 4, 5};
  e = err(d);
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_EQ(e.field(), "layer_ids");
  EXPECT_NE(e.problem().find("objects layer"), std::string::npos);

  d = legacy_doc();
  d["nodes"][3]["layer"] = 7;
  e = err(d);
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_EQ(e.field(), "nodes[3].layer");

  d = legacy_doc();
  d["nodes"][0]["attributes"]["bounding_box"]["max"][1] = 0.1;  // below min 0.6
  e = err(d);
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_EQ(e.field(), "nodes[0].attributes.bounding_box.max");

  json c = csg::io::read_json_file(kFixture.string());
  c["nodes"][20]["attributes"]["bounding_box"]["dimensions"][0] = -1.0;
  ASSERT_EQ(c["nodes"][20]["layer"], 2);
  e = err(c);
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_EQ(e.field(), "nodes[20].attributes.bounding_box.dimensions");
  c = csg::io::read_json_file(kFixture.string());
  c["nodes"][20]["attributes"]["bounding_box"]["dimensions"] = nullptr;
  c["nodes"][20]["attributes"]["bounding_box"].erase("min");
  e = err(c);
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_EQ(e.field(), "nodes[20].attributes.bounding_box.dimensions");
  c = csg::io::read_json_file(kFixture.string());
  c["nodes"][20]["attributes"]["bounding_box"]["type"] = "SPHERE";
  EXPECT_EQ(err(c).code(), ErrorCode::invalid);
  c = csg::io::read_json_file(kFixture.string());
  c["nodes"][21]["id"] = c["nodes"][20]["id"];
  e = err(c);
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_EQ(e.field(), "nodes[21].id");
  c = csg::io::read_json_file(kFixture.string());
  c["SPARK_DSG_header"]["version"]["major"] = 2;
  EXPECT_EQ(err(c).code(), ErrorCode::version);
  c = csg::io::read_json_file(kFixture.string());
  c["metadata"]["labelspaces"]["_l2p0"][0] = {1};
  e = err(c);
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_EQ(e.field(), "metadata.labelspaces._l2p0[0]");
}

TEST(SparkDsg, LabelFiles) {
  using csg::io::parse_label_names;
  const std::string flow =
      "total_semantic_labels: 3\nlabel_names:\n  - {label: 0, name: unknown}  # none\n"
      "  - {label: 1, name: \"coffee table\"}\n  - {label: 2, name: 'books'}\ndynamic_labels: [2]\n";
  const auto a = parse_label_names(flow, "space.yaml");
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a.at(1), "coffee table");
  EXPECT_EQ(a.at(2), "books");
  const std::string block = "label_names:\n- label: 4\n  name: sofa\n- name: bed\n  label: 5\nother: 1\n";
  const auto b = parse_label_names(block, "space.yml");
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b.at(5), "bed");
  const auto c = parse_label_names("label,name\n# comment\n3,chair\n7,\"lamp, floor\"\n", "labels.csv");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.at(7), "lamp, floor");

  Error e = catch_error([&] { parse_label_names("label_names:\n  - {label: x, name: a}\n", "s.yaml"); });
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_EQ(e.field(), "line 2.label");
  e = catch_error(
      [&] { parse_label_names("label_names:\n  - {label: 1, name: a}\n  - {label: 1, name: b}\n", "s.yaml"); });
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_EQ(e.field(), "line 3.label");
  e = catch_error([&] { parse_label_names("label_names:\n  - {label: 1}\n", "s.yaml"); });
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_EQ(e.field(), "line 2");
  e = catch_error([&] { parse_label_names("labels:\n  - 1\n", "s.yaml"); });
  EXPECT_EQ(e.code(), ErrorCode::parse);
  e = catch_error([&] { parse_label_names("1,chair\n2,table,extra\n", "l.csv"); });
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_EQ(e.field(), "line 2");
  e = catch_error([&] { parse_label_names("1,chair\n2,\n", "l.csv"); });
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_EQ(e.field(), "line 2.name");
  // Names end up in JSON output, which must be UTF-8 (a fuzzer's finding).
  e = catch_error([&] { parse_label_names("label_names:\n  - {label: 1, name: mug\xff}\n", "s.yaml"); });
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_NE(e.problem().find("UTF-8"), std::string::npos);
}

TEST(SparkDsg, LoaderDetectsTheFormatAndUsesTheLabelFile) {
  TempDir tmp;
  write_text(tmp / "legacy_dsg.json", legacy_doc().dump());
  write_text(tmp / "labels.csv", "16,table\n2,books\n");
  EXPECT_STREQ(csg::io::detect_format((tmp / "legacy_dsg.json").string()).name, "spark-dsg");
  csg::io::LoadOptions opts;
  opts.labels = (tmp / "labels.csv").string();
  const auto scenes = csg::io::load_scenes((tmp / "legacy_dsg.json").string(), opts);
  ASSERT_EQ(scenes.size(), 1u);
  EXPECT_EQ(scenes[0].get_object("O(3)").category, "table");
  opts.labels = (tmp / "missing.csv").string();
  EXPECT_EQ(catch_error([&] { csg::io::load_scenes((tmp / "legacy_dsg.json").string(), opts); }).code(), ErrorCode::io);
}

// ---- the public examples ----------------------------------------------------------------------

TEST(SparkDsgData, SharedExamplesImportWithRoomsAndLabelledObjects) {
  CSG_REQUIRE_DATA("spark_dsg/apartment_dsg.json");
  const fs::path dir = data_dir() / "spark_dsg";
  const auto labels = csg::io::load_label_names((dir / "label_spaces/uhumans2_apartment_label_space.yaml").string());
  EXPECT_EQ(labels.size(), 21u);
  EXPECT_EQ(labels.at(5), "chair");
  for (const char* name : {"apartment_dsg.json", "apartment_igx_dsg.json"}) {
    SCOPED_TRACE(name);
    // Independent counts from the raw JSON: object nodes (layer 2, not agents) and room nodes.
    const json raw = csg::io::read_json_file((dir / name).string());
    std::size_t raw_objects = 0, raw_rooms = 0;
    for (const json& n : raw["nodes"]) {
      if (n["layer"] == 2 && n["attributes"]["type"] == "ObjectNodeAttributes") ++raw_objects;
      if (n["layer"] == 4) ++raw_rooms;
    }
    csg::io::SparkDsgOptions opts;
    opts.object_labels = labels;
    const Scene s = csg::io::import_spark_dsg((dir / name).string(), opts);
    EXPECT_EQ(s.objects.size(), raw_objects);
    EXPECT_EQ(s.rooms.size(), raw_rooms);
    EXPECT_GE(s.rooms.size(), 1u);
    std::size_t with_room = 0, polygons = 0;
    for (const csg::Object& o : s.objects) {
      EXPECT_EQ(o.category.rfind("label_", 0), std::string::npos) << o.id << " " << o.category;
      with_room += !o.room.empty();
    }
    for (const csg::Room& r : s.rooms) polygons += r.polygon.size() >= 3;
    EXPECT_EQ(polygons, s.rooms.size());
    EXPECT_GT(with_room, 0u);
    EXPECT_NO_THROW(csg::validate(s));
    std::cout << "[spark-dsg] " << name << ": " << s.objects.size() << " objects (" << s.count(Role::movable)
              << " movable, " << with_room << " in a room), " << s.rooms.size() << " rooms\n";
  }
}

}  // namespace

namespace {

json fixture_doc() { return csg::io::read_json_file(kFixture.string()); }

json& node_named(json& doc, const std::string& name) {
  for (auto& n : doc["nodes"])
    if (n["attributes"].value("name", "") == name) return n;
  ADD_FAILURE() << "no node " << name;
  return doc["nodes"][0];
}

// One object without a name made every id a node symbol and, written back, 7 of 8 ids changed.
TEST(SparkDsg, AnEmptyObjectNameKeepsEveryIdThroughARoundTrip) {
  json doc = fixture_doc();
  node_named(doc, "mug_1")["attributes"]["name"] = "";
  const Scene a = csg::io::import_spark_dsg_json(doc, "unnamed_dsg.json");
  EXPECT_TRUE(a.has_object("O(0)"));
  const Scene b = csg::io::import_spark_dsg_json(json::parse(csg::io::spark_dsg_to_json(a).dump()), "unnamed_dsg.json");
  EXPECT_EQ(csg::io::scene_to_json(a).dump(1), csg::io::scene_to_json(b).dump(1));
}

TEST(SparkDsg, PlacesFarAwayAreRefusedNotAnEmptyRoom) {
  for (const double far : {1e300, 1e7, -2e5}) {
    json doc = fixture_doc();
    std::size_t k = 0;
    for (; k < doc["nodes"].size(); ++k)
      if (doc["nodes"][k]["layer"] == 3) break;
    ASSERT_LT(k, doc["nodes"].size());
    doc["nodes"][k]["attributes"]["position"][0] = far;
    const Error e = catch_error([&] { csg::io::import_spark_dsg_json(doc, "far.json"); });
    EXPECT_EQ(e.code(), ErrorCode::invalid) << far << ": " << e.what();
    EXPECT_EQ(e.field(), "nodes[" + std::to_string(k) + "].attributes.position") << e.what();
  }
}

TEST(SparkDsg, AQuaternionOfHugeComponentsStillRotatesTheBox) {
  const Scene ref = fixture();
  json doc = fixture_doc();
  json& q = node_named(doc, "shelf_1")["attributes"]["bounding_box"]["world_R_center"];
  for (const char* c : {"w", "x", "y", "z"}) q[c] = q[c].get<double>() * 1e200;  // squares overflow
  const Scene s = csg::io::import_spark_dsg_json(doc, "office_dsg.json");
  EXPECT_NEAR(s.get_object("shelf_1").box.size.x(), ref.get_object("shelf_1").box.size.x(), 1e-9);
  EXPECT_NEAR(s.get_object("shelf_1").box.size.x(), 1.4 / std::sqrt(2.0), 1e-9);
}

TEST(SparkDsg, ALabelNamedTwiceInTheGraphsLabelSpaceIsRefused) {
  json doc = fixture_doc();
  json& ls = doc["metadata"]["labelspaces"]["_l2p0"];
  ls.push_back(json::array({ls[0][0], "something else"}));
  const Error e = catch_error([&] { csg::io::import_spark_dsg_json(doc, "twice.json"); });
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_NE(e.problem().find("is named twice"), std::string::npos) << e.what();
  // The same name twice is harmless.
  json same = fixture_doc();
  json& l2 = same["metadata"]["labelspaces"]["_l2p0"];
  l2.push_back(l2[0]);
  EXPECT_NO_THROW(csg::io::import_spark_dsg_json(same, "office_dsg.json"));
}

}  // namespace
