// The csg-scene `known` field: read, written only when true, round-tripped; a
// non-boolean or a known stationary item is an error naming the file and the field; mark_known().
#include <gtest/gtest.h>

#include "csg/error.hpp"
#include "csg/io/scene_json.hpp"
#include "csg_test.hpp"

namespace {

using namespace csg;
using csg::test::TempDir;

const char* kScene = R"({
  "header": {"format": "csg-scene", "version": 1, "units": "m", "up_axis": "z", "floor_plane": "xy"},
  "scene": {"id": "k1"},
  "objects": [
    {"id": "counter", "category": "CounterTop", "role": "stationary",
     "box": {"center": [1, 0.3, 0.45], "size": [2, 0.6, 0.9]}},
    {"id": "cup", "category": "Cup", "role": "movable", "known": true, "parent": "counter", "relation": "on",
     "box": {"center": [1.2, 0.3, 0.95], "size": [0.1, 0.1, 0.1]}},
    {"id": "mug", "category": "Mug", "role": "movable",
     "box": {"center": [0.8, 0.3, 0.95], "size": [0.1, 0.1, 0.1]}}
  ]
})";

Scene parse(const std::string& text, const std::string& file = "in.json") {
  return io::scene_from_json(io::parse_json(text, file), file);
}

std::string mutate(const std::string& from, const std::string& to) {
  std::string s = kScene;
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

}  // namespace

TEST(SceneKnown, ReadsTheFieldAndDefaultsToFalse) {
  const Scene s = parse(kScene);
  EXPECT_TRUE(s.get_object("cup").known);
  EXPECT_FALSE(s.get_object("mug").known);  // an old file without the field: nothing is known
  EXPECT_FALSE(s.get_object("counter").known);
}

TEST(SceneKnown, RoundTripsAndIsWrittenOnlyWhenTrue) {
  TempDir tmp;
  const Scene a = parse(kScene);
  io::save_scene(a, (tmp / "a.json").string());
  const Scene b = io::load_scene((tmp / "a.json").string());
  for (std::size_t i = 0; i < a.objects.size(); ++i) EXPECT_EQ(a.objects[i].known, b.objects[i].known) << i;
  io::save_scene(b, (tmp / "b.json").string());
  const std::string text = csg::test::read_text(tmp / "a.json");
  EXPECT_EQ(text, csg::test::read_text(tmp / "b.json"));
  // One object is known: the field appears once, so files without known objects keep their bytes.
  ASSERT_NE(text.find("\"known\": true"), std::string::npos);
  EXPECT_EQ(text.find("\"known\""), text.rfind("\"known\""));
}

TEST(SceneKnown, NonBooleanNamesTheFileAndField) {
  expect_error(mutate(R"("known": true)", R"("known": "yes")"), ErrorCode::parse, "objects[1].known",
      "expected a boolean, got a string");
  expect_error(mutate(R"("known": true)", R"("known": 1)"), ErrorCode::parse, "objects[1].known", "expected a boolean");
  // null is an absent field, as for every optional field of the format.
  EXPECT_FALSE(parse(mutate(R"("known": true)", R"("known": null)")).get_object("cup").known);
}

TEST(SceneKnown, OnlyAMovableObjectCanBeKnown) {
  expect_error(mutate(R"("role": "stationary",)", R"("role": "stationary", "known": true,)"), ErrorCode::invalid,
      "objects[0].known", "only a movable object can be known");
  // false is harmless anywhere.
  EXPECT_NO_THROW(parse(mutate(R"("role": "stationary",)", R"("role": "stationary", "known": false,)")));
}

TEST(SceneKnown, MarkKnownByIdOrAll) {
  Scene s = parse(kScene);
  mark_known(s, {"mug"});
  EXPECT_TRUE(s.get_object("mug").known);
  Scene t = parse(kScene);
  mark_known(t, {}, /*all=*/true);
  EXPECT_TRUE(t.get_object("mug").known);
  EXPECT_TRUE(t.get_object("cup").known);
  EXPECT_FALSE(t.get_object("counter").known);
  for (const auto& [ids, words] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"mug", "nope"}, "no object with id 'nope'"}, {{"counter"}, "'counter' is a stationary item"}}) {
    Scene u = parse(kScene);
    try {
      mark_known(u, ids, false, "in.json");
      FAIL() << words;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::usage);
      EXPECT_EQ(e.file(), "in.json");
      EXPECT_EQ(e.field(), "known");
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
    EXPECT_FALSE(u.get_object("mug").known);  // nothing changed on an error
  }
}
