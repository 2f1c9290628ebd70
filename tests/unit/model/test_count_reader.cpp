// The pair-count tables read from parser events (src/model/count_reader.hpp) against the same
// documents read through the JSON tree (CooccurrenceTable::from_json of io::parse_json).
#include <gtest/gtest.h>

#include <string>

#include "count_reader.hpp"
#include "csg/error.hpp"
#include "csg/io/json.hpp"
#include "csg/model/cooccurrence.hpp"
#include "csg/model/features.hpp"
#include "csg/model/weights_file.hpp"
#include "csg_test.hpp"

using namespace csg;
using model::CooccurrenceTable;

namespace {

CooccurrenceTable sample() {
  CooccurrenceTable t;
  for (int k = 0; k < 7; ++k) t.add("mug", "counter top", k % 3 != 0), t.add("mug", "sink", k == 2);
  t.add("remote control", "sofa", true);
  t.add("remote control", "tv stand", false);
  t.add("apple", "fridge", true);
  return t;
}

void expect_same(const CooccurrenceTable& a, const CooccurrenceTable& b) {
  EXPECT_EQ(a.overall().linked, b.overall().linked);
  EXPECT_EQ(a.overall().total, b.overall().total);
  ASSERT_EQ(a.targets().size(), b.targets().size());
  for (const auto& [name, ta] : a.targets()) {
    const auto* tb = b.find_target(name);
    ASSERT_NE(tb, nullptr) << name;
    EXPECT_EQ(ta.all.linked, tb->all.linked) << name;
    EXPECT_EQ(ta.all.total, tb->all.total) << name;
    ASSERT_EQ(ta.items.size(), tb->items.size()) << name;
    for (const auto& [item, ca] : ta.items) {
      const auto* cb = b.find_pair(name, item);
      ASSERT_NE(cb, nullptr) << name << " / " << item;
      EXPECT_EQ(ca.linked, cb->linked);
      EXPECT_EQ(ca.total, cb->total);
    }
  }
}

// What the tree reads of `text`: the table, or the error.
CooccurrenceTable through_tree(const std::string& text) {
  return CooccurrenceTable::from_json(io::parse_json(text, "t.json"), "t.json");
}

void replace(std::string& s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  s.replace(at, from.size(), to);
}

}  // namespace

TEST(CountReader, ReadsWhatTheLibraryWritesAsTheTreeDoes) {
  const std::string text = sample().to_json();
  model::detail::TargetCountsReader reader;
  const auto doc = io::parse_json_with(text, "t.json", {}, reader);
  ASSERT_TRUE(doc.has_value());
  EXPECT_TRUE(reader.done());  // the events path was taken, not the fallback
  EXPECT_TRUE((*doc)["targets"].empty());
  expect_same(CooccurrenceTable::from_json(*doc, "t.json", {}, &reader), through_tree(text));
  expect_same(CooccurrenceTable::parse(text, "t.json"), sample());
}

TEST(CountReader, OtherSpellingsFallBackToTheTreeWithTheSameResult) {
  const std::string base = sample().to_json();
  // Accepted by the tree, not by the reader: a count written 5.0, keys out of order, a repeated key.
  std::string real = base, order = base, repeat = base;
  replace(real, "\"sofa\": [\n     1,\n     1\n    ]", "\"sofa\": [1.0, 1]");
  replace(order, "\"apple\"", "\"zzz apple\"");
  replace(repeat, "\"counter top\":", "\"counter top\": [0, 0], \"counter top\":");  // the last one counts
  for (const std::string* text : {&real, &order, &repeat}) {
    model::detail::TargetCountsReader reader;
    EXPECT_FALSE(io::parse_json_with(*text, "t.json", {}, reader).has_value()) << *text;
    expect_same(CooccurrenceTable::parse(*text, "t.json"), through_tree(*text));
  }
}

TEST(CountReader, WrongCountsAreReportedAsTheTreeReportsThem) {
  const std::string base = sample().to_json();
  std::string over = base, sum = base, extra = base, name = base;
  replace(over, "\"fridge\": [\n     1,\n     1\n    ]", "\"fridge\": [3, 1]");
  replace(sum, "\"all\": [\n    1,\n    1\n   ]", "\"all\": [0, 1]");
  replace(extra, "\"items\":", "\"other\": 1, \"items\":");
  replace(name, "\"sink\"", "\"Sink\"");
  for (const std::string* text : {&over, &sum, &extra, &name}) {
    const Error want = test::catch_error([&] { (void)through_tree(*text); });
    const Error got = test::catch_error([&] { (void)CooccurrenceTable::parse(*text, "t.json"); });
    EXPECT_EQ(got.code(), want.code()) << *text;
    EXPECT_EQ(got.field(), want.field()) << *text;
    EXPECT_STREQ(got.what(), want.what());
  }
}

TEST(CountReader, TheShippedWeightsFeaturesReadAsThroughTheTree) {
  const auto path = test::source_dir() / "data/models/csg-tl.csgm";
  const model::LoadedModel m = model::load_model(path.string());
  const model::FeatureOptions fast = model::FeatureOptions::parse(m.features_json, "weights file");
  const model::FeatureOptions tree =
      model::FeatureOptions::from_json(io::parse_json(m.features_json, "weights file"), "weights file");
  ASSERT_TRUE(fast.priors && tree.priors);
  ASSERT_EQ(fast.priors->size(), tree.priors->size());
  ASSERT_GE(fast.priors->size(), 1u);
  for (std::size_t k = 0; k < fast.priors->size(); ++k) {
    EXPECT_EQ(fast.priors->tables()[k].name, tree.priors->tables()[k].name);
    expect_same(fast.priors->tables()[k].counts, tree.priors->tables()[k].counts);
    EXPECT_GT(fast.priors->tables()[k].counts.targets().size(), 10u);
  }
  // And the reader did read them (not the fallback).
  model::detail::PriorCountsReader reader("priors.");
  ASSERT_TRUE(io::parse_json_with(m.features_json, "weights file", {}, reader).has_value());
  for (std::size_t k = 0; k < fast.priors->size(); ++k) EXPECT_NE(reader.table(k), nullptr) << k;
}
