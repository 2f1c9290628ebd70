// The two JSON lexers (io::JsonLexer): simdjson's values replayed as nlohmann's parser events
// must give every reader what nlohmann's own parser gives it, tree, types and errors alike.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "csg/error.hpp"
#include "csg/io/json.hpp"
#include "csg/model/features.hpp"
#include "csg/model/weights_file.hpp"
#include "csg_test.hpp"

using namespace csg;

namespace {

// The tree with every number's type (unsigned, signed, float), which dump() would hide ("0" is
// written alike for 0u and a signed -0).
std::string typed(const io::json& j) {
  switch (j.type()) {
    case io::json::value_t::object: {
      std::string s = "{";
      for (const auto& [k, v] : j.items()) s += io::json(k).dump() + ":" + typed(v) + ",";
      return s + "}";
    }
    case io::json::value_t::array: {
      std::string s = "[";
      for (const auto& v : j) s += typed(v) + ",";
      return s + "]";
    }
    case io::json::value_t::number_unsigned: return "u" + j.dump();
    case io::json::value_t::number_integer: return "i" + std::to_string(j.get<std::int64_t>());
    case io::json::value_t::number_float: return "f" + j.dump();
    default: return j.dump();
  }
}

// What each entry point makes of `text` with `lexer`: its tree or its error.
std::string outcome(const std::string& text, io::JsonLexer lexer) {
  const io::JsonLexer before = io::set_json_lexer(lexer);
  std::string out;
  for (const io::DuplicateKeys d : {io::DuplicateKeys::keep_last, io::DuplicateKeys::reject}) {
    try {
      out += "ok " + typed(io::parse_json(text, "t.json", {}, d)) + "\n";
    } catch (const Error& e) {
      out += "error " + std::string(e.what()) + "\n";
    }
  }
  io::json j;
  const std::optional<Error> e = io::try_parse_json(text, "t.json", {}, j);
  out += e ? "error " + std::string(e->what()) : "ok " + typed(j);
  io::set_json_lexer(before);
  return out;
}

void expect_same(const std::string& text) {
  EXPECT_EQ(outcome(text, io::JsonLexer::automatic), outcome(text, io::JsonLexer::nlohmann)) << text;
}

}  // namespace

TEST(JsonLexer, NumbersStringsAndStructureAsNlohmannReadsThem) {
  if (!io::has_fast_json()) GTEST_SKIP() << "built without simdjson (CSG_WITH_SIMDJSON=OFF): one lexer";
  for (const std::string t :
      {R"({"a": 1, "b": -1, "c": 0, "d": -0, "e": -0.0, "f": 1.5, "g": 1e2, "h": 1E-3, "i": -2.5e+3})",
          R"([18446744073709551615, 18446744073709551616, 9223372036854775807, 9223372036854775808,
              -9223372036854775808, -9223372036854775809, 1e400, 1e-400, 0.1, 123456789012345678901234567890])",
          R"({"k": 1, "k": {"z": 2}, "k2": [], "k2": null})",
          R"({"s": "a\"b\\c\/d\b\f\n\r\t\u00e9\ud83d\ude00\u0000 x-0 -0, ", "-0": -0})", R"({"bad escape": "\x"})",
          R"({"lone": "\ud800"})", R"("top-level string")", "42", "-0", "true", "null", "  [ ]  ", "{}", "", " ",
          "[1,]", "[1 2]", "{\"a\" 1}", "[1] [2]", "[1] x", "\xEF\xBB\xBF[1]", "[\"\x01\"]", "[\"\xC3\xA9\"]",
          "[\"\xC0\xAF\"]", "[\"\xED\xA0\x80\"]", "[\"\xF4\x90\x80\x80\"]", "[NaN]", "[Infinity]", "[-]", "[01]",
          "[1.]", "[.5]", "[+1]", "[tru]", "{\"a\":1}}", "[[[[[[1]]]]]]"}) {
    expect_same(t);
  }
}

// Random documents and random edits of them: every outcome, tree or error, is the reference's.
TEST(JsonLexer, RandomDocumentsAndEditsAgree) {
  if (!io::has_fast_json()) GTEST_SKIP() << "built without simdjson (CSG_WITH_SIMDJSON=OFF): one lexer";
  std::mt19937 rng(1225);
  const std::vector<std::string> atoms = {"0", "-0", "7", "-12", "3.25", "-0.5", "1e3", "18446744073709551615", "true",
      "false", "null", "\"\"", "\"x\"", "\"\\u00e9\\n\"", "\"-0\"", "1e999"};
  std::function<std::string(int)> value = [&](int depth) -> std::string {
    const unsigned pick = rng() % (depth > 3 ? 1 : 3);
    if (pick == 0) return atoms[rng() % atoms.size()];
    std::string s = pick == 1 ? "[" : "{";
    const int n = static_cast<int>(rng() % 4);
    for (int i = 0; i < n; ++i) {
      if (i) s += ", ";
      if (pick == 2) s += "\"k" + std::to_string(rng() % 3) + "\": ";
      s += value(depth + 1);
    }
    return s + (pick == 1 ? "]" : "}");
  };
  const std::string alphabet = "{}[]\":,-0.e \\u9\x01\xC3\xFF";
  for (int i = 0; i < 1500; ++i) {
    std::string s = value(0);
    if (i % 2) {
      const int edits = 1 + static_cast<int>(rng() % 3);
      for (int e = 0; e < edits && !s.empty(); ++e) {
        const std::size_t at = rng() % s.size();
        switch (rng() % 3) {
          case 0: s[at] = alphabet[rng() % alphabet.size()]; break;
          case 1: s.erase(at, 1); break;
          default: s.insert(at, 1, alphabet[rng() % alphabet.size()]); break;
        }
      }
    }
    expect_same(s);
  }
}

// The shipped files through both lexers: scenes, the knowledge base, a weights file's features
// (parse_json_with and its pair-count reader).
TEST(JsonLexer, ShippedFilesGiveTheSameTreesAndFeatures) {
  if (!io::has_fast_json()) GTEST_SKIP() << "built without simdjson (CSG_WITH_SIMDJSON=OFF): one lexer";
  const auto src = test::source_dir();
  std::size_t files = 0;
  for (const char* dir : {"data/scenes", "data/knowledge"}) {
    if (!std::filesystem::exists(src / dir)) continue;
    for (const auto& f : std::filesystem::directory_iterator(src / dir)) {
      if (f.path().extension() != ".json") continue;
      expect_same(test::read_text(f.path()));
      ++files;
    }
  }
  const auto weights = src / "data/models/csg-tl.csgm";
  if (files == 0 || !std::filesystem::exists(weights)) GTEST_SKIP() << "no shipped data";
  const model::LoadedModel m = model::load_model(weights.string(), model::Verify::integrity);
  auto features = [&](io::JsonLexer lexer) {
    const io::JsonLexer before = io::set_json_lexer(lexer);
    io::json doc;
    const std::string out =
        model::FeatureOptions::parse(m.features_json, "weights", {}, &doc).to_json().dump() + "\n" + typed(doc);
    io::set_json_lexer(before);
    return out;
  };
  const std::string reference = features(io::JsonLexer::nlohmann);
  EXPECT_GT(reference.size(), 100'000u);  // the pair-count tables are in it
  EXPECT_EQ(features(io::JsonLexer::automatic), reference);
}
