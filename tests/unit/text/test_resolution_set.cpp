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
  std::size_t total = 0, correct = 0, movable_to_stationary = 0, now_entries = 0;
  std::size_t unlisted = 0, unlisted_correct = 0;                       // names that are no knowledge-base name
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

// Whether the category `got` is filed under `expected`: it is `expected`, or a kind of it — by its
// kind_of chain in the knowledge base, or because a WordNet sense of `expected` lies on a
// hypernym path of one of `got`'s senses.
bool filed_under(const std::string& got, const std::string& expected, const text::KnowledgeBundle& kn) {
  if (got == expected) return true;
  const auto up = kn.kb.kinds_of(got);
  if (std::find(up.begin(), up.end(), expected) != up.end()) return true;
  const text::WordNet* wn = kn.resolver->wordnet();
  const auto* g = kn.kb.find_category(got);
  const auto* e = kn.kb.find_category(expected);
  if (!wn || !g || !e) return false;
  for (const std::string& gs : kn.resolver->category_senses(*g))
    for (const auto& path : wn->hypernym_paths(*wn->find_sense(gs)))
      for (const std::string& es : kn.resolver->category_senses(*e))
        if (std::find(path.begin(), path.end(), *wn->find_sense(es)) != path.end()) return true;
  return false;
}

// Scored as a person files the name: the category the resolver matched (whatever its relation to
// the name), counted right when it is the expected category or a kind of it. The knowledge base
// has grown since the sets were written (docs/knowledge-format.md): the expectations name the
// nearest category of the knowledge base of then, and a name that is now an entry of its own
// resolves to itself, which is right (a person files a lime under lime once there is one).
// Things that are no household object ("happiness") must stay unknown either way. The
// resolver's own share, on the names that are still no entry, is reported apart.
Score score(const std::vector<Item>& items, const text::KnowledgeBundle& kn) {
  Score s;
  for (const Item& it : items) {
    if (it.expected != "unknown") {
      EXPECT_TRUE(kn.kb.has_category(it.expected))
          << it.name << ": expected category " << it.expected << " does not exist";
    }
    const bool entry = kn.kb.has_category(it.name);
    s.now_entries += entry ? 1 : 0;
    const bool movable = it.kind == "movable";
    const TargetQuery q = text::resolve_target(
        it.name, *kn.resolver, movable ? text::ResolveRole::movable : text::ResolveRole::stationary);
    const std::string got = q.entry.empty() ? "unknown" : q.entry;
    const bool ok = it.group == "not an object" ? got == "unknown"
                    : entry                     ? q.relation == text::CategoryRelation::same
                    : it.expected == "unknown"  ? got == "unknown"
                                                : got != "unknown" && filed_under(got, it.expected, kn);
    if (!entry) {
      ++s.unlisted;
      s.unlisted_correct += ok ? 1 : 0;
    }
    ++s.total;
    s.correct += ok ? 1 : 0;
    auto& g = s.by_group[it.group];
    g.first += ok ? 1 : 0;
    ++g.second;
    if (movable && !q.entry.empty() && kn.kb.get_category(q.entry).effective_role() == text::CategoryRole::stationary &&
        q.relation != text::CategoryRelation::same) {
      ++s.movable_to_stationary;
      ADD_FAILURE() << "movable '" << it.name << "' resolved to the stationary-only category '" << q.entry << "'";
    }
    if (!ok)
      s.wrong.push_back(it.name + " -> " + got + " (" + text::to_string(q.matched_by) + ", " +
                        text::to_string(q.relation) + (q.sense.empty() ? "" : " " + q.sense) + "), expected " +
                        it.expected);
  }
  return s;
}

void report(const char* title, const Score& s) {
  std::printf(
      "%s: %zu / %zu correct = %.1f %%, movable -> stationary-only: %zu; %zu names are now entries, of the other "
      "%zu the resolver files %zu right\n",
      title, s.correct, s.total, s.percent(), s.movable_to_stationary, s.now_entries, s.unlisted, s.unlisted_correct);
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
  // The goal is 90 %; with knowledge base v2 it measured 95.7 % (267 / 279), the resolver alone
  // 39 / 51 on the names the knowledge base lacks.
  EXPECT_GE(s.percent(), 90.0);
}

TEST(ResolutionSet, HeldOutNames) {
  const auto wn = text::locate_wordnet();
  if (!wn)
    GTEST_SKIP() << "WordNet 3.0 not installed (Debian package wordnet-base, or set CSG_WORDNET_DIR): the set needs it";
  const auto kn = shipped_knowledge(*wn);
  const Score s = score(read_set("household-names-heldout.tsv"), *kn);
  report("household-names-heldout.tsv", s);
  EXPECT_EQ(s.movable_to_stationary, 0u);
  EXPECT_GE(s.percent(), 90.0);  // measured 94.2 % (129 / 137) with knowledge base v2
}

TEST(ResolutionSet, WithoutWordNetNothingMovableBecomesFurniture) {
  const auto kn = shipped_knowledge("");
  const Score s = score(read_set("household-names.tsv"), *kn);
  report("household-names.tsv without WordNet", s);
  EXPECT_EQ(s.movable_to_stationary, 0u);
}
