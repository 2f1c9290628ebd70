// Housekeep episodes: the hand-written fixture tests/data/housekeep/val_Tiny_0_int.json (every
// value below worked out by hand from it), the error of every malformed field, detection and
// loading through SceneLoader, and the real episode files of ../shared/data/housekeep.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>

#include "csg/io/housekeep.hpp"
#include "csg/io/load.hpp"
#include "csg_test.hpp"

namespace {

using csg::Error;
using csg::ErrorCode;
using csg::Object;
using csg::Relation;
using csg::Role;
using csg::Scene;
using csg::Vec2;
using csg::Vec3;
using csg::io::json;
using namespace csg::test;

const fs::path kFixture = source_dir() / "tests/data/housekeep/val_Tiny_0_int.json";

json fixture() { return csg::io::read_json_file(kFixture.string()); }

std::vector<Scene> import(const json& doc) { return csg::io::import_housekeep_json(doc, "bad.json"); }

void expect_box(const Object& o, Vec3 center, Vec3 size) {
  EXPECT_LT((o.box.center - center).norm(), 1e-9) << o.id << " centre " << o.box.center.transpose();
  EXPECT_LT((o.box.size - size).norm(), 1e-9) << o.id << " size " << o.box.size.transpose();
}

void expect_rect(const csg::Room& r, double x0, double x1, double y0, double y1) {
  ASSERT_EQ(r.polygon.size(), 4u) << r.id;
  const csg::Polygon want = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  for (std::size_t k = 0; k < 4; ++k) EXPECT_LT((r.polygon[k] - want[k]).norm(), 1e-9) << r.id << " vertex " << k;
}

void expect_error(const json& doc, ErrorCode code, const std::string& field, const std::string& words) {
  const Error e = catch_error([&] { import(doc); });
  EXPECT_EQ(e.code(), code) << e.what();
  EXPECT_EQ(e.file(), "bad.json") << e.what();
  EXPECT_EQ(e.field(), field) << e.what();
  EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
}

TEST(Housekeep, Helpers) {
  EXPECT_EQ(csg::io::housekeep_room_type("childs_room_0"), "childs_room");
  EXPECT_EQ(csg::io::housekeep_room_type("living_room_12"), "living_room");
  EXPECT_EQ(csg::io::housekeep_room_type("bathroom"), "bathroom");
  EXPECT_EQ(csg::io::housekeep_room_type("room_x"), "room_x");
  EXPECT_EQ(csg::io::housekeep_house_name("../shared/data/housekeep/episodes/val_Ihlen_1_int.json.gz"), "Ihlen_1");
  EXPECT_EQ(csg::io::housekeep_house_name("data/scene_datasets/igibson/scenes/Merom_1_int.glb"), "Merom_1");
  EXPECT_EQ(csg::io::housekeep_house_name("Pomaria_0_int.json"), "Pomaria_0");
  for (const char* c : {"fridge", "bottom_cabinet", "top_cabinet", "bottom_cabinet_no_top", "dishwasher", "washer",
           "dryer", "oven", "microwave", "chest"})
    EXPECT_TRUE(csg::io::housekeep_closed_storage(c)) << c;
  for (const char* c : {"counter", "table", "shelf", "sink", "bed", "carpet", "coffee_table", "trash_can", "basket"})
    EXPECT_FALSE(csg::io::housekeep_closed_storage(c)) << c;
  // Habitat's agent looks along -z, which is library +y: yaw pi/2 without a turn; a turn of theta
  // about +y (counter-clockwise seen from above, y up) adds theta.
  const double h = std::sqrt(0.5);
  EXPECT_NEAR(*csg::io::habitat_agent_yaw(0, 0, 0, 1), std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(*csg::io::habitat_agent_yaw(0, h, 0, h), std::numbers::pi, 1e-12);
  EXPECT_NEAR(*csg::io::habitat_agent_yaw(0, -h, 0, h), 0.0, 1e-12);
  EXPECT_NEAR(*csg::io::habitat_agent_yaw(0, 1, 0, 0), -std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(*csg::io::habitat_agent_yaw(0, 2 * h, 0, 2 * h), std::numbers::pi, 1e-12);  // not normalised
  EXPECT_FALSE(csg::io::habitat_agent_yaw(0, 0, 0, 0));
  EXPECT_FALSE(csg::io::habitat_agent_yaw(h, 0, 0, h));  // looking straight up
  EXPECT_EQ(csg::io::habitat_to_library(Vec3(1, 2, 3)), Vec3(1, -3, 2));
}

TEST(Housekeep, FixtureEpisode) {
  const std::vector<Scene> scenes = csg::io::import_housekeep(kFixture.string());
  ASSERT_EQ(scenes.size(), 2u);
  const Scene& s = scenes[0];
  EXPECT_EQ(s.id, "Tiny_0/ep0");
  EXPECT_EQ(s.source, "housekeep");
  // Rooms sorted by id; rectangles around their receptacles' footprints, 0.5 m margin.
  ASSERT_EQ(s.rooms.size(), 2u);
  EXPECT_EQ(s.rooms[0].id, "kitchen_0");
  EXPECT_EQ(s.rooms[0].type, "kitchen");
  expect_rect(s.rooms[0], 0.1, 5.9, 0.1, 1.9);
  EXPECT_EQ(s.rooms[1].id, "living_room_0");
  EXPECT_EQ(s.rooms[1].type, "living_room");
  expect_rect(s.rooms[1], 0.5, 4.41, 3.0, 6.0);

  ASSERT_EQ(s.objects.size(), 10u);
  EXPECT_EQ(s.count(Role::stationary), 7u);
  const Object& fridge = s.get_object("kitchen_0-fridge_1_0");
  EXPECT_EQ(fridge.category, "fridge");
  EXPECT_EQ(fridge.role, Role::stationary);
  EXPECT_EQ(fridge.room, "kitchen_0");
  EXPECT_TRUE(fridge.openable);
  EXPECT_FALSE(fridge.is_open);
  EXPECT_LT((fridge.position - Vec3(1.0, 1.0, 0.9)).norm(), 1e-12);
  expect_box(fridge, {1.0, 1.0, 0.9}, {0.8, 0.8, 1.8});  // origin 0.9 m up: floor to 1.8 m
  const Object& counter = s.get_object("kitchen_0-counter_2_0");
  EXPECT_FALSE(counter.openable);
  expect_box(counter, {3.0, 1.0, 0.45}, {2.0, 0.6, 0.9});
  expect_box(s.get_object("living_room_0-sofa_3_0"), {2.0, 5.0, 0.4}, {2.0, 1.0, 0.8});
  // Origin 1.6 m up: 3.2 m > 2.4 m, a wall-mounted item, 0.5 m tall around its origin.
  expect_box(s.get_object("living_room_0-picture_4_0"), {3.9, 5.0, 1.6}, {0.02, 0.6, 0.5});
  // Origin 5 mm up: at least 2 cm tall.
  expect_box(s.get_object("living_room_0-carpet_5_0"), {2.0, 4.0, 0.01}, {2.0, 1.0, 0.02});
  const Object& window = s.get_object("None-window_6_0");
  EXPECT_TRUE(window.room.empty());  // "None-": in no room
  expect_box(window, {0.0, 3.0, 1.5}, {0.1, 1.0, 0.5});
  EXPECT_TRUE(s.get_object("kitchen_0-bottom_cabinet_7_0").openable);

  const Object& mug = s.get_object("mug_1");
  EXPECT_EQ(mug.role, Role::movable);
  EXPECT_EQ(mug.category, "mug");
  EXPECT_EQ(mug.parent, "kitchen_0-counter_2_0");
  EXPECT_EQ(mug.relation, Relation::on);
  EXPECT_EQ(mug.room, "kitchen_0");
  expect_box(mug, {3.0, 1.0, 0.95}, {0.2, 0.2, 0.2});
  EXPECT_EQ(mug.acceptable, (std::vector<std::string>{"kitchen_0-counter_2_0", "kitchen_0-bottom_cabinet_7_0"}));
  const Object& apple = s.get_object("apple_1");
  EXPECT_EQ(apple.parent, "kitchen_0-fridge_1_0");
  EXPECT_EQ(apple.relation, Relation::in);  // closed storage
  EXPECT_EQ(apple.acceptable, (std::vector<std::string>{"kitchen_0-fridge_1_0"}));
  const Object& book = s.get_object("book_1");
  EXPECT_EQ(book.parent, "living_room_0-sofa_3_0");
  EXPECT_EQ(book.room, "living_room_0");
  EXPECT_TRUE(book.acceptable.empty());  // its end_matrix column has no 1

  ASSERT_TRUE(s.robot);
  EXPECT_LT((s.robot->position - Vec2(2.0, 3.2)).norm(), 1e-12);
  EXPECT_NEAR(s.robot->yaw, std::numbers::pi, 1e-12);
  EXPECT_NE(s.room_at(s.robot->position), nullptr);

  // The second episode: its own receptacles, the mug in the cabinet.
  const Scene& t = scenes[1];
  EXPECT_EQ(t.id, "Tiny_0/ep7");
  ASSERT_EQ(t.rooms.size(), 2u);
  expect_rect(t.rooms[0], 1.5, 5.9, 0.2, 1.8);
  expect_rect(t.rooms[1], 0.5, 3.5, 4.0, 6.0);
  EXPECT_EQ(t.get_object("mug_1").parent, "kitchen_0-bottom_cabinet_7_0");
  EXPECT_EQ(t.get_object("mug_1").relation, Relation::in);
  EXPECT_EQ(t.get_object("mug_1").acceptable,
      (std::vector<std::string>{"kitchen_0-counter_2_0", "kitchen_0-bottom_cabinet_7_0"}));
  EXPECT_NEAR(t.robot->yaw, std::numbers::pi / 2, 1e-12);
}

TEST(Housekeep, DetectedAndLoadedThroughSceneLoader) {
  EXPECT_EQ(&csg::io::detect_format(kFixture.string()), csg::io::find_importer("housekeep"));
  // The gzip-compressed file reads the same.
  TempDir tmp;
  const fs::path gz = tmp / "val_Tiny_0_int.json.gz";
  ASSERT_EQ(run("gzip -c " + quote(kFixture.string()) + " > " + quote(gz.string())).exit_code, 0);
  const std::vector<Scene> a = csg::io::load_scenes(kFixture.string());
  const std::vector<Scene> b = csg::io::load_scenes(gz.string());
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(b.size(), 2u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    ASSERT_EQ(a[i].objects.size(), b[i].objects.size());
    for (std::size_t k = 0; k < a[i].objects.size(); ++k)
      EXPECT_EQ(a[i].objects[k].box.center, b[i].objects[k].box.center);
  }
  // The episode range of the loader (csg-build --episodes N: 0..N).
  csg::io::LoadOptions opts;
  opts.episode_last = 0;
  const std::vector<Scene> first = csg::io::load_scenes(kFixture.string(), opts);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].id, "Tiny_0/ep0");
  // Without a scene_id the file names the house.
  json doc = fixture();
  for (json& e : doc["episodes"]) e.erase("scene_id");
  EXPECT_EQ(csg::io::import_housekeep_json(doc, "episodes/train_Other_3_int.json")[1].id, "Other_3/ep7");
}

TEST(Housekeep, BadFieldsAreNamed) {
  const std::string pk = "episodes[0].recs_packers.kitchen_0-fridge_1_0.urdf";
  {
    json d = fixture();
    d["episodes"][0]["start_matrix"].erase(6);
    expect_error(d, ErrorCode::invalid, "episodes[0].start_matrix", "has 6 rows; recs_keys has 7 receptacles");
  }
  {
    json d = fixture();
    d["episodes"][0]["end_matrix"][2].erase(0);
    expect_error(d, ErrorCode::invalid, "episodes[0].end_matrix[2]", "has 2 entries; objs_keys has 3 objects");
  }
  {
    json d = fixture();
    d["episodes"][0]["start_matrix"][1][0] = 0.5;
    expect_error(d, ErrorCode::invalid, "episodes[0].start_matrix[1][0]", "expected 0 or 1");
  }
  {
    json d = fixture();
    d["episodes"][0]["start_matrix"][2][0] = 1.0;  // the mug on the counter and on the sofa
    expect_error(d, ErrorCode::invalid, "episodes[0].start_matrix", "'mug_1' (column 0) has 2 start receptacles");
  }
  {
    json d = fixture();
    d["episodes"][0]["start_matrix"][2][2] = 0.0;  // the book nowhere
    expect_error(d, ErrorCode::invalid, "episodes[0].start_matrix", "'book_1' (column 2) has 0 start receptacles");
  }
  {
    json d = fixture();
    d["episodes"][0]["start_matrix"][0][1] = "1";
    expect_error(d, ErrorCode::parse, "episodes[0].start_matrix[0][1]", "expected a number");
  }
  {
    json d = fixture();
    d["episodes"][0]["end_matrix"][0][1] = std::numeric_limits<double>::quiet_NaN();
    expect_error(d, ErrorCode::invalid, "episodes[0].end_matrix[0][1]", "finite");
  }
  {
    json d = fixture();
    d["episodes"][0]["recs_packers"].erase("kitchen_0-fridge_1_0.urdf");
    expect_error(d, ErrorCode::parse, pk, "missing");
  }
  {
    json d = fixture();
    d["episodes"][0]["recs_packers"]["kitchen_0-fridge_1_0.urdf"]["size"] = {0.8, -0.1};
    expect_error(d, ErrorCode::invalid, pk + ".size", ">= 0");
  }
  {
    json d = fixture();
    d["episodes"][0]["recs_packers"]["kitchen_0-fridge_1_0.urdf"].erase("bottom_left");
    expect_error(d, ErrorCode::parse, pk + ".bottom_left", "missing");
  }
  {
    json d = fixture();
    d["episodes"][0]["recs_pos"][3][1] = std::numeric_limits<double>::infinity();
    expect_error(d, ErrorCode::invalid, "episodes[0].recs_pos[3][1]", "finite");
  }
  {
    json d = fixture();
    d["episodes"][0]["recs_cats"].erase(6);
    expect_error(d, ErrorCode::invalid, "episodes[0].recs_cats", "has 6 entries; recs_keys has 7 receptacles");
  }
  {
    json d = fixture();
    d["episodes"][0]["objs_pos"].erase(0);
    expect_error(d, ErrorCode::invalid, "episodes[0].objs_pos", "has 2 entries; objs_keys has 3 objects");
  }
  {
    json d = fixture();
    d["episodes"][0].erase("objs_cats");
    expect_error(d, ErrorCode::parse, "episodes[0].objs_cats", "missing");
  }
  {
    json d = fixture();
    d["episodes"][0].erase("end_matrix");
    expect_error(d, ErrorCode::parse, "episodes[0].end_matrix", "missing");
  }
  {
    json d = fixture();
    d["episodes"][0]["recs_keys"][5] = "window_6_0.urdf";
    expect_error(d, ErrorCode::invalid, "episodes[0].recs_keys[5]", "is not ROOM-NAME");
  }
  {
    json d = fixture();
    d["episodes"][0]["recs_keys"][1] = "kitchen_0-fridge_1_0.urdf";
    expect_error(d, ErrorCode::invalid, "episodes[0].recs_keys[1]", "duplicate receptacle 'kitchen_0-fridge_1_0'");
  }
  {
    json d = fixture();
    d["episodes"][0]["objs_keys"][2] = "mug_1";
    expect_error(d, ErrorCode::invalid, "episodes[0].objs_keys[2]", "duplicate object 'mug_1'");
  }
  {
    json d = fixture();
    d["episodes"][1]["episode_id"] = 0;
    expect_error(d, ErrorCode::invalid, "episodes[1].episode_id", "'Tiny_0/ep0' again");
  }
  {
    json d = fixture();
    d["episodes"][0]["start_rotation"] = {0, 0, 0};
    expect_error(d, ErrorCode::invalid, "episodes[0].start_rotation", "quaternion");
  }
  {
    json d = fixture();
    d["episodes"][0]["objs_pos"][1] = "here";
    expect_error(d, ErrorCode::parse, "episodes[0].objs_pos[1]", "got a string");
  }
  expect_error(json::object({{"episodes", 3}}), ErrorCode::parse, "episodes", "expected an array");
  expect_error(json::array(), ErrorCode::parse, "", "expected an object");
}

// ---- the real episode files -------------------------------------------------------------------

struct RawCounts {
  std::size_t episodes = 0, receptacles = 0, objects = 0, acceptable = 0, in_storage = 0;
};

// Counts straight from the raw JSON, independently of the importer.
RawCounts raw_counts(const json& doc) {
  RawCounts c;
  for (const json& e : doc["episodes"]) {
    ++c.episodes;
    c.receptacles += e["recs_keys"].size();
    c.objects += e["objs_keys"].size();
    for (const json& row : e["end_matrix"])
      for (const json& v : row) c.acceptable += v.get<double>() == 1.0;
    const auto& cats = e["recs_cats"];
    for (std::size_t i = 0; i < cats.size(); ++i) {
      const std::string cat = cats[i].get<std::string>();
      const bool storage = cat.find("cabinet") != std::string::npos || cat == "fridge" || cat == "dishwasher" ||
                           cat == "washer" || cat == "dryer" || cat == "oven" || cat == "chest";
      for (const json& v : e["start_matrix"][i]) c.in_storage += storage && v.get<double>() == 1.0;
    }
  }
  return c;
}

void check_file(const std::string& name, std::size_t expected_episodes) {
  const fs::path p = data_dir() / "housekeep/episodes" / name;
  const json doc = csg::io::read_json_file(p.string());
  const RawCounts raw = raw_counts(doc);
  const std::vector<Scene> scenes = csg::io::load_scenes(p.string());
  ASSERT_EQ(scenes.size(), expected_episodes) << name;
  RawCounts got;
  std::size_t robot_in_room = 0, standing = 0, near_top = 0;
  for (const Scene& s : scenes) {
    ++got.episodes;
    got.receptacles += s.count(Role::stationary);
    got.objects += s.count(Role::movable);
    for (const Object& o : s.objects) {
      got.acceptable += o.acceptable.size();
      got.in_storage += o.relation == Relation::in;
      if (o.role != Role::movable) continue;
      // The box rule: an object on a standing receptacle sits near the top of the receptacle's box.
      const Object& r = s.get_object(o.parent);
      if (r.box.center.z() - 0.5 * r.box.size.z() == 0.0) {
        ++standing;
        const double top = r.box.center.z() + 0.5 * r.box.size.z();
        near_top += o.position.z() >= top - 0.05 && o.position.z() <= top + 0.4;
      }
    }
    robot_in_room += s.robot && s.room_at(s.robot->position) != nullptr;
  }
  EXPECT_EQ(got.receptacles, raw.receptacles) << name;
  EXPECT_EQ(got.objects, raw.objects) << name;
  EXPECT_EQ(got.acceptable, raw.acceptable) << name;
  EXPECT_EQ(got.in_storage, raw.in_storage) << name;
  EXPECT_EQ(robot_in_room, scenes.size()) << name;
  EXPECT_GE(static_cast<double>(near_top), 0.8 * static_cast<double>(standing)) << name;
  std::cout << name << ": " << scenes.size() << " episodes, " << got.receptacles << " receptacles, " << got.objects
            << " objects (" << got.in_storage << " in closed storage), " << got.acceptable
            << " acceptable placements; objects within [top - 5 cm, top + 40 cm] of their standing receptacle: "
            << near_top << " / " << standing << "\n";
}

TEST(HousekeepData, ValFilesMatchTheRawJson) {
  CSG_REQUIRE_DATA("housekeep/episodes/val_Ihlen_1_int.json.gz");
  check_file("val_Ihlen_1_int.json.gz", 200);
  check_file("val_Merom_1_int.json.gz", 200);
}

TEST(HousekeepData, TrainFilesMatchTheRawJson) {
  CSG_REQUIRE_DATA("housekeep/episodes/train_Pomaria_0_int.json.gz");
  check_file("train_Benevolence_2_int.json.gz", 1000);
  check_file("train_Pomaria_0_int.json.gz", 1000);
  check_file("train_Pomaria_2_int.json.gz", 1000);
}

}  // namespace
