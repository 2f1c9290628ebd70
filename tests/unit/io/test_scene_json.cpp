// The csg-scene format: header checks, lossless round trip, and every validation error naming
// the file and the field.
#include <gtest/gtest.h>

#include "csg/io/scene_json.hpp"
#include "csg_test.hpp"

namespace {

using namespace csg;
using csg::test::TempDir;

const char* kMinimal = R"({
  "header": {"format": "csg-scene", "version": 1, "units": "m", "up_axis": "z", "floor_plane": "xy"},
  "scene": {"id": "mini"},
  "rooms": [{"id": "k", "type": "kitchen", "polygon": [[0,0],[4,0],[4,3],[0,3]]}],
  "objects": [
    {"id": "counter", "category": "CounterTop", "role": "stationary",
     "box": {"center": [1, 0.3, 0.45], "size": [2, 0.6, 0.9]}, "room": "k"},
    {"id": "mug", "category": "Mug", "role": "movable", "position": [1.2, 0.3, 0.95],
     "box": {"center": [1.2, 0.3, 0.95], "size": [0.1, 0.1, 0.1]}, "yaw": 0.3333333333333333,
     "parent": "counter", "relation": "on", "room": "k"},
    {"id": "fridge", "category": "Fridge", "role": "stationary", "openable": true, "open": false,
     "box": {"center": [3.5, 0.4, 0.9], "size": [0.8, 0.8, 1.8]}, "asset": "Fridge_1"},
    {"id": "lighter", "category": "lighter", "role": "movable", "asset": "0123456789abcdef0123456789abcdef",
     "asset_unknown": true, "box": {"center": [1.5, 0.3, 0.95], "size": [0.2, 0.2, 0.2]}}
  ],
  "robot": {"position": [2, 2], "yaw": 1.5707963267948966}
})";

Scene parse(const std::string& text, const std::string& file = "in.json") {
  return io::scene_from_json(io::parse_json(text, file), file);
}

// Replaces the first occurrence of `from` in the minimal scene.
std::string mutate(const std::string& from, const std::string& to) {
  std::string s = kMinimal;
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  s.replace(pos, from.size(), to);
  return s;
}

void expect_error(const std::string& text, ErrorCode code, const std::string& field, const std::string& words) {
  try {
    parse(text, "bad.json");
    FAIL() << "accepted a scene that should fail at " << field;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), code) << e.what();
    EXPECT_EQ(e.file(), "bad.json") << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(SceneJson, ParsesEveryField) {
  const Scene s = parse(kMinimal);
  EXPECT_EQ(s.id, "mini");
  ASSERT_EQ(s.rooms.size(), 1u);
  EXPECT_EQ(s.rooms[0].polygon.size(), 4u);
  ASSERT_EQ(s.objects.size(), 4u);
  const Object& mug = s.get_object("mug");
  EXPECT_EQ(mug.role, Role::movable);
  EXPECT_EQ(mug.parent, "counter");
  EXPECT_EQ(mug.relation, Relation::on);
  ASSERT_TRUE(mug.yaw.has_value());
  EXPECT_DOUBLE_EQ(*mug.yaw, 1.0 / 3.0);
  // position defaults to the box centre
  EXPECT_EQ(s.get_object("counter").position, Vec3(1, 0.3, 0.45));
  EXPECT_TRUE(s.get_object("fridge").openable);
  EXPECT_EQ(s.get_object("fridge").asset, "Fridge_1");
  EXPECT_FALSE(s.get_object("fridge").asset_unknown);
  EXPECT_TRUE(s.get_object("lighter").asset_unknown);
  ASSERT_TRUE(s.robot.has_value());
  EXPECT_EQ(s.count(Role::stationary), 2u);
}

TEST(SceneJson, RoundTripIsLossless) {
  TempDir tmp;
  const Scene a = parse(kMinimal);
  io::save_scene(a, (tmp / "a.json").string());
  const Scene b = io::load_scene((tmp / "a.json").string());
  io::save_scene(b, (tmp / "b.json").string());
  EXPECT_EQ(csg::test::read_text(tmp / "a.json"), csg::test::read_text(tmp / "b.json"));
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_EQ(a.objects[i].position, b.objects[i].position);  // bit-exact doubles
    EXPECT_EQ(a.objects[i].box.size, b.objects[i].box.size);
    EXPECT_EQ(a.objects[i].yaw, b.objects[i].yaw);
    EXPECT_EQ(a.objects[i].asset_unknown, b.objects[i].asset_unknown);
  }
  // Written only when set, so files of sources without an asset database keep their bytes.
  const std::string text = csg::test::read_text(tmp / "a.json");
  EXPECT_EQ(text.find("asset_unknown"), text.rfind("asset_unknown"));
  EXPECT_EQ(a.robot->yaw, b.robot->yaw);
}

TEST(SceneJson, HeaderIsChecked) {
  expect_error(R"({"objects": []})", ErrorCode::version, "header", "not a csg-scene file");
  expect_error(mutate(R"("format": "csg-scene")", R"("format": "csg-model")"), ErrorCode::version, "header.format",
      "expected 'csg-scene'");
  expect_error(mutate(R"("version": 1)", R"("version": 99)"), ErrorCode::version, "header.version", "upgrade libcsg");
  expect_error(mutate(R"("up_axis": "z")", R"("up_axis": "y")"), ErrorCode::invalid, "header.up_axis", "z-up");
  expect_error("[1, 2]", ErrorCode::parse, "", "expected a JSON object");
}

TEST(SceneJson, BadContentNamesTheField) {
  expect_error(mutate(R"("size": [2, 0.6, 0.9])", R"("size": [2, -0.6, 0.9])"), ErrorCode::invalid,
      "objects[0].box.size", ">= 0");
  expect_error(mutate(R"("size": [2, 0.6, 0.9])", R"("size": [2, 0.6])"), ErrorCode::parse, "objects[0].box.size",
      "array of 3 numbers");
  expect_error(mutate(R"("center": [1, 0.3, 0.45])", R"("center": [1, "x", 0.45])"), ErrorCode::parse,
      "objects[0].box.center[1]", "expected a number, got a string");
  // 1e400 is valid JSON syntax but no finite double: rejected while parsing, naming the literal.
  expect_error(mutate(R"("center": [1, 0.3, 0.45])", R"("center": [1, 1e400, 0.45])"), ErrorCode::invalid, "", "1e400");
  expect_error(mutate(R"("center": [1, 0.3, 0.45])", R"("center": [1, 1e308, 0.45])"), ErrorCode::invalid,
      "objects[0].box.center", "1e5");
  expect_error(mutate(R"("id": "mug")", R"("id": "counter")"), ErrorCode::invalid, "objects[1].id", "duplicate");
  expect_error(mutate(R"("parent": "counter")", R"("parent": "shelf")"), ErrorCode::invalid, "objects[1].parent",
      "does not exist");
  expect_error(
      mutate(R"("parent": "counter")", R"("parent": "mug")"), ErrorCode::invalid, "objects[1].parent", "own parent");
  expect_error(mutate(R"("relation": "on")", R"("relation": "under")"), ErrorCode::invalid, "objects[1].relation",
      "'on' or 'in'");
  expect_error(mutate(R"("role": "movable")", R"("role": "small")"), ErrorCode::invalid, "objects[1].role",
      "'stationary' or 'movable'");
  expect_error(
      mutate(R"("room": "k"},)", R"("room": "attic"},)"), ErrorCode::invalid, "objects[0].room", "does not exist");
  expect_error(mutate(R"("category": "Mug", )", ""), ErrorCode::parse, "objects[1].category", "missing");
  expect_error(mutate(R"("id": "mini")", R"("id": 7)"), ErrorCode::parse, "scene.id", "expected a string");
}

TEST(SceneJson, ParentCycleIsAnError) {
  std::string s = mutate(R"("room": "k"},
    {"id": "mug")",
      R"("room": "k", "parent": "mug", "relation": "on"},
    {"id": "mug")");
  expect_error(s, ErrorCode::invalid, "objects[0].parent", "cycle");
}

TEST(SceneJson, MalformedTextIsAParseError) {
  const std::string text = kMinimal;
  try {
    parse(text.substr(0, text.size() / 2), "cut.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::parse);
    EXPECT_NE(std::string(e.what()).find("cut.json: malformed JSON"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse(""), Error);
  EXPECT_THROW(parse("{\"header\": \"\xff\xfe\"}"), Error);  // not UTF-8
}

// The mug belongs on the counter or in the fridge (Object::acceptable).
std::string with_acceptable(const std::string& list) {
  return mutate(R"("parent": "counter", "relation": "on", "room": "k"})",
      R"("parent": "counter", "relation": "on", "room": "k", "acceptable": )" + list + "}");
}

TEST(SceneJson, AcceptableItemsRoundTrip) {
  TempDir tmp;
  const Scene a = parse(with_acceptable(R"(["fridge", "counter"])"));
  EXPECT_EQ(a.get_object("mug").acceptable, (std::vector<std::string>{"fridge", "counter"}));  // file order
  EXPECT_TRUE(a.get_object("lighter").acceptable.empty());
  io::save_scene(a, (tmp / "a.json").string());
  const Scene b = io::load_scene((tmp / "a.json").string());
  io::save_scene(b, (tmp / "b.json").string());
  EXPECT_EQ(csg::test::read_text(tmp / "a.json"), csg::test::read_text(tmp / "b.json"));
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) EXPECT_EQ(a.objects[i].acceptable, b.objects[i].acceptable);
  // Written only when not empty: the other objects keep their bytes.
  const std::string text = csg::test::read_text(tmp / "a.json");
  EXPECT_EQ(text.find("acceptable"), text.rfind("acceptable"));
  // An empty list reads as "not given" and is not written back.
  const Scene c = parse(with_acceptable("[]"));
  EXPECT_TRUE(c.get_object("mug").acceptable.empty());
  EXPECT_EQ(io::scene_to_json(c).dump().find("acceptable"), std::string::npos);
}

TEST(SceneJson, AcceptableItemsAreChecked) {
  expect_error(with_acceptable(R"(["fridge", "attic"])"), ErrorCode::invalid, "objects[1].acceptable[1]",
      "'attic' does not exist");
  expect_error(with_acceptable(R"(["lighter"])"), ErrorCode::invalid, "objects[1].acceptable[0]",
      "'lighter' is not a stationary item");
  expect_error(with_acceptable(R"(["fridge", "counter", "fridge"])"), ErrorCode::invalid, "objects[1].acceptable[2]",
      "'fridge' is listed twice");
  expect_error(with_acceptable(R"(["mug"])"), ErrorCode::invalid, "objects[1].acceptable[0]", "not a stationary item");
  expect_error(with_acceptable(R"("fridge")"), ErrorCode::parse, "objects[1].acceptable", "expected an array");
  expect_error(with_acceptable("[3]"), ErrorCode::parse, "objects[1].acceptable[0]", "expected a string");
  // Only a movable object has acceptable items.
  expect_error(mutate(R"("asset": "Fridge_1"})", R"("asset": "Fridge_1", "acceptable": ["counter"]})"),
      ErrorCode::invalid, "objects[2].acceptable", "only a movable object");
}

TEST(SceneJson, ShippedExampleSceneLoads) {
  const Scene s = io::load_scene((csg::test::source_dir() / "data/scenes/apartment.json").string());
  EXPECT_GE(s.rooms.size(), 3u);
  EXPECT_GE(s.count(Role::movable), 5u);
  EXPECT_GE(s.count(Role::stationary), 15u);
  // Every object lies in the room it names.
  for (const Object& o : s.objects) {
    ASSERT_FALSE(o.room.empty()) << o.id;
    EXPECT_TRUE(polygon_contains(s.get_room(o.room).polygon, o.position.head<2>())) << o.id;
  }
}

}  // namespace
