#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "csg/error.hpp"
#include "csg/io/json.hpp"
#include "csg_test.hpp"

using namespace csg;

namespace {

// Records the events of the subtree at `path` as text, and refuses any string equal to `refuse`.
class Recorder final : public io::SubtreeReader {
 public:
  explicit Recorder(std::string path, std::string refuse = "") : path_(std::move(path)), refuse_(std::move(refuse)) {}
  bool take(const std::string& path) override {
    seen.push_back(path);
    return path == path_;
  }
  bool null() override { return add("null"); }
  bool boolean(bool v) override { return add(v ? "true" : "false"); }
  bool number_integer(number_integer_t v) override { return add(std::to_string(v)); }
  bool number_unsigned(number_unsigned_t v) override { return add(std::to_string(v) + "u"); }
  bool number_float(number_float_t, const string_t& s) override { return add(s); }
  bool string(string_t& v) override { return v != refuse_ && add("'" + v + "'"); }
  bool binary(binary_t&) override { return add("binary"); }
  bool start_object(std::size_t) override { return add("{"); }
  bool end_object() override { return add("}"); }
  bool start_array(std::size_t) override { return add("["); }
  bool end_array() override { return add("]"); }
  bool key(string_t& k) override { return add(k + ":"); }

  std::string events;
  std::vector<std::string> seen;  // every path offered

 private:
  bool add(const std::string& e) {
    events += e + " ";
    return true;
  }
  std::string path_, refuse_;
};

const char* kDoc = R"({"a": [1, {"b": {"c": [2, -3, "x"], "d": null}}], "e": {"b": 4}, "f": true})";

}  // namespace

TEST(ParseJsonWith, HandsOverTheTakenSubtreeAndKeepsTheRest) {
  Recorder r("a[1].b");
  const auto doc = io::parse_json_with(kDoc, "doc.json", {}, r);
  ASSERT_TRUE(doc.has_value());
  EXPECT_EQ(r.events, "{ c: [ 2u -3 'x' ] d: null } ");
  // The tree: the document with an empty object in the subtree's place.
  io::json want = io::json::parse(kDoc);
  want["a"][1]["b"] = io::json::object();
  EXPECT_EQ(*doc, want);
  // Every object or array outside the taken subtree is offered, with its path spelled as
  // JsonField spells it; nothing inside the taken one is.
  EXPECT_EQ(r.seen, (std::vector<std::string>{"", "a", "a[1]", "a[1].b", "e"}));
}

TEST(ParseJsonWith, WithoutATakenSubtreeItIsParseJson) {
  Recorder r("nowhere");
  const auto doc = io::parse_json_with(kDoc, "doc.json", {}, r);
  ASSERT_TRUE(doc.has_value());
  EXPECT_EQ(*doc, io::parse_json(kDoc, "doc.json"));
  EXPECT_TRUE(r.events.empty());
  // A repeated key keeps the last value, as parse_json() does.
  const auto dup = io::parse_json_with(R"({"k": 1, "k": {"z": 2}})", "dup.json", {}, r);
  ASSERT_TRUE(dup.has_value());
  EXPECT_EQ((*dup)["k"]["z"], 2);
}

TEST(ParseJsonWith, AReaderThatGivesUpYieldsNothing) {
  Recorder r("a[1].b", "x");
  EXPECT_FALSE(io::parse_json_with(kDoc, "doc.json", {}, r).has_value());
}

TEST(ParseJsonWith, SyntaxErrorsAndLimitsThrowAsInParseJson) {
  Recorder r("a[1].b");
  for (const std::string bad : {R"({"a": [1, {"b": {"c": [2,, 3]}}]})", R"({"a": [1, {"b": {"c": 1e400}}]})", ""}) {
    const Error want = test::catch_error([&] { (void)io::parse_json(bad, "bad.json"); });
    const Error got = test::catch_error([&] { (void)io::parse_json_with(bad, "bad.json", {}, r); });
    EXPECT_EQ(got.code(), want.code()) << bad;
    EXPECT_EQ(got.file(), "bad.json");
    EXPECT_STREQ(got.what(), want.what()) << bad;
  }
  Limits shallow;
  shallow.max_json_depth = 2;
  const Error e = test::catch_error([&] { (void)io::parse_json_with(kDoc, "deep.json", shallow, r); });
  EXPECT_EQ(e.code(), ErrorCode::limit);
}
