// ProcTHOR house importer + asset database: fixtures for boxes, nesting, rooms and errors, and the
// 27 real houses counted against an independent walk over the raw JSON.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <iostream>
#include <numbers>
#include <set>

#include "csg/io/procthor.hpp"
#include "csg_test.hpp"

namespace {

using csg::Error;
using csg::ErrorCode;
using csg::Relation;
using csg::Role;
using csg::io::json;
using csg::test::catch_error;

// Sizes in Unity (x, y up, z).
const char* kDb = R"({
  "Dresser": [{"assetId": "Dresser_1", "objectType": "Dresser", "primaryProperty": "Moveable",
               "boundingBox": {"x": 2.0, "y": 0.8, "z": 0.5}, "secondaryProperties": ["Receptacle", "CanOpen"]}],
  "Toilet": [{"assetId": "Toilet_1", "objectType": "Toilet", "primaryProperty": "Static",
              "boundingBox": {"x": 0.5, "y": 0.8, "z": 0.7}}],
  "ToiletPaper": [{"assetId": "TP_1", "objectType": "ToiletPaper", "primaryProperty": "CanPickup",
                   "boundingBox": {"x": 0.1, "y": 0.12, "z": 0.1}}],
  "Box": [{"assetId": "Box_1", "objectType": "Box", "primaryProperty": "Moveable",
           "boundingBox": {"x": 1.0, "y": 1.0, "z": 1.0}}],
  "Doorframe": [{"assetId": "Doorframe_1", "objectType": "Doorframe", "boundingBox": {"x": 1, "y": 2, "z": 0.1}}],
  "Mug": [{"assetId": "Mug_9", "objectType": "Mug", "primaryProperty": "Static", "boundingBox": {"x": 0.1, "y": 0.1, "z": 0.1}}],
  "Painting": [{"assetId": "Painting_9", "objectType": "Painting", "primaryProperty": "Static",
                "boundingBox": {"x": 1, "y": 0.8, "z": 0.05}}]
})";

csg::io::AssetDatabase db() { return csg::io::AssetDatabase::from_json(json::parse(kDb), "db.json"); }

// Two rooms: a bathroom x [0, 4], z [0, 3] and a bedroom x [4, 8], z [0, 3].
std::string house(const std::string& objects, const std::string& extra = "") {
  return R"({"rooms": [
    {"id": "room|1", "roomType": "Bathroom", "floorPolygon": [{"x": 0, "y": 0, "z": 0}, {"x": 4, "y": 0, "z": 0},
       {"x": 4, "y": 0, "z": 3}, {"x": 0, "y": 0, "z": 3}]},
    {"id": "room|2", "roomType": "Bedroom", "floorPolygon": [{"x": 4, "y": 0, "z": 0}, {"x": 8, "y": 0, "z": 0},
       {"x": 8, "y": 0, "z": 3}, {"x": 4, "y": 0, "z": 3}]}],
   "objects": )" +
         objects + extra + "}";
}

std::string object(const std::string& id, const std::string& asset, double x, double y, double z, double rot_y,
    const std::string& children = "") {
  return "{\"id\": \"" + id + "\", \"assetId\": \"" + asset + "\", \"position\": {\"x\": " + std::to_string(x) +
         ", \"y\": " + std::to_string(y) + ", \"z\": " + std::to_string(z) +
         "}, \"rotation\": {\"x\": 0, \"y\": " + std::to_string(rot_y) + ", \"z\": 0}" +
         (children.empty() ? "" : ", \"children\": " + children) + "}";
}

csg::Scene import(const std::string& text, const csg::io::ThorImportOptions& opts = {},
    csg::io::ProcthorImportStats* stats = nullptr) {
  return csg::io::import_procthor_json(
      csg::io::parse_json(text, "dir/house_3.json"), "dir/house_3.json", db(), opts, stats);
}

// An object of the house JSON with extra fields (objectType, kinematic) after the position.
std::string object_with(const std::string& id, const std::string& asset, double x, double y, double z,
    const std::string& extra, const std::string& children = "") {
  std::string o = object(id, asset, x, y, z, 0, children);
  return o.substr(0, o.size() - 1) + ", " + extra + "}";
}

Error import_error(const std::string& text) {
  try {
    import(text);
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no error";
  return Error(ErrorCode::usage, "", "", "");
}

TEST(ProcthorDb, LoadsAndFinds) {
  const auto d = db();
  EXPECT_EQ(d.size(), 7u);
  const csg::io::AssetInfo* a = d.find("Dresser_1");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->object_type, "Dresser");
  EXPECT_EQ(a->primary_property, "Moveable");
  EXPECT_TRUE(a->openable);
  EXPECT_NEAR(a->size.y(), 0.5, 1e-12);  // Unity z -> library y
  EXPECT_NEAR(a->size.z(), 0.8, 1e-12);
  EXPECT_EQ(d.find("nope"), nullptr);
  EXPECT_EQ(d.find("Doorframe_1")->primary_property, "");
  try {
    csg::io::AssetDatabase::from_json(json::parse(R"({"A": [{"assetId": "X", "objectType": "A",
      "boundingBox": {"x": 1, "y": 1, "z": 1}}], "B": [{"assetId": "X", "objectType": "B",
      "boundingBox": {"x": 1, "y": 1, "z": 1}}]})"),
        "db.json");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::invalid);
    EXPECT_EQ(e.field(), "B[0].assetId");
  }
}

TEST(Procthor, RotatedExtents) {
  const csg::Vec2 s(2.0, 0.5);
  EXPECT_NEAR(csg::io::rotated_extents(s, 0).x(), 2.0, 1e-12);
  EXPECT_NEAR(csg::io::rotated_extents(s, 90).x(), 0.5, 1e-12);
  EXPECT_NEAR(csg::io::rotated_extents(s, 270).y(), 2.0, 1e-12);
  EXPECT_NEAR(csg::io::rotated_extents(s, 179.99998).x(), 2.0, 1e-12);
  EXPECT_NEAR(csg::io::rotated_extents(s, -90).x(), 0.5, 1e-12);
  // 45°: both extents (2 + 0.5) / sqrt(2)
  EXPECT_NEAR(csg::io::rotated_extents(s, 45).x(), 2.5 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(csg::io::rotated_extents(s, 45).y(), 2.5 / std::sqrt(2.0), 1e-12);
}

TEST(Procthor, ObjectsChildrenRoomsAndFrame) {
  // Dresser turned 90° at (2, z 1.5) in the bathroom, top at y = 0.8; paper roll on it (bottom 0.8);
  // a box in the bedroom with a roll at its centre (in); a toilet touching the wall from outside by 5 cm.
  const std::string objs =
      "[" + object("Dresser|1", "Dresser_1", 2, 0.4, 1.5, 90, "[" + object("TP|1", "TP_1", 2, 0.86, 1.5, 0) + "]") +
      "," + object("Box|2", "Box_1", 6, 0.5, 1.5, 0, "[" + object("TP|2", "TP_1", 6, 0.5, 1.5, 0) + "]") + "," +
      object("Toilet|1", "Toilet_1", 1, 0.4, -0.05, 180) + "]";
  const csg::Scene s = import(house(objs, R"(, "metadata": {"agent": {"position": {"x": 1, "y": 0.9, "z": 2},
      "rotation": {"x": 0, "y": 90, "z": 0}}})"));
  EXPECT_EQ(s.id, "house_3");
  EXPECT_EQ(s.source, "procthor");
  ASSERT_EQ(s.rooms.size(), 2u);
  EXPECT_EQ(s.rooms[0].type, "bathroom");
  EXPECT_EQ(s.rooms[1].type, "bedroom");
  EXPECT_NEAR(s.rooms[1].polygon[2].y(), 3, 1e-12);
  ASSERT_EQ(s.objects.size(), 5u);
  const csg::Object& d = s.get_object("Dresser|1");
  EXPECT_EQ(d.category, "Dresser");
  EXPECT_EQ(d.role, Role::stationary);
  EXPECT_TRUE(d.openable);
  EXPECT_EQ(d.room, "room|1");
  EXPECT_NEAR(d.box.size.x(), 0.5, 1e-12);  // 2.0 x 0.5 turned 90°
  EXPECT_NEAR(d.box.size.y(), 2.0, 1e-12);
  EXPECT_NEAR(d.box.size.z(), 0.8, 1e-12);
  EXPECT_NEAR(d.box.center.y(), 1.5, 1e-12);
  EXPECT_NEAR(*d.yaw, 0.0, 1e-12);
  const csg::Object& tp1 = s.get_object("TP|1");
  EXPECT_EQ(tp1.role, Role::movable);
  EXPECT_EQ(tp1.parent, "Dresser|1");
  EXPECT_EQ(tp1.relation, Relation::on);
  const csg::Object& tp2 = s.get_object("TP|2");
  EXPECT_EQ(tp2.parent, "Box|2");
  EXPECT_EQ(tp2.relation, Relation::in);
  EXPECT_EQ(tp2.room, "room|2");
  EXPECT_EQ(s.get_object("Toilet|1").room, "room|1");  // 5 cm outside, within the snap tolerance
  ASSERT_TRUE(s.robot.has_value());
  EXPECT_NEAR(s.robot->position.x(), 1, 1e-12);
  EXPECT_NEAR(s.robot->position.y(), 2, 1e-12);
  EXPECT_NEAR(s.robot->yaw, 0, 1e-12);
}

TEST(Procthor, ObjectOutsideEveryRoomIsInvalid) {
  const Error e = import_error(house("[" + object("Toilet|1", "Toilet_1", 1, 0.4, -1.0, 0) + "]"));
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_EQ(e.field(), "objects[0].position");
}

TEST(Procthor, UnknownAssetNamesTheFieldPath) {
  const std::string objs =
      "[" + object("Box|1", "Box_1", 6, 0.5, 1.5, 0) + "," +
      object("Box|2", "Box_1", 6, 0.5, 1.5, 0,
          "[" + object("TP|1", "TP_1", 6, 0.5, 1.5, 0) + "," + object("TP|2", "Nope_7", 6, 0.5, 1.5, 0) + "]") +
      "]";
  const Error e = import_error(house(objs));
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_EQ(e.file(), "dir/house_3.json");
  EXPECT_EQ(e.field(), "objects[1].children[1].assetId");
  EXPECT_NE(e.problem().find("Nope_7"), std::string::npos);
}

TEST(Procthor, StaticAssetsOfPickupSizedTypesAreMovable) {
  const std::string objs =
      "[" + object("Dresser|1", "Dresser_1", 2, 0.4, 1.5, 0, "[" + object("Mug|1", "Mug_9", 2, 0.85, 1.5, 0) + "]") +
      "," + object("Painting|1", "Painting_9", 1, 1.5, 0.03, 0) + "]";
  csg::io::ProcthorImportStats stats;
  const csg::Scene s = import(house(objs), {}, &stats);
  EXPECT_EQ(s.get_object("Mug|1").role, Role::movable);  // Static, but a mug is what a robot is sent for
  EXPECT_EQ(s.get_object("Painting|1").role, Role::stationary);
  EXPECT_EQ(s.get_object("Dresser|1").role, Role::stationary);  // Moveable furniture stays a node
  EXPECT_EQ(stats.static_made_movable, 1u);
  EXPECT_FALSE(s.get_object("Mug|1").asset_unknown);
  // The decision is the injected rule's: one that knows no pickup-sized type keeps the mug stationary.
  csg::io::ThorImportOptions opts;
  opts.category_role = [](std::string_view) { return std::optional<Role>(); };
  EXPECT_EQ(import(house(objs), opts).get_object("Mug|1").role, Role::stationary);
}

TEST(Procthor, UnknownAssetsAreImportedWithTheDocumentedFallbacks) {
  // Objaverse uids the database lacks: a child lighter, a child kinematic faucet, a top-level
  // kinematic painting, a top-level loose suitcase (a pickup-sized type), a top-level loose tank
  // of no known type, and an unknown shelf holding a known paper roll.
  const std::string uid = "0123456789abcdef0123456789abcd";
  const std::string objs =
      "[" +
      object("Dresser|1", "Dresser_1", 2, 0.4, 1.5, 0,
          "[" +
              object_with(
                  "Lighter|1", uid + "01", 2.2, 0.85, 1.4, R"("objectType": "ObjaLighter", "kinematic": false)") +
              "," +
              object_with("Faucet|1", uid + "02", 1.5, 0.9, 1.5, R"("objectType": "ObjaFaucet", "kinematic": true)") +
              "]") +
      "," + object_with("Painting|1", uid + "03", 1, 1.5, 0.02, R"("objectType": "ObjaPainting", "kinematic": true)") +
      "," + object_with("Suitcase|1", uid + "04", 3, 0.2, 2.5, R"("objectType": "ObjaSuitcase", "kinematic": false)") +
      "," +
      object_with("Tank|1", uid + "05", 6, 0.3, 2.5, R"("objectType": "ObjaTankStorageVessel", "kinematic": false)") +
      "," +
      object_with("Shelf|1", uid + "06", 6, 0.5, 1.0, R"("objectType": "ObjaShelf")",
          "[" + object("TP|1", "TP_1", 6, 0.5, 1.0, 0) + "]") +
      "]";
  csg::io::ProcthorImportStats stats;
  const csg::Scene s = import(house(objs), {}, &stats);
  EXPECT_EQ(stats.unknown_imported, 6u);
  EXPECT_EQ(stats.unknown_skipped, 0u);
  const csg::Object& lighter = s.get_object("Lighter|1");
  EXPECT_TRUE(lighter.asset_unknown);
  EXPECT_EQ(lighter.category, "lighter");
  EXPECT_EQ(lighter.role, Role::movable);
  EXPECT_EQ(lighter.parent, "Dresser|1");
  EXPECT_NEAR(lighter.box.size.x(), csg::io::kUnknownMovableBox, 1e-12);
  EXPECT_NEAR(lighter.box.size.z(), csg::io::kUnknownMovableBox, 1e-12);
  EXPECT_NEAR(lighter.box.center.y(), 1.4, 1e-12);             // Unity z
  EXPECT_NEAR(lighter.box.center.z(), 0.85, 1e-12);            // Unity y
  EXPECT_EQ(s.get_object("Faucet|1").role, Role::stationary);  // kinematic, though a child
  EXPECT_NEAR(s.get_object("Faucet|1").box.size.y(), csg::io::kUnknownStationaryBox, 1e-12);
  EXPECT_EQ(s.get_object("Painting|1").role, Role::stationary);
  EXPECT_EQ(s.get_object("Suitcase|1").role, Role::movable);  // its type is pickup-sized
  EXPECT_EQ(s.get_object("Tank|1").role, Role::stationary);   // top level, type unknown
  EXPECT_EQ(s.get_object("Tank|1").category, "tank storage vessel");
  EXPECT_EQ(s.get_object("Shelf|1").role, Role::stationary);  // it holds an object
  EXPECT_EQ(s.get_object("TP|1").parent, "Shelf|1");
  EXPECT_EQ(s.get_object("TP|1").relation, Relation::in);  // the roll's centre is the shelf's
  EXPECT_FALSE(s.get_object("TP|1").asset_unknown);
  EXPECT_FALSE(s.get_object("Dresser|1").asset_unknown);
  for (const csg::Object& o : s.objects) EXPECT_FALSE(o.room.empty()) << o.id;

  // Skipped: the objects disappear, the roll they held moves up to the skipped shelf's parent (none).
  csg::io::ThorImportOptions skip;
  skip.unknown_assets = csg::io::UnknownAssets::skip;
  const csg::Scene k = import(house(objs), skip, &stats);
  EXPECT_EQ(stats.unknown_skipped, 6u);
  EXPECT_EQ(stats.unknown_imported, 0u);
  EXPECT_EQ(k.objects.size(), 2u);
  EXPECT_TRUE(k.get_object("TP|1").parent.empty());

  // error: the first unknown asset is refused by its field path.
  csg::io::ThorImportOptions strict;
  strict.unknown_assets = csg::io::UnknownAssets::error;
  Error e = catch_error([&] { import(house(objs), strict); });
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_EQ(e.field(), "objects[0].children[0].assetId");
  EXPECT_NE(e.problem().find(uid + "01"), std::string::npos);

  // No objectType: nothing to name the object by.
  e = catch_error([&] { import(house("[" + object("X|1", uid + "07", 1, 0.5, 1, 0) + "]")); });
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_EQ(e.field(), "objects[0].assetId");
  EXPECT_NE(e.problem().find("objectType"), std::string::npos);
  // A kinematic flag that is not a boolean.
  e = catch_error([&] {
    import(house("[" + object_with("X|1", uid + "08", 1, 0.5, 1, R"("objectType": "ObjaBox", "kinematic": 1)") + "]"));
  });
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_EQ(e.field(), "objects[0].kinematic");
}

TEST(Procthor, BadInputs) {
  Error e = import_error(
      house("[" + object("Box|1", "Box_1", 6, 0.5, 1.5, 0) + "," + object("Box|1", "Box_1", 6, 0.5, 1.5, 0) + "]"));
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_EQ(e.field(), "objects[1].id");
  e = import_error(house(R"([{"id": "A", "assetId": "Box_1", "position": {"x": "1", "y": 0, "z": 1}}])"));
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_EQ(e.field(), "objects[0].position.x");
  e = import_error(house(R"([{"id": "A", "assetId": "Box_1", "position": {"x": 1e400, "y": 0, "z": 1}}])"));
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_EQ(e.file(), "dir/house_3.json");
  e = import_error(R"({"rooms": [], "objects": 3})");
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_EQ(e.field(), "objects");
  e = import_error(
      R"({"rooms": [{"id": "r", "roomType": "Kitchen", "floorPolygon": [{"x": 0, "y": 0, "z": 0}]}], "objects": []})");
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_EQ(e.field(), "rooms[0].floorPolygon");
}

// ---- the real 27 houses --------------------------------------------------------------------------

TEST(ProcthorData, All27HousesImportWithEveryAssetAndRoom) {
  CSG_REQUIRE_DATA("procthor/houses");
  const auto dir = csg::test::data_dir() / "procthor";
  const auto d = csg::io::AssetDatabase::load((dir / "asset-database.json").string());
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir / "houses"))
    if (e.path().extension() == ".json") files.push_back(e.path());
  ASSERT_EQ(files.size(), 27u);
  // The shipped knowledge base's movable categories (keys and aliases), read on their own here.
  std::set<std::string> kb_movable;
  const json kb = csg::io::read_json_file((csg::test::source_dir() / "data/knowledge/categories.json").string());
  for (const auto& [key, c] : kb.at("categories").items())
    if (c.value("role", "") == "movable") {
      kb_movable.insert(key);
      for (const auto& a : c.value("aliases", json::array())) kb_movable.insert(a.get<std::string>());
    }
  auto words = [](const std::string& camel) {  // "CellPhone" -> "cell phone"
    std::string w;
    for (std::size_t i = 0; i < camel.size(); ++i) {
      if (i > 0 && std::isupper(static_cast<unsigned char>(camel[i])) &&
          std::islower(static_cast<unsigned char>(camel[i - 1])))
        w += ' ';
      w += static_cast<char>(std::tolower(static_cast<unsigned char>(camel[i])));
    }
    return w;
  };
  std::size_t raw_objects = 0, raw_children = 0, raw_rooms = 0, raw_pickup = 0, raw_static_small = 0;
  std::size_t objects = 0, children = 0, rooms = 0, movable = 0, in = 0;
  for (const auto& f : files) {
    const json raw = csg::io::read_json_file(f.string());
    raw_rooms += raw.at("rooms").size();
    std::function<void(const json&, int)> walk = [&](const json& o, int depth) {
      ++raw_objects;
      raw_children += depth > 0;
      const csg::io::AssetInfo* a = d.find(o.at("assetId").get<std::string>());
      raw_pickup += a->primary_property == "CanPickup";
      raw_static_small += a->primary_property == "Static" && kb_movable.count(words(a->object_type));
      if (o.contains("children"))
        for (const json& c : o["children"]) walk(c, depth + 1);
    };
    for (const json& o : raw.at("objects")) walk(o, 0);

    const csg::Scene s = csg::io::import_procthor(f.string(), d);
    EXPECT_NO_THROW(csg::validate(s));
    rooms += s.rooms.size();
    objects += s.objects.size();
    movable += s.count(Role::movable);
    for (const csg::Object& o : s.objects) {
      EXPECT_FALSE(o.room.empty()) << s.id << " " << o.id;
      EXPECT_TRUE(d.has(o.asset));
      children += !o.parent.empty();
      in += o.relation == Relation::in;
    }
  }
  EXPECT_EQ(objects, raw_objects);
  EXPECT_EQ(children, raw_children);
  EXPECT_EQ(rooms, raw_rooms);
  EXPECT_EQ(movable, raw_pickup + raw_static_small);
  EXPECT_EQ(raw_pickup, 920u);
  EXPECT_EQ(objects, 1866u);  // data README
  EXPECT_EQ(children, 1075u);
  EXPECT_EQ(rooms, 100u);
  std::cout << "[procthor] 27 houses: " << rooms << " rooms, " << objects << " objects (" << children << " children, "
            << in << " of them 'in'), " << movable << " movable (" << raw_pickup << " CanPickup + " << raw_static_small
            << " Static of pickup-sized types)\n";
}

TEST(ProcthorData, HandCheckedHouse100) {
  CSG_REQUIRE_DATA("procthor/houses/house_100.json");
  const auto dir = csg::test::data_dir() / "procthor";
  const auto d = csg::io::AssetDatabase::load((dir / "asset-database.json").string());
  const csg::Scene s = csg::io::import_procthor((dir / "houses/house_100.json").string(), d);
  // Dresser_224_1 (1.912 x 0.721 m, turned 90°) at Unity (4.232, 0.447, 2.930) in the bathroom.
  const csg::Object& dr = s.get_object("Dresser|2|0");
  EXPECT_EQ(dr.category, "Dresser");
  EXPECT_EQ(dr.room, "room|2");
  EXPECT_EQ(s.get_room("room|2").type, "bathroom");
  EXPECT_NEAR(dr.box.size.x(), 0.7207037210464478, 1e-9);
  EXPECT_NEAR(dr.box.size.y(), 1.912114143371582, 1e-9);
  // The toilet paper on it: bottom 0.9592 - 0.0593 = 0.900, dresser top 0.4468 + 0.4468 = 0.8935.
  const csg::Object& tp = s.get_object("ToiletPaper|2|0");
  EXPECT_EQ(tp.parent, "Dresser|2|0");
  EXPECT_EQ(tp.relation, Relation::on);
  EXPECT_EQ(tp.role, Role::movable);
}

}  // namespace
