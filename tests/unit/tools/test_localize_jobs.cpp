#include <gtest/gtest.h>

#include "common/localize_jobs.hpp"
#include "csg/error.hpp"
#include "csg_test.hpp"

using namespace csg;

TEST(LocalizeJobs, ReadsTargetsRobotsAndRelativePaths) {
  test::TempDir dir;
  const auto list = dir / "jobs.jsonl";
  test::write_text(list,
      "{\"scene\": \"a.json\", \"targets\": [\"mug\", \"the remote\"], \"robot\": [1.5, -2]}\n"
      "  \n"
      "{\"scene\": \"/abs/b.json\"}\n");
  const auto jobs = io::read_localize_jobs(list.string(), {"book"}, Vec2(0.5, 0.5));
  ASSERT_EQ(jobs.size(), 2u);
  EXPECT_EQ(jobs[0].scene, dir.path().string() + "/a.json");
  EXPECT_EQ(jobs[0].targets, (std::vector<std::string>{"mug", "the remote"}));
  ASSERT_TRUE(jobs[0].robot);
  EXPECT_EQ(*jobs[0].robot, Vec2(1.5, -2.0));
  EXPECT_EQ(jobs[1].scene, "/abs/b.json");
  EXPECT_EQ(jobs[1].targets, (std::vector<std::string>{"book"}));
  EXPECT_EQ(*jobs[1].robot, Vec2(0.5, 0.5));
}

TEST(LocalizeJobs, BadLinesNameTheLineAndField) {
  test::TempDir dir;
  auto expect = [&](const std::string& text, ErrorCode code, const std::string& field,
                    std::vector<std::string> targets) {
    const auto list = dir / "bad.jsonl";
    test::write_text(list, text);
    try {
      io::read_localize_jobs(list.string(), targets);
      FAIL() << text;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), code) << text;
      EXPECT_EQ(e.field(), field) << text;
      EXPECT_EQ(e.file(), list.string());
    }
  };
  expect("{\"scene\": 3}\n", ErrorCode::parse, "line 1.scene", {"mug"});
  expect("{\"scene\": \"a\"}\n{\"scene\": \"a\", \"robot\": [1]}\n", ErrorCode::parse, "line 2.robot", {"mug"});
  expect("{\"scene\": \"a\", \"targets\": [\"x\", 2]}\n", ErrorCode::parse, "line 1.targets[1]", {});
  expect("{\"scene\": \"a\", \"targets\": \"mug\"}\n", ErrorCode::parse, "line 1.targets", {});
  expect("{\"scene\": \"a\"}\n", ErrorCode::usage, "line 1.targets", {});
  EXPECT_THROW(io::read_localize_jobs((dir / "missing.jsonl").string()), Error);
}
