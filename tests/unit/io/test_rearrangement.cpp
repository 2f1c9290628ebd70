// Rearrangement episodes: a fixture for pose application (translation, 90° turn, openness, errors)
// and the real val/test/train files.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <numbers>
#include <set>

#include "csg/io/ithor.hpp"
#include "csg/io/rearrangement.hpp"
#include "csg_test.hpp"

namespace {

using csg::Error;
using csg::ErrorCode;
using csg::Relation;
using csg::Role;
using csg::io::PoseSet;

// Base room in the library frame: a table (top 0.75) at x in [0, 2], a shelf (top 1.2) at x in [4, 5],
// a fridge (box z [0, 1.8]) at x in [7, 8]; a book lying on the table, pivot 0.1 m left of its box centre.
csg::Scene base_scene() {
  csg::Scene s;
  s.id = "FloorPlan5";
  s.rooms.push_back({"room", "kitchen", {{-1, -1}, {9, -1}, {9, 2}, {-1, 2}}});
  auto add = [&](std::string id, std::string name, Role role, csg::Vec3 c, csg::Vec3 size) {
    csg::Object o;
    o.id = id;
    o.name = name;
    o.category = id.substr(0, id.find('|'));
    o.role = role;
    o.box = {c, size};
    o.position = c;
    o.yaw = 0.0;
    o.room = "room";
    s.objects.push_back(o);
  };
  add("Table|1", "Table_a", Role::stationary, {1, 0.5, 0.375}, {2, 1, 0.75});
  add("Shelf|1", "Shelf_b", Role::stationary, {4.5, 0.5, 1.19}, {1, 0.6, 0.02});
  add("Fridge|1", "Fridge_c", Role::stationary, {7.5, 0.5, 0.9}, {1, 1, 1.8});
  add("Book|1", "Book_d", Role::movable, {1, 0.5, 0.8}, {0.4, 0.2, 0.1});
  s.objects[3].position = {0.9, 0.5, 0.75};  // pivot at the bottom, 0.1 m towards -x
  s.objects[3].parent = "Table|1";
  s.objects[3].relation = Relation::on;
  add("Apple|1", "Apple_e", Role::movable, {0.5, 0.5, 0.8}, {0.1, 0.1, 0.1});
  s.objects[4].parent = "Table|1";
  s.objects[4].relation = Relation::on;
  s.objects[2].openable = true;
  s.reindex();
  return s;
}

csg::io::RearrangementEpisode episode() {
  csg::io::RearrangementEpisode ep;
  ep.scene = "FloorPlan5";
  ep.index = 3;
  ep.file = "val.json.gz";
  // start: book turned 90° onto the shelf, apple unchanged; target: apple into the fridge, book unchanged.
  ep.start = {{"Book_d", {4.5, 0.5, 1.2}, std::numbers::pi / 2}, {"Apple_e", {0.5, 0.5, 0.8}, 0.0}};
  ep.target = {{"Book_d", {0.9, 0.5, 0.75}, 0.0}, {"Apple_e", {7.5, 0.5, 1.0}, 0.0}};
  ep.open_start = {{"Fridge_c", false}};
  ep.open_target = {{"Fridge_c", true}};
  ep.agent = csg::RobotPose{{3, 1}, 0.5};
  return ep;
}

TEST(Rearrangement, StartPosesTurnAndMoveTheBox) {
  const csg::Scene base = base_scene();
  const csg::Scene s = csg::io::apply_rearrangement(base, episode(), PoseSet::start);
  EXPECT_EQ(s.id, "FloorPlan5/ep3/start");
  EXPECT_EQ(s.source, "rearrangement");
  const csg::Object& b = s.get_object("Book|1");
  // Offset (+0.1, 0) turned by +90° is (0, +0.1); extents 0.4 x 0.2 swap.
  EXPECT_NEAR(b.box.center.x(), 4.5, 1e-12);
  EXPECT_NEAR(b.box.center.y(), 0.6, 1e-12);
  EXPECT_NEAR(b.box.center.z(), 1.25, 1e-12);
  EXPECT_NEAR(b.box.size.x(), 0.2, 1e-12);
  EXPECT_NEAR(b.box.size.y(), 0.4, 1e-12);
  EXPECT_NEAR(b.box.size.z(), 0.1, 1e-12);
  EXPECT_NEAR(*b.yaw, std::numbers::pi / 2, 1e-12);
  // Bottom 1.2 on the shelf's top 1.2, footprint x [4.4, 4.6], y [0.4, 0.8] inside [4, 5] x [0.2, 0.8].
  EXPECT_EQ(b.parent, "Shelf|1");
  EXPECT_EQ(b.relation, Relation::on);
  EXPECT_EQ(s.get_object("Apple|1").parent, "Table|1");
  EXPECT_FALSE(s.get_object("Fridge|1").is_open);
  ASSERT_TRUE(s.robot.has_value());
  EXPECT_NEAR(s.robot->yaw, 0.5, 1e-12);
  // Only the book moved.
  const auto changed = csg::io::changed_objects(base, episode(), PoseSet::start);
  EXPECT_EQ(changed, std::vector<std::string>{"Book_d"});
  EXPECT_EQ(base.get_object("Book|1").parent, "Table|1");  // the base is untouched
}

TEST(Rearrangement, TargetPosesAndOpenness) {
  const csg::Scene s = csg::io::apply_rearrangement(base_scene(), episode(), PoseSet::target);
  EXPECT_EQ(s.id, "FloorPlan5/ep3/target");
  EXPECT_EQ(s.get_object("Apple|1").parent, "Fridge|1");  // centre (7.5, 0.5, 1.0) inside the fridge
  EXPECT_EQ(s.get_object("Apple|1").relation, Relation::in);
  EXPECT_EQ(s.get_object("Book|1").parent, "Table|1");
  EXPECT_NEAR(s.get_object("Book|1").box.center.x(), 1.0, 1e-12);
  EXPECT_TRUE(s.get_object("Fridge|1").is_open);
}

TEST(Rearrangement, KeptFloorIsNeverAReceptacle) {
  csg::Scene base = base_scene();
  csg::Object floor;
  floor.id = "Floor|1";
  floor.category = "Floor";
  floor.box = {{4, 0.5, -0.05}, {10, 3, 0.1}};  // top at 0
  floor.room = "room";
  base.objects.push_back(floor);
  base.reindex();
  auto ep = episode();
  ep.target = {{"Apple_e", {3, 0.5, 0.05}, 0.0}};  // bottom 0 on the floor, beside the table
  const csg::Scene s = csg::io::apply_rearrangement(base, ep, PoseSet::target);
  EXPECT_TRUE(s.get_object("Apple|1").parent.empty());
  EXPECT_EQ(s.get_object("Book|1").parent, "Table|1");
}

TEST(Rearrangement, MissingObjectNamesTheEpisode) {
  auto ep = episode();
  ep.target.push_back({"Ghost_z", {0, 0, 0}, 0});
  try {
    csg::io::apply_rearrangement(base_scene(), ep, PoseSet::target);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::invalid);
    EXPECT_EQ(e.file(), "val.json.gz");
    EXPECT_EQ(e.field(), "FloorPlan5[3].target_poses[2].name");
    EXPECT_NE(e.problem().find("Ghost_z"), std::string::npos);
  }
  ep = episode();
  ep.open_start = {{"Nope", true}};
  EXPECT_THROW(csg::io::apply_rearrangement(base_scene(), ep, PoseSet::start), Error);
}

TEST(Rearrangement, LoadRejectsBadFiles) {
  csg::test::TempDir dir;
  csg::test::write_text(dir / "bad.json", R"({"FloorPlan1": [{"starting_poses": [{"name": "A",
    "position": {"x": 0, "y": 0, "z": 0}, "rotation": {"x": 0, "y": "90", "z": 0}}], "target_poses": []}]})");
  try {
    csg::io::load_rearrangement((dir / "bad.json").string());
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::parse);
    EXPECT_EQ(e.field(), "FloorPlan1[0].starting_poses[0].rotation.y");
  }
  csg::test::write_text(dir / "ok.json", R"({"FloorPlan1": [{"starting_poses": [], "target_poses": [],
    "openable_data": [{"name": "F", "start_openness": 0, "target_openness": 0.5}],
    "agent_position": {"x": 1, "y": 0.9, "z": 2}, "agent_rotation": 0}], "FloorPlan2": []})");
  const auto eps = csg::io::load_rearrangement((dir / "ok.json").string());
  ASSERT_EQ(eps.size(), 1u);
  EXPECT_EQ(eps[0].scene, "FloorPlan1");
  EXPECT_FALSE(eps[0].open_start[0].second);
  EXPECT_TRUE(eps[0].open_target[0].second);
  ASSERT_TRUE(eps[0].agent.has_value());
  EXPECT_NEAR(eps[0].agent->position.y(), 2, 1e-12);
  EXPECT_NEAR(eps[0].agent->yaw, std::numbers::pi / 2, 1e-12);
  EXPECT_TRUE(csg::io::load_rearrangement((dir / "ok.json").string(), {}, "FloorPlan2").empty());
}

// ---- real data ---------------------------------------------------------------------------------------

std::string data(const std::string& sub) { return (csg::test::data_dir() / sub).string(); }

TEST(RearrangementData, ValAndTestEpisodeCounts) {
  CSG_REQUIRE_DATA("ithor_rearrangement/val.json.gz");
  const auto t0 = std::chrono::steady_clock::now();
  const auto val = csg::io::load_rearrangement(data("ithor_rearrangement/val.json.gz"));
  const auto t1 = std::chrono::steady_clock::now();
  const auto test = csg::io::load_rearrangement(data("ithor_rearrangement/test.json.gz"));
  EXPECT_EQ(val.size(), 1000u);
  EXPECT_EQ(test.size(), 1000u);
  std::set<std::string> scenes;
  for (const auto& e : val) {
    scenes.insert(e.scene);
    EXPECT_EQ(e.start.size(), e.target.size());
    EXPECT_TRUE(e.agent.has_value());
  }
  EXPECT_EQ(scenes.size(), 20u);  // x21-x25 of the four room types
  std::cout << "[rearrangement] val.json.gz: " << val.size() << " episodes in "
            << std::chrono::duration<double>(t1 - t0).count() << " s\n";
  const auto one = csg::io::load_rearrangement(data("ithor_rearrangement/val.json.gz"), {}, "FloorPlan24");
  EXPECT_EQ(one.size(), 50u);
}

TEST(RearrangementData, TrainEpisodeCount) {
  CSG_REQUIRE_DATA("ithor_rearrangement/train.json.gz");
  const auto t0 = std::chrono::steady_clock::now();
  const auto train = csg::io::load_rearrangement(data("ithor_rearrangement/train.json.gz"));
  EXPECT_EQ(train.size(), 4000u);
  std::cout << "[rearrangement] train.json.gz: " << train.size() << " episodes in "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s\n";
}

TEST(RearrangementData, ApplyMovesExactlyTheChangedObjects) {
  CSG_REQUIRE_DATA("ithor_rearrangement/val.json.gz");
  CSG_REQUIRE_DATA("ithor/rooms");
  const csg::Scene base = csg::io::import_ithor(data("ithor/rooms/FloorPlan24_physics.json"));
  const auto eps = csg::io::load_rearrangement(data("ithor_rearrangement/val.json.gz"), {}, "FloorPlan24");
  ASSERT_EQ(eps.size(), 50u);
  // Independent reference: the raw episode vs the raw base file, by name, in Unity coordinates.
  const auto raw_eps = csg::io::read_json_file(data("ithor_rearrangement/val.json.gz")).at("FloorPlan24");
  const auto raw_base = csg::io::read_json_file(data("ithor/rooms/FloorPlan24_physics.json"));
  std::map<std::string, csg::io::json> by_name;
  for (const auto& [k, o] : raw_base.items()) by_name[o.at("name").get<std::string>()] = o;
  std::size_t total_moved = 0;
  for (std::size_t e = 0; e < 10; ++e) {
    for (PoseSet which : {PoseSet::start, PoseSet::target}) {
      const csg::Scene s = csg::io::apply_rearrangement(base, eps[e], which);
      std::set<std::string> expected;
      for (const auto& p : raw_eps[e].at(which == PoseSet::start ? "starting_poses" : "target_poses")) {
        const auto& o = by_name.at(p.at("name").get<std::string>());
        double d2 = 0;
        for (const char* ax : {"x", "y", "z"}) {
          const double d = p["position"][ax].get<double>() - o["position"][ax].get<double>();
          d2 += d * d;
        }
        if (std::sqrt(d2) > 1e-3) expected.insert(o.at("objectId").get<std::string>());
      }
      std::set<std::string> moved;
      ASSERT_EQ(s.objects.size(), base.objects.size());
      for (std::size_t i = 0; i < s.objects.size(); ++i) {
        const csg::Object& a = base.objects[i];
        const csg::Object& b = s.objects[i];
        ASSERT_EQ(a.id, b.id);
        if ((a.position - b.position).norm() > 1e-3) moved.insert(b.id);
        if (a.role == Role::stationary) {
          EXPECT_EQ(a.box.center, b.box.center);
          EXPECT_EQ(a.parent, b.parent);
        }
        // The box travels with the pivot: a turn keeps the pivot-to-centre distance.
        if (b.role == Role::movable) {
          EXPECT_NEAR((b.box.center - b.position).norm(), (a.box.center - a.position).norm(), 1e-9) << b.id;
        }
      }
      EXPECT_EQ(moved, expected) << "episode " << e;
      EXPECT_EQ(csg::io::changed_objects(base, eps[e], which).size(), expected.size());
      total_moved += moved.size();
    }
  }
  EXPECT_GT(total_moved, 0u);
}

TEST(RearrangementData, InferredReceptaclesOnAHandCheckedEpisode) {
  CSG_REQUIRE_DATA("ithor_rearrangement/val.json.gz");
  CSG_REQUIRE_DATA("ithor/rooms");
  const csg::Scene base = csg::io::import_ithor(data("ithor/rooms/FloorPlan24_physics.json"));
  const auto eps = csg::io::load_rearrangement(data("ithor_rearrangement/val.json.gz"), {}, "FloorPlan24");
  // val FloorPlan24 episode 0, worked out from the raw boxes (see docs/importers.md):
  const csg::Scene t = csg::io::apply_rearrangement(base, eps[0], PoseSet::target);
  EXPECT_EQ(t.id, "FloorPlan24/ep0/target");
  // Salt shaker moved into the sink: centre inside Sink and SinkBasin, the basin is smaller.
  const csg::Object& salt = t.get_object("SaltShaker|+00.97|+00.81|+02.12");
  EXPECT_EQ(salt.parent, "Sink|-01.70|+00.73|+03.83|SinkBasin");
  EXPECT_EQ(salt.relation, Relation::in);
  // Bowl: bottom 1.7 cm below the counter's top, footprint inside -> on the counter.
  const auto bowl =
      std::find_if(t.objects.begin(), t.objects.end(), [](const auto& o) { return o.name == "Bowl_21eb5c01"; });
  ASSERT_NE(bowl, t.objects.end());
  EXPECT_EQ(bowl->parent, "CounterTop|-02.08|+00.86|+03.80");
  EXPECT_EQ(bowl->relation, Relation::on);
  const csg::Scene s = csg::io::apply_rearrangement(base, eps[0], PoseSet::start);
  const auto egg =
      std::find_if(s.objects.begin(), s.objects.end(), [](const auto& o) { return o.name == "Egg_bfeeb8dc"; });
  ASSERT_NE(egg, s.objects.end());
  EXPECT_EQ(egg->parent, "DiningTable|-00.92|00.00|+01.20");  // was in the fridge in the base room
  EXPECT_EQ(egg->relation, Relation::on);
  EXPECT_EQ(base.find_object(egg->id)->parent, "Fridge|-02.64|+00.00|+02.13");
}

}  // namespace
