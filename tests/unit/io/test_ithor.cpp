// AI2-THOR object-metadata importer: hand-written fixtures for every decision and error, and the
// 120 real iTHOR rooms counted against an independent loop over the raw JSON.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <numbers>
#include <set>

#include "csg/io/ithor.hpp"
#include "csg_test.hpp"

namespace {

using csg::Error;
using csg::ErrorCode;
using csg::Relation;
using csg::Role;
using csg::io::import_ithor_json;
using csg::io::json;

// One AI2-THOR object in Unity coordinates (x, y up, z): pivot, box centre and size.
std::string obj(const std::string& id, const std::string& type, const std::string& center, const std::string& size,
    bool pickupable, const std::string& parents = "null", const std::string& rot_y = "0") {
  return R"({"objectId": ")" + id + R"(", "objectType": ")" + type + R"(", "name": ")" + type + R"(_abc",
    "position": )" +
         center + R"(, "rotation": {"x": 0, "y": )" + rot_y + R"(, "z": 0},
    "axisAlignedBoundingBox": {"center": )" +
         center + R"(, "size": )" + size + R"(},
    "pickupable": )" +
         (pickupable ? "true" : "false") + R"(, "openable": false, "isOpen": false,
    "assetId": "", "parentReceptacles": )" +
         parents + "}";
}
std::string xyz(double x, double y, double z) {
  return "{\"x\": " + std::to_string(x) + ", \"y\": " + std::to_string(y) + ", \"z\": " + std::to_string(z) + "}";
}

// A kitchen: Floor (4 x 3 m, top at y = 0), CounterTop (top y = 0.9), Apple on the counter whose
// parentReceptacles list the counter and the floor.
const std::string kFloor = obj("Floor|1", "Floor", xyz(1, -0.05, 0.5), xyz(4, 0.1, 3), false);
const std::string kCounter =
    obj("CounterTop|1", "CounterTop", xyz(0, 0.45, 0), xyz(2, 0.9, 0.6), false, R"(["Floor|1"])");
const std::string kApple =
    obj("Apple|1", "Apple", xyz(0.2, 0.95, 0.1), xyz(0.1, 0.1, 0.1), true, R"(["CounterTop|1", "Floor|1"])", "90");

csg::Error import_error(const std::string& text, const csg::io::ThorImportOptions& opts = {}) {
  try {
    import_ithor_json(csg::io::parse_json(text, "fix.json"), "fix.json", opts);
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no error for: " << text.substr(0, 200);
  return Error(ErrorCode::usage, "", "", "");
}

TEST(Ithor, RoomTypes) {
  EXPECT_EQ(csg::io::ithor_room_type(1), "kitchen");
  EXPECT_EQ(csg::io::ithor_room_type(30), "kitchen");
  EXPECT_EQ(csg::io::ithor_room_type(201), "living_room");
  EXPECT_EQ(csg::io::ithor_room_type(330), "bedroom");
  EXPECT_EQ(csg::io::ithor_room_type(430), "bathroom");
  EXPECT_EQ(csg::io::ithor_room_type(31), "");
  EXPECT_EQ(csg::io::ithor_room_type(200), "");
  EXPECT_EQ(csg::io::thor_scene_id_from_path("/a/b/FloorPlan201_physics.json"), "FloorPlan201");
  EXPECT_EQ(csg::io::thor_scene_id_from_path("house_7.json.gz"), "house_7");
}

TEST(Ithor, ListAndDictGiveTheSameSceneInTheLibraryFrame) {
  const std::string list = "[" + kFloor + "," + kCounter + "," + kApple + "]";
  const std::string dict =
      "{\"Apple|1\": " + kApple + ", \"CounterTop|1\": " + kCounter + ", \"Floor|1\": " + kFloor + "}";
  for (const std::string& text : {list, dict}) {
    const csg::Scene s = import_ithor_json(json::parse(text), "x/FloorPlan7_physics.json");
    EXPECT_EQ(s.id, "FloorPlan7");
    EXPECT_EQ(s.source, "ithor");
    ASSERT_EQ(s.rooms.size(), 1u);
    EXPECT_EQ(s.rooms[0].id, "room");
    EXPECT_EQ(s.rooms[0].type, "kitchen");
    // Floor footprint: x in [-1, 3], Unity z in [-1, 2] -> library y.
    ASSERT_EQ(s.rooms[0].polygon.size(), 4u);
    EXPECT_NEAR(s.rooms[0].polygon[0].x(), -1, 1e-9);
    EXPECT_NEAR(s.rooms[0].polygon[0].y(), -1, 1e-9);
    EXPECT_NEAR(s.rooms[0].polygon[2].x(), 3, 1e-9);
    EXPECT_NEAR(s.rooms[0].polygon[2].y(), 2, 1e-9);
    ASSERT_EQ(s.objects.size(), 2u);  // the Floor is structural
    EXPECT_FALSE(s.has_object("Floor|1"));
    const csg::Object& a = s.get_object("Apple|1");
    EXPECT_EQ(a.category, "Apple");
    EXPECT_EQ(a.name, "Apple_abc");
    EXPECT_EQ(a.role, Role::movable);
    EXPECT_EQ(a.room, "room");
    // Unity (0.2, 0.95, 0.1) -> library (0.2, 0.1, 0.95)
    EXPECT_NEAR(a.position.y(), 0.1, 1e-9);
    EXPECT_NEAR(a.position.z(), 0.95, 1e-9);
    EXPECT_NEAR(a.box.center.z(), 0.95, 1e-9);
    ASSERT_TRUE(a.yaw.has_value());
    EXPECT_NEAR(*a.yaw, 0.0, 1e-12);  // Unity 90° (facing +x) is library 0
    EXPECT_EQ(a.parent, "CounterTop|1");
    EXPECT_EQ(a.relation, Relation::on);
    const csg::Object& c = s.get_object("CounterTop|1");
    EXPECT_EQ(c.role, Role::stationary);
    EXPECT_TRUE(c.parent.empty());  // its only parent is the floor
    EXPECT_NEAR(c.box.size.x(), 2, 1e-9);
    EXPECT_NEAR(c.box.size.y(), 0.6, 1e-9);
    EXPECT_NEAR(c.box.size.z(), 0.9, 1e-9);
    EXPECT_NEAR(*c.yaw, std::numbers::pi / 2, 1e-12);  // Unity 0° (facing +z) is library +y
  }
}

TEST(Ithor, KeepStructuralKeepsTheFloorButNeverAsParent) {
  csg::io::ThorImportOptions opts;
  opts.keep_structural = true;
  opts.scene_id = "custom";
  opts.room_type = "Living Room";
  const csg::Scene s =
      import_ithor_json(json::parse("[" + kFloor + "," + kCounter + "," + kApple + "]"), "FloorPlan1.json", opts);
  EXPECT_EQ(s.id, "custom");
  EXPECT_EQ(s.rooms[0].type, "living_room");
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_EQ(s.get_object("Floor|1").role, Role::stationary);
  EXPECT_TRUE(s.get_object("CounterTop|1").parent.empty());
  EXPECT_EQ(s.get_object("Apple|1").parent, "CounterTop|1");
}

TEST(Ithor, NoFloorGivesTheFootprintOfAllObjects) {
  const csg::Scene s = import_ithor_json(json::parse("[" + kCounter.substr(0, kCounter.rfind("[")) + "null}," +
                                                     kApple.substr(0, kApple.rfind("[")) + "null}]"),
      "FloorPlan999.json");
  EXPECT_EQ(s.rooms[0].type, "unknown");
  // counter x [-1, 1], z [-0.3, 0.3]; apple inside that
  EXPECT_NEAR(s.rooms[0].polygon[0].x(), -1, 1e-9);
  EXPECT_NEAR(s.rooms[0].polygon[0].y(), -0.3, 1e-9);
  EXPECT_NEAR(s.rooms[0].polygon[2].x(), 1, 1e-9);
  EXPECT_NEAR(s.rooms[0].polygon[2].y(), 0.3, 1e-9);
}

TEST(Ithor, SeveralParentsPickOnePhysicallySensibleOne) {
  const std::string objs =
      "[" + kFloor + "," + kCounter + "," +
      // Coffee machine on the counter (y [0.9, 1.3]); mug inside it (centre y 1.0) -> in CoffeeMachine,
      // although the counter's top (0.9) touches the mug's bottom.
      obj("CoffeeMachine|1", "CoffeeMachine", xyz(-0.5, 1.1, 0), xyz(0.3, 0.4, 0.3), false, R"(["CounterTop|1"])") +
      "," +
      obj("Mug|1", "Mug", xyz(-0.5, 0.95, 0), xyz(0.1, 0.1, 0.1), true, R"(["CoffeeMachine|1", "CounterTop|1"])") +
      "," +
      // Two burners (tops 0.92 and 0.9); pan bottom 0.92 -> the first, whose top is closest.
      obj("StoveBurner|1", "StoveBurner", xyz(0.5, 0.91, 0), xyz(0.2, 0.02, 0.2), false) + "," +
      obj("StoveBurner|2", "StoveBurner", xyz(0.7, 0.89, 0), xyz(0.2, 0.02, 0.2), false) + "," +
      obj("Pan|1", "Pan", xyz(0.6, 0.97, 0), xyz(0.3, 0.1, 0.3), true, R"(["StoveBurner|2", "StoveBurner|1"])") + "," +
      // Table (top 0.75, centre 0.375) with chairs whose backs reach 1.0: chairs cannot hold it up, the
      // floor is structural -> no parent.
      obj("DiningTable|1", "DiningTable", xyz(2, 0.375, 1), xyz(1, 0.75, 1), false,
          R"(["Chair|1", "Chair|2", "Floor|1"])") +
      "," + obj("Chair|1", "Chair", xyz(2.6, 0.5, 1), xyz(0.4, 1.0, 0.4), false, R"(["Floor|1"])") + "," +
      obj("Chair|2", "Chair", xyz(1.4, 0.5, 1), xyz(0.4, 1.0, 0.4), false, R"(["Floor|1"])") + "," +
      // Self parent and duplicate entries are ignored.
      obj("Egg|1", "Egg", xyz(0.8, 0.93, 0.2), xyz(0.05, 0.06, 0.05), true,
          R"(["Egg|1", "CounterTop|1", "CounterTop|1"])") +
      "]";
  const csg::Scene s = import_ithor_json(json::parse(objs), "FloorPlan2.json");
  EXPECT_EQ(s.get_object("Mug|1").parent, "CoffeeMachine|1");
  EXPECT_EQ(s.get_object("Mug|1").relation, Relation::in);
  EXPECT_EQ(s.get_object("CoffeeMachine|1").parent, "CounterTop|1");
  EXPECT_EQ(s.get_object("Pan|1").parent, "StoveBurner|1");
  EXPECT_EQ(s.get_object("Pan|1").relation, Relation::on);
  EXPECT_TRUE(s.get_object("DiningTable|1").parent.empty());
  EXPECT_EQ(s.get_object("DiningTable|1").relation, Relation::none);
  EXPECT_EQ(s.get_object("Egg|1").parent, "CounterTop|1");
  EXPECT_NO_THROW(csg::validate(s));
}

TEST(Ithor, MissingParentIsInvalidAndNamesTheField) {
  const Error e =
      import_error("[" + kFloor + "," + kCounter + "," +
                   obj("Cup|1", "Cup", xyz(0, 1, 0), xyz(0.1, 0.1, 0.1), true, R"(["CounterTop|1", "Shelf|9"])") + "]");
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_EQ(e.file(), "fix.json");
  EXPECT_EQ(e.field(), "[2].parentReceptacles[1]");
  EXPECT_NE(e.problem().find("Shelf|9"), std::string::npos);
  // The counter's parent Floor|1 is missing too when the floor is absent.
  EXPECT_EQ(import_error("[" + kCounter + "]").field(), "[0].parentReceptacles[0]");
}

TEST(Ithor, ParentCycleIsInvalid) {
  // Identical boxes: each contains the other's centre, so each could be "in" the other.
  const Error e = import_error("[" + obj("A|1", "Box", xyz(0, 0.5, 0), xyz(1, 1, 1), false, R"(["B|1"])") + "," +
                               obj("B|1", "Box", xyz(0, 0.5, 0), xyz(1, 1, 1), false, R"(["A|1"])") + "]");
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_NE(e.field().find("parentReceptacles"), std::string::npos);
  EXPECT_NE(e.problem().find("cycle"), std::string::npos);
}

TEST(Ithor, WrongTypesAreParseErrors) {
  std::string bad = kApple;
  bad.replace(bad.find("\"pickupable\": true"), 18, "\"pickupable\": \"yes\"");
  Error e = import_error("[" + bad + "]");
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_EQ(e.field(), "[0].pickupable");
  e = import_error(R"([{"objectId": 5}])");
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_EQ(e.field(), "[0].objectId");
  e = import_error(R"("objects")");
  EXPECT_EQ(e.code(), ErrorCode::parse);
  e = import_error(R"({"objects": [{"objectId": "A", "objectType": "Apple"}]})");
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_EQ(e.field(), "objects[0].position");  // missing key
  e = import_error("[" + kFloor + ", [1, 2]]");
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_EQ(e.field(), "[1]");
}

TEST(Ithor, NonFiniteAndNegativeNumbersAreInvalid) {
  std::string big = kApple;
  big.replace(big.find("\"x\": 0.200000"), 13, "\"x\": 1e400");  // overflows to inf when parsed
  // The JSON reader already rejects the literal (it cannot name the field: nlohmann gives no path).
  Error e = import_error("[" + big + "]");
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_EQ(e.file(), "fix.json");
  EXPECT_NE(e.problem().find("1e400"), std::string::npos);
  // An infinite value that reaches the importer (JSON built in memory) is named by field.
  json j = json::parse("[" + kApple + "]");
  j[0]["axisAlignedBoundingBox"]["center"]["y"] = std::numeric_limits<double>::infinity();
  try {
    import_ithor_json(j, "mem.json");
    ADD_FAILURE();
  } catch (const Error& err) {
    EXPECT_EQ(err.code(), ErrorCode::invalid);
    EXPECT_EQ(err.field(), "[0].axisAlignedBoundingBox.center.y");
  }
  j[0]["axisAlignedBoundingBox"]["center"]["y"] = std::nan("");
  EXPECT_THROW(import_ithor_json(j, "mem.json"), Error);
  const std::string neg = obj("Cup|1", "Cup", xyz(0, 1, 0), xyz(0.1, -0.1, 0.1), true);
  e = import_error("[" + neg + "]");
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_EQ(e.field(), "[0].axisAlignedBoundingBox.size");
}

TEST(Ithor, DuplicateObjectIdIsInvalid) {
  const Error e = import_error("[" + kFloor + "," + kCounter + "," + kCounter + "]");
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_EQ(e.field(), "[2].objectId");
  EXPECT_NE(e.problem().find("CounterTop|1"), std::string::npos);
  // A dict whose key disagrees with the objectId inside.
  const Error d = import_error("{\"Other|1\": " + kFloor + "}");
  EXPECT_EQ(d.code(), ErrorCode::invalid);
  EXPECT_EQ(d.field(), "[\"Other|1\"].objectId");
}

TEST(Ithor, LimitsAreEnforced) {
  csg::io::ThorImportOptions opts;
  opts.limits.max_objects = 2;
  EXPECT_EQ(import_error("[" + kFloor + "," + kCounter + "," + kApple + "]", opts).code(), ErrorCode::limit);
}

// ---- the real 120 rooms ------------------------------------------------------------------------

std::vector<std::filesystem::path> room_files() {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(csg::test::data_dir() / "ithor/rooms"))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(IthorData, All120RoomsCountsMatchTheRawJson) {
  CSG_REQUIRE_DATA("ithor/rooms");
  const auto files = room_files();
  ASSERT_EQ(files.size(), 120u);
  // Independent count straight from the raw JSON.
  std::size_t raw_all = 0, raw_movable = 0, raw_kept = 0, raw_kept_movable = 0;
  std::set<std::string> raw_types, raw_kept_types;
  // Importer.
  std::size_t all = 0, movable = 0, kept = 0, kept_movable = 0, with_parent = 0, multi_resolved = 0;
  std::size_t rel_on = 0, rel_in = 0;
  std::set<std::string> types, kept_types;
  csg::io::ThorImportOptions keep;
  keep.keep_structural = true;
  for (const auto& f : files) {
    const json raw = csg::io::read_json_file(f.string());
    for (const auto& [key, o] : raw.items()) {
      const std::string t = o.at("objectType").get<std::string>();
      const bool pick = o.at("pickupable").get<bool>();
      ++raw_all;
      raw_movable += pick;
      raw_types.insert(t);
      if (t != "Floor" && t != "Wall" && t != "Ceiling") {
        ++raw_kept;
        raw_kept_movable += pick;
        raw_kept_types.insert(t);
      }
    }
    const csg::Scene a = csg::io::import_ithor(f.string(), keep);
    all += a.objects.size();
    movable += a.count(Role::movable);
    for (const auto& o : a.objects) types.insert(o.category);
    const csg::Scene s = csg::io::import_ithor(f.string());
    EXPECT_NO_THROW(csg::validate(s));
    EXPECT_FALSE(s.rooms[0].type.empty()) << s.id;
    kept += s.objects.size();
    kept_movable += s.count(Role::movable);
    for (const auto& o : s.objects) {
      kept_types.insert(o.category);
      if (o.parent.empty()) continue;
      ++with_parent;
      (o.relation == Relation::in ? rel_in : rel_on)++;
      EXPECT_NE(s.get_object(o.parent).category, "Floor");
      const auto& rp = raw.at(o.id).at("parentReceptacles");
      multi_resolved += rp.size() > 1;
    }
  }
  EXPECT_EQ(all, raw_all);
  EXPECT_EQ(all, 5672u);  // data README
  EXPECT_EQ(types.size(), raw_types.size());
  EXPECT_EQ(types.size(), 118u);
  EXPECT_EQ(movable, raw_movable);
  EXPECT_EQ(movable, 1895u);
  EXPECT_EQ(kept, raw_kept);
  EXPECT_EQ(kept_movable, raw_kept_movable);
  EXPECT_EQ(kept_types, raw_kept_types);
  std::cout << "[ithor] keep_structural: " << all << " objects, " << types.size() << " categories, " << movable
            << " movable\n[ithor] default (Floor excluded): " << kept << " objects, " << kept_types.size()
            << " categories, " << kept_movable << " movable, " << with_parent << " with a parent (" << rel_on << " on, "
            << rel_in << " in), " << multi_resolved << " of them chosen among several\n";
}

TEST(IthorData, HandCheckedParents) {
  CSG_REQUIRE_DATA("ithor/rooms");
  const auto dir = csg::test::data_dir() / "ithor/rooms";
  const csg::Scene s1 = csg::io::import_ithor((dir / "FloorPlan1_physics.json").string());
  EXPECT_EQ(s1.id, "FloorPlan1");
  EXPECT_EQ(s1.rooms[0].type, "kitchen");
  const csg::Object& apple = s1.get_object("Apple|-00.47|+01.15|+00.48");
  EXPECT_EQ(apple.parent, "CounterTop|-00.08|+01.15|00.00");  // its only parentReceptacle
  EXPECT_EQ(apple.relation, Relation::on);
  EXPECT_EQ(apple.name, "Apple_3fef4551");
  // Unity position (-0.4652, 1.1512, 0.4757) -> library (-0.4652, 0.4757, 1.1512)
  EXPECT_NEAR(apple.position.x(), -0.4651539623737335, 1e-12);
  EXPECT_NEAR(apple.position.y(), 0.47574010491371155, 1e-12);
  EXPECT_NEAR(apple.position.z(), 1.151225209236145, 1e-12);

  // [CoffeeMachine, CounterTop] <- Mug: the mug stands inside the coffee machine.
  const csg::Scene s15 = csg::io::import_ithor((dir / "FloorPlan15_physics.json").string());
  EXPECT_EQ(s15.get_object("Mug|-03.38|+00.95|+03.27").parent, "CoffeeMachine|-03.55|+00.90|+03.27");

  // FloorPlan18 lists Cup and Pot as parents of a CounterTop and the counter as theirs: the counter
  // (a 1.4 cm slab at 0.99 m) cannot rest on a cup, so only the cup keeps its parent.
  const csg::Scene s18 = csg::io::import_ithor((dir / "FloorPlan18_physics.json").string());
  const csg::Object& counter = s18.get_object("CounterTop|+01.39|+01.03|+00.90");
  EXPECT_TRUE(counter.parent.empty() || s18.get_object(counter.parent).category == "Sink" ||
              s18.get_object(counter.parent).category == "SinkBasin")
      << counter.parent;
  EXPECT_EQ(s18.get_object("Cup|+01.18|+00.98|+03.39").parent, "CounterTop|+01.39|+01.03|+00.90");

  EXPECT_EQ(csg::io::import_ithor((dir / "FloorPlan201_physics.json").string()).rooms[0].type, "living_room");
  EXPECT_EQ(csg::io::import_ithor((dir / "FloorPlan330_physics.json").string()).rooms[0].type, "bedroom");
  EXPECT_EQ(csg::io::import_ithor((dir / "FloorPlan401_physics.json").string()).rooms[0].type, "bathroom");
}

}  // namespace

// --- iTHOR's room numbers, types and split: the one home of these rules -----------------------

TEST(IthorRooms, FloorplanNumbersOfRoomsAndDerivedScenes) {
  using csg::io::ithor_floorplan;
  EXPECT_EQ(ithor_floorplan("FloorPlan226"), 226);
  EXPECT_EQ(ithor_floorplan("FloorPlan1_physics"), 1);
  EXPECT_EQ(ithor_floorplan("FloorPlan312/ep4/target"), 312);
  EXPECT_EQ(ithor_floorplan("FloorPlan5-layout"), 5);
  // Only the room itself without `derived`.
  EXPECT_EQ(ithor_floorplan("FloorPlan312/ep4/target", false), std::nullopt);
  EXPECT_EQ(ithor_floorplan("FloorPlan312", false), 312);
  // Numbers iTHOR does not have, and other ids.
  for (const char* id : {"FloorPlan0", "FloorPlan31", "FloorPlan101", "FloorPlan530", "FloorPlan", "FloorPlan-5",
           "FloorPlan+5", "FloorPlan1x", "house_3", "scene0000_00"})
    EXPECT_EQ(ithor_floorplan(id), std::nullopt) << id;
}

TEST(IthorRooms, StandardSplitAndRoomType) {
  EXPECT_EQ(csg::io::ithor_split("FloorPlan1"), csg::io::IthorSplit::train);
  EXPECT_EQ(csg::io::ithor_split("FloorPlan20"), csg::io::IthorSplit::train);
  EXPECT_EQ(csg::io::ithor_split("FloorPlan21"), csg::io::IthorSplit::val);
  EXPECT_EQ(csg::io::ithor_split("FloorPlan225"), csg::io::IthorSplit::val);
  EXPECT_EQ(csg::io::ithor_split("FloorPlan226"), csg::io::IthorSplit::test);
  EXPECT_EQ(csg::io::ithor_split("FloorPlan430"), csg::io::IthorSplit::test);
  EXPECT_EQ(csg::io::ithor_split("FloorPlan312/ep4/target"), csg::io::IthorSplit::train);
  EXPECT_EQ(csg::io::ithor_split("FloorPlan31"), std::nullopt);
  EXPECT_EQ(csg::io::ithor_split("FloorPlan1x"), std::nullopt);
  EXPECT_EQ(csg::io::ithor_split("house_3"), std::nullopt);
  EXPECT_EQ(csg::io::ithor_room_type("FloorPlan7"), "kitchen");
  EXPECT_EQ(csg::io::ithor_room_type("FloorPlan207"), "living_room");
  EXPECT_EQ(csg::io::ithor_room_type("FloorPlan307/ep0/start"), "bedroom");
  EXPECT_EQ(csg::io::ithor_room_type("FloorPlan407"), "bathroom");
  EXPECT_EQ(csg::io::ithor_room_type("scene0000_00"), "");
}

TEST(IthorRooms, RoomRangesKeepRoomsByNumberWithinTheirType) {
  using csg::io::IthorRoomRange;
  const IthorRoomRange test = IthorRoomRange::parse("26-30", "--test-rooms");
  EXPECT_TRUE(test.keeps("FloorPlan226"));
  EXPECT_TRUE(test.keeps("FloorPlan30"));
  EXPECT_FALSE(test.keeps("FloorPlan225"));
  EXPECT_FALSE(test.keeps("FloorPlan401"));
  // Scenes that are not iTHOR rooms themselves are always kept.
  EXPECT_TRUE(test.keeps("FloorPlan401/ep0/start"));
  EXPECT_TRUE(test.keeps("house_7"));
  const IthorRoomRange all = IthorRoomRange::parse("all", "--train-rooms");
  EXPECT_TRUE(all.all);
  EXPECT_TRUE(all.keeps("FloorPlan401"));
  for (const char* bad : {"5-3", "0-4", "1-100", "1-", "x", "1-2-3", ""}) {
    try {
      IthorRoomRange::parse(bad, "--test-rooms");
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::usage) << bad;
      EXPECT_EQ(e.field(), "--test-rooms") << bad;
    }
  }
}
