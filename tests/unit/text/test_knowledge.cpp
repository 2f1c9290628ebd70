#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "csg/error.hpp"
#include "csg/io/json.hpp"
#include "csg/sha256.hpp"
#include "csg/text/knowledge.hpp"
#include "csg_test.hpp"

using csg::ErrorCode;
using csg::text::KnowledgeBase;
using csg::text::MergePolicy;

namespace {

const char* kCats = R"({
  "format": "csg-knowledge", "version": 1, "provenance": "test fixture",
  "categories": {
    "mug": {"aliases": ["coffee mug", "tea mug"],
            "location": "Kitchens on countertops and shelves.", "usage": "Drinking hot drinks."},
    "coffee machine": {"location": "On kitchen countertops.", "usage": "Brewing coffee."},
    "counter top": {"aliases": ["kitchen counter", "counter"], "location": "Kitchens.", "usage": "A work surface."}
  },
  "pairs": [
    {"a": "mug", "b": "coffee machine", "geometric": "Under the spout.", "functional": "Coffee is brewed into it."}
  ]
})";

const char* kPairs = R"({
  "format": "csg-knowledge", "version": 1,
  "pairs": [
    {"a": "kitchen counter", "b": "coffee machine", "geometric": "It stands on the counter.", "functional": "The counter holds it."}
  ]
})";

struct Failure {
  ErrorCode code{};
  std::string field;
  std::string problem;
};

Failure parse_fail(const std::string& text) {
  try {
    KnowledgeBase kb = KnowledgeBase::parse(text, "kb.json");
    kb.validate();
  } catch (const csg::Error& e) {
    EXPECT_EQ(e.file(), "kb.json");
    return {e.code(), e.field(), e.problem()};
  }
  ADD_FAILURE() << "no error for " << text;
  return {};
}

std::string doc(const std::string& categories, const std::string& pairs = "[]") {
  return R"({"format": "csg-knowledge", "version": 1, "categories": )" + categories + R"(, "pairs": )" + pairs + "}";
}

}  // namespace

TEST(KnowledgeBase, LookupByAnyName) {
  const KnowledgeBase kb = KnowledgeBase::parse(kCats, "kb.json");
  EXPECT_EQ(kb.categories().size(), 3u);
  EXPECT_EQ(kb.provenance(), "test fixture");
  EXPECT_TRUE(kb.has_category("mug"));
  EXPECT_TRUE(kb.has_category("Mug"));
  EXPECT_TRUE(kb.has_category("CoffeeMug"));
  EXPECT_TRUE(kb.has_category("tea_mug"));
  EXPECT_TRUE(kb.has_category("CounterTop"));
  EXPECT_TRUE(kb.has_category("CoffeeMachine"));
  EXPECT_FALSE(kb.has_category("sofa"));
  EXPECT_EQ(kb.find_category("kitchen_counter")->key, "counter top");
  EXPECT_EQ(kb.get_category("TEA MUG").usage, "Drinking hot drinks.");
  EXPECT_EQ(*kb.resolve("Counter"), "counter top");
  EXPECT_EQ(kb.find_category("sofa"), nullptr);
  try {
    kb.get_category("Sofa");
    FAIL();
  } catch (const csg::Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::invalid);
    EXPECT_NE(e.problem().find("unknown category"), std::string::npos);
  }
}

TEST(KnowledgeBase, PairsAreUnordered) {
  const KnowledgeBase kb = KnowledgeBase::parse(kCats, "kb.json");
  const auto* p = kb.find_pair("mug", "coffee machine");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(kb.find_pair("CoffeeMachine", "Mug"), p);
  EXPECT_EQ(kb.find_pair("coffee mug", "coffee_machine"), p);
  EXPECT_EQ(p->geometric, "Under the spout.");
  EXPECT_EQ(kb.find_pair("mug", "counter top"), nullptr);
  EXPECT_EQ(kb.find_pair("mug", "sofa"), nullptr);
}

TEST(KnowledgeBase, LoadSeveralFilesAndMerge) {
  csg::test::TempDir dir;
  csg::test::write_text(dir / "cats.json", kCats);
  csg::test::write_text(dir / "pairs.json", kPairs);
  // The pair file alone refers to unknown categories.
  try {
    KnowledgeBase::load((dir / "pairs.json").string());
    FAIL();
  } catch (const csg::Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::invalid);
    EXPECT_EQ(e.field(), "pairs[0].a");
  }
  // Loaded together, its alias endpoint resolves to the key.
  const KnowledgeBase kb = KnowledgeBase::load({(dir / "pairs.json").string(), (dir / "cats.json").string()});
  EXPECT_EQ(kb.pairs().size(), 2u);
  const auto* p = kb.find_pair("coffee machine", "counter top");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->a, "counter top");
  // A duplicate category across files is an error unless told otherwise.
  EXPECT_THROW(KnowledgeBase::load({(dir / "cats.json").string(), (dir / "cats.json").string()}), csg::Error);
  EXPECT_EQ(KnowledgeBase::load({(dir / "cats.json").string(), (dir / "cats.json").string()}, MergePolicy::override)
                .categories()
                .size(),
      3u);
}

TEST(KnowledgeBase, MergePolicies) {
  KnowledgeBase a = KnowledgeBase::parse(kCats, "a.json");
  KnowledgeBase b = KnowledgeBase::parse(
      doc(R"({"mug": {"aliases": ["beaker"], "location": "Offices.", "usage": "Pens."}})"), "b.json");
  KnowledgeBase keep = a;
  keep.merge(b, MergePolicy::keep);
  EXPECT_EQ(keep.get_category("mug").location, "Kitchens on countertops and shelves.");
  EXPECT_FALSE(keep.has_category("beaker"));
  KnowledgeBase over = a;
  over.merge(b, MergePolicy::override);
  EXPECT_EQ(over.get_category("mug").location, "Offices.");
  EXPECT_TRUE(over.has_category("beaker"));
  EXPECT_FALSE(over.has_category("coffee mug"));  // the replaced entry's aliases are gone
  try {
    KnowledgeBase c = a;
    c.merge(b);
    FAIL();
  } catch (const csg::Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::invalid);
    EXPECT_EQ(e.file(), "b.json");
    EXPECT_EQ(e.field(), "categories.mug");
  }
}

TEST(KnowledgeBase, SaveRoundTrip) {
  csg::test::TempDir dir;
  KnowledgeBase kb = KnowledgeBase::parse(kCats, "kb.json");
  kb.add_category(
      {"TVStand", {"TV_Cabinet"}, "Living rooms.", "Holds a television.", std::nullopt, std::nullopt, {}, {}, {}});
  kb.add_pair({"tv stand", "Mug", "Rarely near each other.", "Unrelated."});
  kb.save((dir / "out.json").string());
  const KnowledgeBase back = KnowledgeBase::load((dir / "out.json").string());
  ASSERT_EQ(back.categories().size(), 4u);
  EXPECT_EQ(back.categories()[3].key, "tv stand");
  EXPECT_EQ(back.categories()[3].aliases, std::vector<std::string>{"tv cabinet"});
  EXPECT_EQ(back.find_pair("mug", "tv stand")->functional, "Unrelated.");
  EXPECT_EQ(back.find_pair("mug", "tv stand")->b, "mug");
  EXPECT_EQ(back.to_json(), kb.to_json());
}

TEST(KnowledgeBase, ErrorsNameTheField) {
  Failure f = parse_fail(doc(R"({"mug": {"location": 3, "usage": "x"}})"));
  EXPECT_EQ(f.code, ErrorCode::parse);
  EXPECT_EQ(f.field, "categories.mug.location");
  EXPECT_EQ(f.problem, "expected a string, got a number");

  f = parse_fail(doc(R"({"mug": {"location": "x"}})"));
  EXPECT_EQ(f.field, "categories.mug.usage");

  f = parse_fail(doc(R"({"mug": {"location": "  ", "usage": "x"}})"));
  EXPECT_EQ(f.code, ErrorCode::invalid);
  EXPECT_EQ(f.field, "categories.mug.location");

  f = parse_fail(doc(R"({"mug": {"location": "x", "usage": "x", "usgae": "y"}})"));
  EXPECT_EQ(f.code, ErrorCode::parse);
  EXPECT_EQ(f.field, "categories.mug.usgae");

  f = parse_fail(doc(R"({"CounterTop": {"location": "x", "usage": "y"}})"));
  EXPECT_EQ(f.code, ErrorCode::invalid);
  EXPECT_EQ(f.field, "categories.CounterTop");
  EXPECT_NE(f.problem.find("\"counter top\""), std::string::npos);

  f = parse_fail(doc(R"({"mug": {"aliases": ["Tea Mug"], "location": "x", "usage": "y"}})"));
  EXPECT_EQ(f.field, "categories.mug.aliases[0]");

  f = parse_fail(doc(R"({"mug": {"aliases": "cup", "location": "x", "usage": "y"}})"));
  EXPECT_EQ(f.code, ErrorCode::parse);
  EXPECT_EQ(f.field, "categories.mug.aliases");

  f = parse_fail(doc("[]"));
  EXPECT_EQ(f.field, "categories");

  f = parse_fail(doc(R"({"mug": {"location": "x", "usage": "y"}})",
      R"([{"a": "mug", "b": "sofa", "geometric": "g", "functional": "f"}])"));
  EXPECT_EQ(f.code, ErrorCode::invalid);
  EXPECT_EQ(f.field, "pairs[0].b");

  f = parse_fail(doc(R"({"mug": {"location": "x", "usage": "y"}})", R"([{"a": "mug", "b": "mug", "geometric": "g"}])"));
  EXPECT_EQ(f.field, "pairs[0].functional");
}

TEST(KnowledgeBase, DuplicatesAreRejected) {
  // An alias that is another category's key or alias.
  Failure f = parse_fail(doc(R"({"cup": {"location": "x", "usage": "y"},
                                 "mug": {"aliases": ["cup"], "location": "x", "usage": "y"}})"));
  EXPECT_EQ(f.code, ErrorCode::invalid);
  EXPECT_EQ(f.field, "categories.mug.aliases[0]");
  f = parse_fail(doc(R"({"beaker": {"aliases": ["glass"], "location": "x", "usage": "y"},
                         "tumbler": {"aliases": ["glass"], "location": "x", "usage": "y"}})"));
  EXPECT_EQ(f.field, "categories.tumbler.aliases[0]");
  // A key that is another category's alias ("a cup" sorts before "mug", so the key comes second).
  f = parse_fail(doc(R"({"a cup": {"aliases": ["mug"], "location": "x", "usage": "y"},
                         "mug": {"location": "x", "usage": "y"}})"));
  EXPECT_EQ(f.field, "categories.mug");
  // The same key twice in one file.
  f = parse_fail(doc(R"({"mug": {"location": "x", "usage": "y"}, "mug": {"location": "x2", "usage": "y2"}})"));
  EXPECT_EQ(f.code, ErrorCode::invalid);
  EXPECT_EQ(f.field, "categories.mug");
  // The same pair in either order.
  f = parse_fail(doc(R"({"mug": {"location": "x", "usage": "y"}, "cup": {"location": "x", "usage": "y"}})",
      R"([{"a": "mug", "b": "cup", "geometric": "g", "functional": "f"},
                         {"a": "cup", "b": "mug", "geometric": "g", "functional": "f"}])"));
  EXPECT_EQ(f.field, "pairs[1]");
  // Repeating one's own name as an alias is harmless.
  const KnowledgeBase kb =
      KnowledgeBase::parse(doc(R"({"mug": {"aliases": ["mug", "cup", "cup"], "location": "x", "usage": "y"}})"), "k");
  EXPECT_EQ(kb.categories()[0].aliases, std::vector<std::string>{"cup"});
}

TEST(KnowledgeBase, FormatAndVersionChecks) {
  Failure f = parse_fail(R"({"version": 1, "categories": {}})");
  EXPECT_EQ(f.code, ErrorCode::version);
  EXPECT_EQ(f.field, "format");
  f = parse_fail(R"({"format": "csg-scene", "version": 1})");
  EXPECT_EQ(f.code, ErrorCode::version);
  f = parse_fail(R"({"format": "csg-knowledge", "version": 3, "categories": {}})");
  EXPECT_EQ(f.code, ErrorCode::version);
  EXPECT_EQ(f.field, "version");
  EXPECT_NE(f.problem.find("versions 1 to 2"), std::string::npos) << f.problem;
  f = parse_fail(R"({"format": "csg-knowledge", "version": 0, "categories": {}})");
  EXPECT_EQ(f.code, ErrorCode::version);
  // Version 1 has no lists: a "rooms" there is a typo of a field the version lacks.
  f = parse_fail(
      R"({"format": "csg-knowledge", "version": 1, "categories": {"mug": {"location": "a b", "usage": "c d", "rooms": ["kitchen"]}}})");
  EXPECT_EQ(f.code, ErrorCode::parse);
  EXPECT_EQ(f.field, "categories.mug.rooms");
  f = parse_fail(R"({"format": "csg-knowledge", "version": 1, "categories": {}, "extra": 1})");
  EXPECT_EQ(f.code, ErrorCode::parse);
  EXPECT_EQ(f.field, "extra");
  f = parse_fail(R"({"format": "csg-knowledge", "version": 1, "categories": {)");
  EXPECT_EQ(f.code, ErrorCode::parse);
  f = parse_fail("[1, 2]");
  EXPECT_EQ(f.code, ErrorCode::parse);
  EXPECT_THROW(KnowledgeBase::load("/nonexistent/kb.json"), csg::Error);
}

// Version 2: rooms, receptacles and kind_of, read, checked, written back and followed.
TEST(KnowledgeBase, VersionTwoListsAndKinds) {
  const std::string doc = R"({"format": "csg-knowledge", "version": 2, "categories": {
    "pot": {"location": "kitchens", "usage": "cooking", "rooms": ["kitchen", "pantry_room"], "receptacles": ["stove", "cabinet"]},
    "saucepan": {"location": "kitchens", "usage": "sauces", "kind_of": "pot"},
    "milk pan": {"location": "kitchens", "usage": "milk", "kind_of": "saucepan"},
    "stove": {"location": "kitchens", "usage": "heat", "role": "stationary"},
    "cabinet": {"location": "rooms", "usage": "storage", "aliases": ["cupboard"], "role": "stationary"}}})";
  KnowledgeBase kb = KnowledgeBase::parse(doc, "kb.json");
  kb.validate();
  const csg::text::CategoryKnowledge& pot = kb.get_category("pot");
  EXPECT_EQ(pot.rooms, (std::vector<std::string>{"kitchen", "pantry_room"}));
  EXPECT_EQ(pot.receptacles, (std::vector<std::string>{"stove", "cabinet"}));
  EXPECT_EQ(kb.kinds_of("milk pan"), (std::vector<std::string>{"saucepan", "pot"}));
  EXPECT_TRUE(kb.kinds_of("pot").empty());
  EXPECT_TRUE(kb.kinds_of("no such thing").empty());
  // Written back as version 2, read again: the same lists.
  const KnowledgeBase again = KnowledgeBase::parse(kb.to_json(), "again.json");
  EXPECT_NE(kb.to_json().find("\"version\": 2"), std::string::npos);
  EXPECT_EQ(again.get_category("pot").receptacles, pot.receptacles);
  EXPECT_EQ(again.get_category("milk pan").kind_of, "saucepan");

  auto fails = [](const std::string& cats) {
    return csg::test::catch_error([&] {
      KnowledgeBase k =
          KnowledgeBase::parse(R"({"format": "csg-knowledge", "version": 2, "categories": )" + cats + "}", "kb.json");
      k.validate();
    });
  };
  csg::Error e = fails(R"({"pot": {"location": "a", "usage": "b", "rooms": ["attic kitchen"]}})");
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_EQ(e.field(), "categories.pot.rooms[0]");
  EXPECT_NE(std::string(e.what()).find("not a room kind"), std::string::npos);
  e = fails(R"({"pot": {"location": "a", "usage": "b", "rooms": ["kitchen", "kitchen"]}})");
  EXPECT_EQ(e.field(), "categories.pot.rooms[1]");
  e = fails(R"({"pot": {"location": "a", "usage": "b", "receptacles": ["stove"]}})");
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_EQ(e.field(), "categories.pot.receptacles[0]");
  e = fails(R"({"pot": {"location": "a", "usage": "b", "receptacles": ["Stove"]}})");
  EXPECT_NE(std::string(e.what()).find("write \"stove\""), std::string::npos);
  e = fails(R"({"pot": {"location": "a", "usage": "b", "kind_of": "vessel"}})");
  EXPECT_EQ(e.field(), "categories.pot.kind_of");
  e = fails(
      R"({"a": {"location": "a", "usage": "b", "kind_of": "b"}, "b": {"location": "a", "usage": "b", "kind_of": "a"}})");
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_NE(std::string(e.what()).find("comes back"), std::string::npos);
}

TEST(KnowledgeBase, ShippedKnowledgeLoads) {
  const auto dir = csg::test::source_dir() / "data/knowledge";
  if (!std::filesystem::exists(dir / "categories.json")) GTEST_SKIP() << "no data/knowledge/categories.json";
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".json") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  const KnowledgeBase kb = KnowledgeBase::load(files);
  EXPECT_GT(kb.categories().size(), 100u);
  EXPECT_TRUE(kb.has_category("CounterTop"));
  EXPECT_TRUE(kb.has_category("TVStand"));
}

TEST(KnowledgeBase, ImportersRuleFromTheRoles) {
  const std::string text =
      doc(R"({"mug": {"aliases": ["coffee mug"], "location": "Kitchens.", "usage": "Drinking.", "role": "movable"},
    "gizmo": {"location": "Workshops.", "usage": "Tinkering.", "role": "stationary"},
    "vase": {"location": "Tables.", "usage": "Flowers."}})");
  const KnowledgeBase kb = KnowledgeBase::parse(text, "kb.json");
  EXPECT_EQ(kb.get_category("mug").role, csg::text::CategoryRole::movable);
  EXPECT_EQ(kb.get_category("gizmo").role, csg::text::CategoryRole::stationary);
  EXPECT_FALSE(kb.get_category("vase").role.has_value());
  // Written back only where set.
  const KnowledgeBase back = KnowledgeBase::parse(kb.to_json(), "back.json");
  EXPECT_EQ(back.get_category("mug").role, csg::text::CategoryRole::movable);
  EXPECT_FALSE(back.get_category("vase").role.has_value());
  EXPECT_EQ(back.to_json(), kb.to_json());

  // The importers' rule: the entry's role through any name, else the built-in list.
  const csg::io::CategoryRole rule = csg::text::category_role(std::make_shared<const KnowledgeBase>(kb));
  EXPECT_EQ(rule("CoffeeMug"), csg::Role::movable);
  EXPECT_EQ(rule("Gizmo"), csg::Role::stationary);
  EXPECT_EQ(rule("vase"), csg::Role::movable);    // no role here: the built-in list knows vases
  EXPECT_EQ(rule("dining table"), std::nullopt);  // known to neither as movable
}

TEST(KnowledgeBase, ShippedRolesDecideRoboThorStaticTypes) {
  const auto path = csg::test::source_dir() / "data/knowledge/categories.json";
  const csg::io::CategoryRole rule =
      csg::text::category_role(std::make_shared<const KnowledgeBase>(KnowledgeBase::load(path.string())));
  for (const char* t : {"Mug", "Pen", "Fork", "Book", "Pencil", "CellPhone", "ButterKnife", "SaltShaker", "Candle"})
    EXPECT_EQ(rule(t), csg::Role::movable) << t;
  for (const char* t : {"Television", "Sink", "Faucet", "Chair", "CounterTop", "DiningTable"})
    EXPECT_EQ(rule(t), csg::Role::stationary) << t;
  // Either role ("both" in the file): the importer keeps its own rule, which does not make them movable.
  for (const char* t : {"Painting", "HousePlant"}) EXPECT_NE(rule(t), csg::Role::movable) << t;
}

TEST(KnowledgeBase, RoleAndWordNetFields) {
  const KnowledgeBase kb = KnowledgeBase::parse(doc(R"({
    "mug": {"role": "movable", "wordnet": ["mug.n.04", "coffee_mug.n.01"], "location": "Kitchens.", "usage": "Drinking."},
    "sink": {"role": "stationary", "wordnet": [], "location": "Kitchens.", "usage": "Washing."},
    "box": {"location": "Closets.", "usage": "Storing."}})"),
      "kb.json");
  using csg::text::CategoryRole;
  const auto& mug = kb.get_category("mug");
  EXPECT_EQ(mug.role, CategoryRole::movable);
  EXPECT_EQ(mug.wordnet, (std::vector<std::string>{"mug.n.04", "coffee_mug.n.01"}));
  EXPECT_EQ(kb.get_category("sink").effective_role(), CategoryRole::stationary);
  ASSERT_TRUE(kb.get_category("sink").wordnet);
  EXPECT_TRUE(kb.get_category("sink").wordnet->empty());  // "none" is not "absent"
  // A file written before the fields existed still loads; its categories may be either.
  EXPECT_FALSE(kb.get_category("box").role);
  EXPECT_FALSE(kb.get_category("box").wordnet);
  EXPECT_EQ(kb.get_category("box").effective_role(), CategoryRole::both);
  // Saving keeps what was there and adds nothing that was not.
  const KnowledgeBase again = KnowledgeBase::parse(kb.to_json(), "again.json");
  EXPECT_EQ(again.get_category("mug").wordnet, mug.wordnet);
  EXPECT_EQ(again.get_category("sink").role, CategoryRole::stationary);
  EXPECT_FALSE(again.get_category("box").role);
  const auto saved = nlohmann::json::parse(kb.to_json());
  EXPECT_FALSE(saved["categories"]["box"].contains("role"));
  EXPECT_FALSE(saved["categories"]["box"].contains("wordnet"));
  EXPECT_EQ(saved["categories"]["mug"]["role"], "movable");
  for (const char* r : {"both", "movable", "stationary"}) {
    CategoryRole x{};
    ASSERT_TRUE(csg::text::parse_category_role(r, x));
    EXPECT_STREQ(csg::text::to_string(x), r);
  }
}

TEST(KnowledgeBase, BadRoleOrSenseNamesTheField) {
  Failure f = parse_fail(doc(R"({"mug": {"role": "portable", "location": "K.", "usage": "D."}})"));
  EXPECT_EQ(f.code, ErrorCode::invalid);
  EXPECT_EQ(f.field, "categories.mug.role");
  EXPECT_NE(f.problem.find("movable, stationary, both"), std::string::npos);
  f = parse_fail(doc(R"({"mug": {"role": 1, "location": "K.", "usage": "D."}})"));
  EXPECT_EQ(f.code, ErrorCode::parse);
  f = parse_fail(doc(R"({"mug": {"wordnet": ["mug"], "location": "K.", "usage": "D."}})"));
  EXPECT_EQ(f.code, ErrorCode::invalid);
  EXPECT_EQ(f.field, "categories.mug.wordnet[0]");
  f = parse_fail(doc(R"({"mug": {"wordnet": ["Mug.n.04"], "location": "K.", "usage": "D."}})"));
  EXPECT_EQ(f.field, "categories.mug.wordnet[0]");
  f = parse_fail(doc(R"({"mug": {"wordnet": "mug.n.04", "location": "K.", "usage": "D."}})"));
  EXPECT_EQ(f.code, ErrorCode::parse);
  f = parse_fail(doc(R"({"mug": {"rol": "movable", "location": "K.", "usage": "D."}})"));
  EXPECT_EQ(f.field, "categories.mug.rol");
}

TEST(KnowledgeBase, ShippedCategoriesHaveRolesAndTheTrainedTextsAreUnchanged) {
  const auto src = csg::test::source_dir();
  const auto cats = src / "data/knowledge/categories.json";
  if (!std::filesystem::exists(cats)) GTEST_SKIP() << "no data/knowledge/categories.json";
  const KnowledgeBase kb = KnowledgeBase::load(cats.string());
  for (const auto& c : kb.categories()) EXPECT_TRUE(c.role) << c.key << " has no role";
  // The shipped weights were trained on these texts (tests/data/knowledge/trained-texts.sha256,
  // made from the file at the commit the weights were trained with): a new entry or alias must
  // leave them as they were.
  std::istringstream in(csg::test::read_text(src / "tests/data/knowledge/trained-texts.sha256"));
  std::string line;
  std::size_t checked = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto tab = line.find('\t');
    ASSERT_NE(tab, std::string::npos) << line;
    const std::string key = line.substr(0, tab);
    const auto* c = kb.find_category(key);
    ASSERT_NE(c, nullptr) << key << " was removed";
    EXPECT_EQ(c->key, key);
    EXPECT_EQ(csg::sha256_hex(c->location + "\n" + c->usage), line.substr(tab + 1)) << key << ": texts changed";
    ++checked;
  }
  EXPECT_EQ(checked, 330u);
}

// --- The two readers (automatic = simdjson for the usual form, else the tree reader) ---------

namespace {

using Reader = KnowledgeBase::Reader;

// What a reader makes of a document: its knowledge base written out, or its error.
std::string outcome(const std::string& text, Reader reader, const csg::Limits& limits = {}) {
  try {
    return "ok " + KnowledgeBase::parse(text, "kb.json", limits, reader).to_json();
  } catch (const csg::Error& e) {
    return "error " + std::string(e.what());
  }
}

bool fast_reads(const std::string& text, const csg::Limits& limits = {}) {
  try {
    (void)KnowledgeBase::parse(text, "kb.json", limits, Reader::fast);
    return true;
  } catch (const csg::Error&) {
    return false;
  }
}

const char* kV2 = R"({
  "format": "csg-knowledge", "version": 2, "provenance": "test fixture",
  "categories": {
    "saucepan": {"aliases": ["sauce pan"], "role": "movable", "wordnet": ["saucepan.n.01"],
                 "location": "Kitchens, on the stove or in a cabinet.", "usage": "Cooking sauces.",
                 "rooms": ["kitchen"], "receptacles": ["stove", "cabinet"], "kind_of": "pot"},
    "pot": {"role": "movable", "location": "Kitchens.", "usage": "Cooking.", "rooms": ["kitchen", "dining_room"]},
    "stove": {"aliases": ["cooker", "range"], "role": "stationary", "location": "Kitchens.", "usage": "Heating food."},
    "cabinet": {"role": "stationary", "wordnet": [], "location": "Kitchens \u00e9 bathrooms.", "usage": "Storage."}
  },
  "pairs": [
    {"a": "sauce pan", "b": "cooker", "geometric": "On a burner.", "functional": "Heated by it."},
    {"geometric": "Inside it.", "functional": "Stored in it.", "b": "cabinet", "a": "pot"}
  ]
})";

}  // namespace

TEST(KnowledgeReaders, TheShippedFilesAreReadFastAndEqualTheTreeReader) {
  if (!csg::io::has_fast_json()) GTEST_SKIP() << "built without simdjson (CSG_WITH_SIMDJSON=OFF): one reader";
  const auto src = csg::test::source_dir();
  for (const char* name : {"data/knowledge/categories.json", "data/knowledge/pairs.json"}) {
    const auto path = src / name;
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "no " << name;
    const std::string text = csg::test::read_text(path);
    EXPECT_TRUE(fast_reads(text)) << name << " is not of the fast reader's form: start-up reads it 10x slower";
    const std::string tree = outcome(text, Reader::tree);
    ASSERT_EQ(tree.rfind("ok ", 0), 0u) << tree.substr(0, 300);
    EXPECT_TRUE(outcome(text, Reader::automatic) == tree) << name;
  }
}

TEST(KnowledgeReaders, EveryVariantGivesTheTreeReadersResult) {
  const std::string base = kV2;
  auto replaced = [&](const std::string& from, const std::string& to) {
    const auto at = base.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    std::string s = base;
    return at == std::string::npos ? s : s.replace(at, from.size(), to);
  };
  struct Variant {
    std::string name, text;
    bool fast;  // whether the fast reader reads it (else it hands it to the tree reader)
  };
  const std::vector<Variant> variants = {
      {"the fixture", base, true},
      {"pairs before categories",
          R"({"format": "csg-knowledge", "version": 2, "pairs": [{"a": "cup", "b": "t", "geometric": "g", "functional": "f"}],
              "categories": {"t": {"location": "l", "usage": "u"}, "mug": {"aliases": ["cup"], "location": "l", "usage": "u"}}})",
          true},
      {"version 1 without v2 fields",
          R"({"format": "csg-knowledge", "version": 1, "categories": {"mug": {"location": "l", "usage": "u"}}})", true},
      {"no categories, no pairs", R"({"format": "csg-knowledge", "version": 2})", true},
      {"version 1 with rooms", replaced(R"("version": 2)", R"("version": 1)"), false},
      {"version 2.0", replaced(R"("version": 2)", R"("version": 2.0)"), false},
      {"version 3", replaced(R"("version": 2)", R"("version": 3)"), false},
      {"version as text", replaced(R"("version": 2)", R"("version": "2")"), false},
      {"another format", replaced(R"("csg-knowledge")", R"("csg-scene")"), false},
      {"no format", replaced(R"("format": "csg-knowledge",)", ""), false},
      {"format twice", replaced(R"("format": "csg-knowledge",)", R"("format": "csg-knowledge", "format": "x",)"),
          false},
      {"unknown top-level field", replaced(R"("provenance")", R"("extra": 1, "provenance")"), false},
      {"provenance null", replaced(R"("test fixture")", "null"), false},
      {"role null", replaced(R"("role": "stationary", "wordnet")", R"("role": null, "wordnet")"), false},
      {"unknown role", replaced(R"("role": "stationary", "wordnet")", R"("role": "fixed", "wordnet")"), false},
      {"unknown category field", replaced(R"("usage": "Cooking.")", R"("usage": "Cooking.", "colour": "red")"), false},
      {"a field twice", replaced(R"("usage": "Cooking.")", R"("usage": "Cooking.", "usage": "Boiling.")"), false},
      {"a category twice", replaced(R"("pot": {)", R"("stove": {"location": "x", "usage": "y"}, "pot": {)"), false},
      {"no usage", replaced(R"(, "usage": "Cooking.")", ""), false},
      {"blank location", replaced(R"("Kitchens.", "usage": "Cooking.")", R"(" \t", "usage": "Cooking.")"), false},
      {"location a number", replaced(R"("Kitchens.", "usage": "Cooking.")", R"(7, "usage": "Cooking.")"), false},
      {"key not normalised", replaced(R"("pot": {)", R"("Pot": {)"), false},
      {"alias not normalised", replaced(R"("cooker")", R"("Cooker")"), false},
      {"alias of another category", replaced(R"("cooker")", R"("pot")"), false},
      {"alias repeated", replaced(R"(["cooker", "range"])", R"(["cooker", "range", "cooker", "stove"])"), true},
      {"bad sense", replaced(R"("saucepan.n.01")", R"("saucepan")"), false},
      {"unknown room", replaced(R"(["kitchen", "dining_room"])", R"(["kitchen", "attic_space"])"), false},
      {"room twice", replaced(R"(["kitchen", "dining_room"])", R"(["kitchen", "kitchen"])"), false},
      {"receptacle twice", replaced(R"(["stove", "cabinet"])", R"(["stove", "stove"])"), false},
      {"receptacle not normalised", replaced(R"(["stove", "cabinet"])", R"(["Stove"])"), false},
      {"kind_of not normalised", replaced(R"("kind_of": "pot")", R"("kind_of": "Pot")"), false},
      {"pair with an unknown field", replaced(R"("a": "pot")", R"("a": "pot", "c": "x")"), false},
      {"pair without functional", replaced(R"("functional": "Stored in it.", )", ""), false},
      {"pair twice (reversed)", replaced(R"("b": "cabinet", "a": "pot")", R"("b": "cooker", "a": "sauce pan")"), false},
      {"pair endpoint empty", replaced(R"("a": "pot")", R"("a": "")"), false},
      {"pair endpoint not normalised", replaced(R"("a": "pot")", R"("a": "Pot")"), false},
      {"pairs not an array", replaced(R"("pairs": [)", R"("pairs": {"x": [)") + "}", false},
      {"categories an array", R"({"format": "csg-knowledge", "version": 2, "categories": []})", false},
      {"a byte-order mark", "\xEF\xBB\xBF" + base, false},
      {"trailing text", base + " x", false},
      {"two documents", base + base, false},
      {"escaped control character", replaced("Storage.", R"(Stor\u0001age.)"), true},
      {"raw control character",
          replaced("Storage.",
              "Stor\x01"
              "age."),
          false},
      {"lone surrogate escape", replaced("Storage.", R"(Stor\ud800age.)"), false},
      {"overlong UTF-8",
          replaced("Storage.",
              "Stor\xC0\xAF"
              "age."),
          false},
      {"UTF-8 surrogate",
          replaced("Storage.",
              "Stor\xED\xA0\x80"
              "age."),
          false},
      {"UTF-8 above U+10FFFF",
          replaced("Storage.",
              "Stor\xF4\x90\x80\x80"
              "age."),
          false},
      {"truncated", base.substr(0, base.size() / 2), false},
  };
  for (const Variant& v : variants) {
    const std::string tree = outcome(v.text, Reader::tree);
    EXPECT_EQ(outcome(v.text, Reader::automatic), tree) << v.name;
    if (csg::io::has_fast_json()) {
      EXPECT_EQ(fast_reads(v.text), v.fast) << v.name << ": " << tree.substr(0, 200);
    }
  }
  // Limits the tree reader applies, the fast one defers to it.
  csg::Limits tight;
  tight.max_text_bytes = 20;
  EXPECT_EQ(outcome(base, Reader::automatic, tight), outcome(base, Reader::tree, tight));
  EXPECT_FALSE(fast_reads(base, tight));
  tight = {};
  tight.max_objects = 3;
  EXPECT_EQ(outcome(base, Reader::automatic, tight), outcome(base, Reader::tree, tight));
  EXPECT_FALSE(fast_reads(base, tight));
  tight = {};
  tight.max_json_depth = 3;
  EXPECT_EQ(outcome(base, Reader::automatic, tight), outcome(base, Reader::tree, tight));
}

// Random byte edits of the fixture: whatever the fast reader accepts, the tree reader reads the
// same way, and whatever it refuses comes out as the tree reader's result.
TEST(KnowledgeReaders, RandomEditsAgreeWithTheTreeReader) {
  std::mt19937 rng(20261225);
  const std::string base = kV2;
  const std::string alphabet = "{}[]\":, \\u0aZ.\x01\xC3\xA9\xFF";
  std::size_t fast = 0, agreed = 0;
  for (int i = 0; i < 3000; ++i) {
    std::string s = base;
    const int edits = 1 + static_cast<int>(rng() % 3);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = rng() % s.size();
      switch (rng() % 3) {
        case 0: s[at] = alphabet[rng() % alphabet.size()]; break;
        case 1: s.erase(at, 1 + rng() % 4); break;
        default: s.insert(at, 1, alphabet[rng() % alphabet.size()]); break;
      }
      if (s.empty()) s = "{";
    }
    const std::string tree = outcome(s, Reader::tree);
    const std::string automatic = outcome(s, Reader::automatic);
    EXPECT_EQ(automatic, tree) << "edited fixture:\n" << s;
    agreed += automatic == tree;
    fast += fast_reads(s);
  }
  EXPECT_EQ(agreed, 3000u);
  if (csg::io::has_fast_json()) {
    EXPECT_GT(fast, 100u);  // edits inside texts keep the form: the comparison covers the fast reader
  }
}
