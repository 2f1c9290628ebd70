// infer_support / choose_support on hand-made boxes. Every expected parent below follows from the
// box numbers written next to it (tops = centre.z + size.z / 2, bottoms = centre.z - size.z / 2).
#include <gtest/gtest.h>

#include "csg/io/scene_json.hpp"
#include "csg/support.hpp"
#include "csg_test.hpp"

namespace {

using csg::Box;
using csg::Object;
using csg::Relation;
using csg::Role;
using csg::Scene;
using csg::Vec3;

Object make(const std::string& id, Role role, Vec3 center, Vec3 size) {
  Object o;
  o.id = id;
  o.category = id;
  o.role = role;
  o.box = Box{center, size};
  o.position = center;
  return o;
}

Scene scene_of(std::vector<Object> objs) {
  Scene s;
  s.id = "t";
  s.objects = std::move(objs);
  s.reindex();
  return s;
}

// Table: top at 0.75, footprint [-0.5, 0.5]^2.
Object table() { return make("Table", Role::stationary, {0, 0, 0.375}, {1, 1, 0.75}); }

TEST(Support, OnWhenBottomTouchesTopAndFootprintInside) {
  Scene s = scene_of({table(), make("Cup", Role::movable, {0.1, 0.1, 0.80}, {0.1, 0.1, 0.1})});  // bottom 0.75
  csg::infer_support(s);
  EXPECT_EQ(s.objects[1].parent, "Table");
  EXPECT_EQ(s.objects[1].relation, Relation::on);
  EXPECT_TRUE(s.objects[0].parent.empty());  // stationary: not considered by default
}

TEST(Support, OnToleranceIsInclusiveAndBounded) {
  // bottom 0.79: gap 0.04 <= 0.05 -> on
  Scene a = scene_of({table(), make("Cup", Role::movable, {0, 0, 0.84}, {0.1, 0.1, 0.1})});
  csg::infer_support(a);
  EXPECT_EQ(a.objects[1].parent, "Table");
  // bottom 0.81: gap 0.06 > 0.05 -> nothing (floating)
  Scene b = scene_of({table(), make("Cup", Role::movable, {0, 0, 0.86}, {0.1, 0.1, 0.1})});
  csg::infer_support(b);
  EXPECT_TRUE(b.objects[1].parent.empty());
  EXPECT_EQ(b.objects[1].relation, Relation::none);
}

TEST(Support, FootprintMustLieInsideWithinMargin) {
  // cup x-range [0.46, 0.56]: overhang 0.06 > margin 0.02 -> not on
  Scene a = scene_of({table(), make("Cup", Role::movable, {0.51, 0, 0.80}, {0.1, 0.1, 0.1})});
  csg::infer_support(a);
  EXPECT_TRUE(a.objects[1].parent.empty());
  // cup x-range [0.41, 0.51]: overhang 0.01 <= 0.02 -> on
  Scene b = scene_of({table(), make("Cup", Role::movable, {0.46, 0, 0.80}, {0.1, 0.1, 0.1})});
  csg::infer_support(b);
  EXPECT_EQ(b.objects[1].parent, "Table");
}

TEST(Support, InWhenCentreInsideBox) {
  // Cabinet z-range [0, 1]; cup centre (2, 0, 0.3) inside it.
  Scene s = scene_of({make("Cabinet", Role::stationary, {2, 0, 0.5}, {0.6, 0.6, 1.0}),
      make("Cup", Role::movable, {2, 0, 0.3}, {0.1, 0.1, 0.1})});
  csg::infer_support(s);
  EXPECT_EQ(s.objects[1].parent, "Cabinet");
  EXPECT_EQ(s.objects[1].relation, Relation::in);
}

TEST(Support, NeitherClearsAnOldParent) {
  // On the floor beside the table: no stationary top at its bottom (0), centre outside the table.
  Scene s = scene_of({table(), make("Ball", Role::movable, {3, 0, 0.1}, {0.2, 0.2, 0.2})});
  s.objects[1].parent = "Table";
  s.objects[1].relation = Relation::on;
  csg::infer_support(s);
  EXPECT_TRUE(s.objects[1].parent.empty());
  EXPECT_EQ(s.objects[1].relation, Relation::none);
}

TEST(Support, MovableItemsAreNeverSupporters) {
  // Cup (bottom 0.77) sits on a plate (movable, top 0.77) on the table (top 0.75, gap 0.02).
  Scene s = scene_of({table(), make("Plate", Role::movable, {0, 0, 0.76}, {0.3, 0.3, 0.02}),
      make("Cup", Role::movable, {0, 0, 0.82}, {0.1, 0.1, 0.1})});
  csg::infer_support(s);
  EXPECT_EQ(s.objects[2].parent, "Table");
}

TEST(Support, TieBreakOnClosestTopThenSmallerFootprintThenOrder) {
  // Two surfaces under the cup (bottom 0.76): tops 0.75 (gap 0.01) and 0.76 (gap 0) -> the second.
  Scene a = scene_of({table(), make("Tray", Role::stationary, {0, 0, 0.38}, {0.4, 0.4, 0.76}),
      make("Cup", Role::movable, {0, 0, 0.81}, {0.1, 0.1, 0.1})});
  csg::infer_support(a);
  EXPECT_EQ(a.objects[2].parent, "Tray");
  // Equal tops (0.75): the smaller footprint (0.4 x 0.4 < 1 x 1) wins, whatever the order.
  Scene b = scene_of({make("Small", Role::stationary, {0, 0, 0.375}, {0.4, 0.4, 0.75}), table(),
      make("Cup", Role::movable, {0, 0, 0.80}, {0.1, 0.1, 0.1})});
  csg::infer_support(b);
  EXPECT_EQ(b.objects[2].parent, "Small");
  // Identical boxes: the first in scene order.
  Scene c = scene_of({make("A", Role::stationary, {0, 0, 0.375}, {1, 1, 0.75}),
      make("B", Role::stationary, {0, 0, 0.375}, {1, 1, 0.75}),
      make("Cup", Role::movable, {0, 0, 0.80}, {0.1, 0.1, 0.1})});
  csg::infer_support(c);
  EXPECT_EQ(c.objects[2].parent, "A");
}

TEST(Support, SmallestContainerWins) {
  // Sponge centre (0, 0, 0.7) inside both Sink (1 x 1 x 1) and SinkBasin (0.5 x 0.5 x 0.3).
  Scene s = scene_of({make("Sink", Role::stationary, {0, 0, 0.5}, {1, 1, 1}),
      make("SinkBasin", Role::stationary, {0, 0, 0.75}, {0.5, 0.5, 0.3}),
      make("Sponge", Role::movable, {0, 0, 0.7}, {0.1, 0.1, 0.05})});
  csg::infer_support(s);
  EXPECT_EQ(s.objects[2].parent, "SinkBasin");
  EXPECT_EQ(s.objects[2].relation, Relation::in);
}

TEST(Support, ShelfInsideContainerBeatsContainer) {
  // ShelvingUnit z [0, 2] contains the book's centre (1.1); the Shelf (top 1.0, centre inside the
  // unit) is right under the book's bottom (1.0) -> on Shelf.
  Scene s = scene_of({make("ShelvingUnit", Role::stationary, {0, 0, 1}, {1, 0.4, 2}),
      make("Shelf", Role::stationary, {0, 0, 0.99}, {0.9, 0.35, 0.02}),
      make("Book", Role::movable, {0, 0, 1.1}, {0.2, 0.15, 0.2})});
  csg::infer_support(s);
  EXPECT_EQ(s.objects[2].parent, "Shelf");
  EXPECT_EQ(s.objects[2].relation, Relation::on);
}

TEST(Support, ContainerBeatsUnrelatedSurfaceBelow) {
  // Upper drawer z [0.5, 0.8] contains the sock's centre (0.55); the lower drawer's top (0.5)
  // touches the sock's bottom (0.5) but lies outside the upper drawer -> in the upper drawer.
  Scene s = scene_of({make("DrawerLow", Role::stationary, {0, 0, 0.35}, {0.6, 0.4, 0.3}),
      make("DrawerHigh", Role::stationary, {0, 0, 0.65}, {0.6, 0.4, 0.3}),
      make("Sock", Role::movable, {0, 0, 0.55}, {0.1, 0.1, 0.1})});
  csg::infer_support(s);
  EXPECT_EQ(s.objects[2].parent, "DrawerHigh");
  EXPECT_EQ(s.objects[2].relation, Relation::in);
}

TEST(Support, AllObjectsModeKeepsParentsAndNeverMakesCycles) {
  // Two identical stationary boxes each contain the other's centre; the second must not pick the first
  // once the first has picked it.
  Scene s = scene_of({make("A", Role::stationary, {0, 0, 0.5}, {1, 1, 1}),
      make("B", Role::stationary, {0, 0, 0.5}, {1, 1, 1}), make("C", Role::stationary, {5, 0, 0.5}, {1, 1, 1})});
  s.objects[2].parent = "A";  // already has a parent: kept as it is
  s.objects[2].relation = Relation::on;
  csg::SupportOptions opts;
  opts.movable_only = false;
  csg::infer_support(s, opts);
  EXPECT_EQ(s.objects[0].parent, "B");
  EXPECT_TRUE(s.objects[1].parent.empty());
  EXPECT_EQ(s.objects[2].parent, "A");
  EXPECT_NO_THROW(csg::validate(s));
}

TEST(Support, BoxRelation) {
  const Box parent{{0, 0, 0.5}, {1, 1, 1}};
  EXPECT_EQ(csg::box_relation(Box{{0, 0, 0.5}, {0.1, 0.1, 0.1}}, parent), Relation::in);
  EXPECT_EQ(csg::box_relation(Box{{0, 0, 1.05}, {0.1, 0.1, 0.1}}, parent), Relation::on);
}

}  // namespace

namespace {

// The noisy-box fixture tests/data/support/noisy_scan.json; each object's "note" derives its
// expected supporter from the box numbers.
Scene noisy_scan() {
  const std::string path = (csg::test::source_dir() / "tests/data/support/noisy_scan.json").string();
  return csg::io::load_scene(path);
}

csg::SupportOptions scan_options() {
  csg::SupportOptions o;
  o.scan_noise = true;
  return o;
}

void expect_support(const Scene& s, const std::string& id, const std::string& parent, Relation rel) {
  const Object& o = s.get_object(id);
  EXPECT_EQ(o.parent, parent) << id;
  EXPECT_EQ(o.relation, rel) << id;
}

TEST(ScanNoise, NoisyBoxesFindTheirSupporters) {
  Scene s = noisy_scan();
  csg::infer_support(s, scan_options());
  expect_support(s, "tissue_box", "nightstand", Relation::on);
  expect_support(s, "remote", "nightstand", Relation::on);
  expect_support(s, "book", "bookshelf", Relation::in);
  expect_support(s, "cup", "table", Relation::on);
  expect_support(s, "phone", "", Relation::none);
  expect_support(s, "bottle", "sink", Relation::in);
  expect_support(s, "ball", "", Relation::none);
}

TEST(ScanNoise, TheCleanRuleMissesThemAndStaysTheDefault) {
  Scene s = noisy_scan();
  csg::infer_support(s);
  expect_support(s, "tissue_box", "nightstand", Relation::in);  // the centre sank into the nightstand's box
  expect_support(s, "remote", "nightstand", Relation::in);
  expect_support(s, "book", "bookshelf", Relation::in);
  expect_support(s, "cup", "", Relation::none);  // its footprint is not inside the table's
  expect_support(s, "phone", "", Relation::none);
  expect_support(s, "bottle", "sink", Relation::in);
  expect_support(s, "ball", "", Relation::none);
}

TEST(ScanNoise, MarginsAreTheOptions) {
  // With no centre margin the tissue box (centre 8 cm below the top) is in the nightstand again,
  // and with an overlap of 70 % required the cup (60 %) loses the table.
  Scene s = noisy_scan();
  csg::SupportOptions o = scan_options();
  o.centre_margin = 0.0;
  o.min_footprint_overlap = 0.7;
  csg::infer_support(s, o);
  expect_support(s, "tissue_box", "nightstand", Relation::in);
  expect_support(s, "cup", "", Relation::none);
}

TEST(ScanNoise, CleanCasesKeepTheirSupportUnderTheScanRule) {
  // The clean fixtures above under the scan rule: a cup standing on the table is on it, a cup in
  // the cabinet (centre 0.3, far below the top 1.0) is in it.
  Scene a = scene_of({table(), make("Cup", Role::movable, {0.1, 0.1, 0.80}, {0.1, 0.1, 0.1})});
  csg::infer_support(a, scan_options());
  EXPECT_EQ(a.objects[1].parent, "Table");
  EXPECT_EQ(a.objects[1].relation, Relation::on);
  Scene b = scene_of({make("Cabinet", Role::stationary, {2, 0, 0.5}, {0.6, 0.6, 1.0}),
      make("Cup", Role::movable, {2, 0, 0.3}, {0.1, 0.1, 0.1})});
  csg::infer_support(b, scan_options());
  EXPECT_EQ(b.objects[1].parent, "Cabinet");
  EXPECT_EQ(b.objects[1].relation, Relation::in);
}

}  // namespace
