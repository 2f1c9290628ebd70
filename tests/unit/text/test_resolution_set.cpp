// The resolution test sets (tests/data/resolution/): household names the knowledge base does not
// have, with the category a person would file each under, written before the resolver was tuned.
// Resolved exactly as csg-localize resolves a request (resolve_target over the shipped
// knowledge, word vectors and WordNet).
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <sstream>

#include "csg/pipeline/csgtl.hpp"
#include "csg/text/target.hpp"
#include "csg_test.hpp"

using namespace csg;

namespace {

struct Item {
  std::string name, expected, kind, group;
};

std::vector<Item> read_set(const std::string& file) {
  std::vector<Item> items;
  std::istringstream in(test::read_text(test::source_dir() / "tests/data/resolution" / file));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    Item it;
    std::istringstream ls(line);
    std::getline(ls, it.name, '\t');
    std::getline(ls, it.expected, '\t');
    std::getline(ls, it.kind, '\t');
    std::getline(ls, it.group, '\t');
    items.push_back(std::move(it));
  }
  return items;
}

struct Score {
  std::size_t total = 0, correct = 0, movable_to_stationary = 0;
  std::map<std::string, std::pair<std::size_t, std::size_t>> by_group;  // correct, total
  std::vector<std::string> wrong;
  double percent() const { return total ? 100.0 * static_cast<double>(correct) / static_cast<double>(total) : 0.0; }
};

std::shared_ptr<const text::KnowledgeBundle> shipped_knowledge(const std::string& wordnet_dir) {
  const auto src = test::source_dir();
  return text::KnowledgeBundle::load((src / "data/vectors/glove-wink-100d-q8.csgv").string(),
      {(src / "data/knowledge/categories.json").string(), (src / "data/knowledge/pairs.json").string()}, {},
      wordnet_dir);
}

Score score(const std::vector<Item>& items, const text::KnowledgeBundle& kn) {
  Score s;
  for (const Item& it : items) {
    EXPECT_FALSE(kn.kb.has_category(it.name)) << it.name << " is a knowledge-base name: it does not belong in the set";
    if (it.expected != "unknown") {
      EXPECT_TRUE(kn.kb.has_category(it.expected))
          << it.name << ": expected category " << it.expected << " does not exist";
    }
    const bool movable = it.kind == "movable";
    const TargetQuery q = text::resolve_target(
        it.name, *kn.resolver, movable ? text::ResolveRole::movable : text::ResolveRole::stationary);
    const std::string got = q.known ? q.category : "unknown";
    const bool ok = got == it.expected;
    ++s.total;
    s.correct += ok ? 1 : 0;
    auto& g = s.by_group[it.group];
    g.first += ok ? 1 : 0;
    ++g.second;
    if (movable && q.known && kn.kb.get_category(q.category).effective_role() == text::CategoryRole::stationary) {
      ++s.movable_to_stationary;
      ADD_FAILURE() << "movable '" << it.name << "' resolved to the stationary-only category '" << q.category << "'";
    }
    if (!ok)
      s.wrong.push_back(it.name + " -> " + got + " (" + text::to_string(q.matched_by) +
                        (q.sense.empty() ? "" : " " + q.sense) + "), expected " + it.expected);
  }
  return s;
}

void report(const char* title, const Score& s) {
  std::printf("%s: %zu / %zu correct = %.1f %%, movable -> stationary-only: %zu\n", title, s.correct, s.total,
      s.percent(), s.movable_to_stationary);
  for (const auto& [g, ct] : s.by_group) std::printf("  %-16s %3zu / %3zu\n", g.c_str(), ct.first, ct.second);
  if (std::getenv("CSG_RESOLUTION_VERBOSE"))
    for (const auto& w : s.wrong) std::printf("  wrong: %s\n", w.c_str());
}

}  // namespace

TEST(ResolutionSet, HouseholdNames) {
  const auto wn = text::locate_wordnet();
  if (!wn)
    GTEST_SKIP() << "WordNet 3.0 not installed (Debian package wordnet-base, or set CSG_WORDNET_DIR): the set needs it";
  const auto kn = shipped_knowledge(*wn);
  const std::vector<Item> items = read_set("household-names.tsv");
  ASSERT_GE(items.size(), 150u);
  const Score s = score(items, *kn);
  report("household-names.tsv", s);
  EXPECT_EQ(s.movable_to_stationary, 0u);
  // The goal is 90 %; the resolver reaches 67.4 % (188 / 279), and that is asserted so that it
  // cannot silently get worse (README, "Targets and resolution", discusses the gap).
  EXPECT_GE(s.percent(), 67.0);
}

TEST(ResolutionSet, HeldOutNames) {
  const auto wn = text::locate_wordnet();
  if (!wn)
    GTEST_SKIP() << "WordNet 3.0 not installed (Debian package wordnet-base, or set CSG_WORDNET_DIR): the set needs it";
  const auto kn = shipped_knowledge(*wn);
  const Score s = score(read_set("household-names-heldout.tsv"), *kn);
  report("household-names-heldout.tsv", s);
  EXPECT_EQ(s.movable_to_stationary, 0u);
  EXPECT_GE(s.percent(), 84.0);  // measured 84.7 % (116 / 137) when the set was first run
}

TEST(ResolutionSet, WithoutWordNetNothingMovableBecomesFurniture) {
  const auto kn = shipped_knowledge("");
  const Score s = score(read_set("household-names.tsv"), *kn);
  report("household-names.tsv without WordNet", s);
  EXPECT_EQ(s.movable_to_stationary, 0u);
}
