// The seeded draw of known movable objects (csg/known.hpp) that training and csg-eval links use.
#include <gtest/gtest.h>

#include <set>

#include "csg/error.hpp"
#include "csg/known.hpp"

namespace {

using namespace csg;

Object make(const std::string& id, Role role, const std::string& parent = {}) {
  Object o;
  o.id = id;
  o.category = id;
  o.role = role;
  o.box = Box{Vec3(0, 0, 0.5), Vec3(0.2, 0.2, 0.2)};
  o.position = o.box.center;
  if (!parent.empty()) {
    o.parent = parent;
    o.relation = Relation::on;
  }
  return o;
}

// A table with a tray on it; a cup on the tray and a spoon in the cup; ten books on the table.
Scene scene() {
  Scene s;
  s.id = "s";
  s.objects.push_back(make("table", Role::stationary));
  s.objects.push_back(make("tray", Role::movable, "table"));
  s.objects.push_back(make("cup", Role::movable, "tray"));
  s.objects.push_back(make("spoon", Role::movable, "cup"));
  for (int k = 0; k < 10; ++k) s.objects.push_back(make("book" + std::to_string(k), Role::movable, "table"));
  s.reindex();
  return s;
}

std::set<std::string> known_ids(const Scene& s) {
  std::set<std::string> ids;
  for (const Object& o : s.objects)
    if (o.known) ids.insert(o.id);
  return ids;
}

}  // namespace

TEST(KnownFraction, CandidatesAreTheOtherMovablesNotRestingOnTheTarget) {
  const Scene s = scene();
  const auto tray = static_cast<std::size_t>(s.object_index("tray"));
  // The cup rests on the tray and the spoon on it through the cup: seeing them shows the tray.
  const std::vector<std::size_t> c = known_candidates(s, tray);
  ASSERT_EQ(c.size(), 10u);
  for (const std::size_t i : c) EXPECT_EQ(s.objects[i].id.rfind("book", 0), 0u) << s.objects[i].id;
  // For the cup, the tray below it may be known; the spoon in it may not.
  const std::vector<std::size_t> cc = known_candidates(s, static_cast<std::size_t>(s.object_index("cup")));
  EXPECT_EQ(cc.size(), 11u);
  EXPECT_EQ(cc.front(), tray);
}

TEST(KnownFraction, MarksTheRoundedShareTheSameWayForOneSeed) {
  const Scene base = scene();
  const auto tray = static_cast<std::size_t>(base.object_index("tray"));
  for (const auto& [f, want] : {std::pair{0.0, 0u}, {0.25, 3u}, {0.5, 5u}, {1.0, 10u}}) {
    Scene s = base;
    s.objects[2].known = true;  // cleared first: the draw decides alone
    EXPECT_EQ(mark_known_fraction(s, tray, f, 7), want) << f;
    const auto ids = known_ids(s);
    EXPECT_EQ(ids.size(), want) << f;
    for (const std::string& id : ids) EXPECT_EQ(id.rfind("book", 0), 0u) << id;
    Scene again = base;
    mark_known_fraction(again, tray, f, 7);
    EXPECT_EQ(known_ids(again), ids) << f;
  }
  // Other seeds draw other sets (120 sets of 3 books; 20 seeds cannot all agree by chance).
  std::set<std::set<std::string>> drawn;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    Scene s = base;
    mark_known_fraction(s, tray, 0.25, known_seed(seed, s.id, "tray"));
    drawn.insert(known_ids(s));
  }
  EXPECT_GT(drawn.size(), 5u);
  EXPECT_NE(known_seed(1, "s", "tray"), known_seed(1, "s", "cup"));
  EXPECT_NE(known_seed(1, "s", "tray"), known_seed(2, "s", "tray"));
  EXPECT_EQ(known_seed(1, "s", "tray"), known_seed(1, "s", "tray"));
}

TEST(KnownFraction, RejectsBadFractionsAndStationaryTargets) {
  Scene s = scene();
  EXPECT_THROW(mark_known_fraction(s, 1, 1.5, 1), Error);
  EXPECT_THROW(mark_known_fraction(s, 1, -0.1, 1), Error);
  EXPECT_THROW(mark_known_fraction(s, 0, 0.5, 1), Error);   // the table
  EXPECT_THROW(mark_known_fraction(s, 99, 0.5, 1), Error);  // no such object
}
