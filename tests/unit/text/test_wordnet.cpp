#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstdlib>

#include "csg/error.hpp"
#include "csg/text/wordnet.hpp"
#include "csg_test.hpp"
#include "wordnet_fixture.hpp"

using namespace csg;
using namespace csg::text;

namespace {

// Restores an environment variable when the test ends.
class EnvGuard {
 public:
  explicit EnvGuard(const char* name) : name_(name) {
    if (const char* v = std::getenv(name)) old_ = v;
  }
  ~EnvGuard() {
    if (old_)
      ::setenv(name_, old_->c_str(), 1);
    else
      ::unsetenv(name_);
  }
  EnvGuard(const EnvGuard&) = delete;
  EnvGuard& operator=(const EnvGuard&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

struct FakeWordNet {
  test::TempDir dir;
  std::map<std::string, std::uint32_t> off = test::write_fake_wordnet(dir.path(), test::fake_taxonomy());
  std::shared_ptr<const WordNet> wn = WordNet::open(dir.path().string());
};

// The real database, or nothing (the tests using it skip).
std::shared_ptr<const WordNet> real_wordnet() {
  const auto dir = locate_wordnet();
  return dir ? WordNet::open(*dir) : nullptr;
}

#define REQUIRE_REAL_WORDNET(wn) \
  if (!(wn)) GTEST_SKIP() << "WordNet 3.0 not installed (Debian package wordnet-base, or set CSG_WORDNET_DIR)"

}  // namespace

TEST(WordNetParse, IndexLine) {
  const auto e = parse_wordnet_index_line("pressure_cooker n 2 2 @ ~ 2 1 04001265 00001740  ", "index.noun", "line 3");
  EXPECT_EQ(e.lemma, "pressure_cooker");
  EXPECT_EQ(e.pos, 'n');
  EXPECT_EQ(e.pointer_symbols, (std::vector<std::string>{"@", "~"}));
  EXPECT_EQ(e.tagged_senses, 1u);
  EXPECT_EQ(e.offsets, (std::vector<std::uint32_t>{4001265, 1740}));
}

TEST(WordNetParse, IndexLineErrorsNameTheField) {
  auto field = [](const char* line) {
    return test::catch_error([&] { parse_wordnet_index_line(line, "index.noun", "line 7"); });
  };
  EXPECT_EQ(field("pot n 1 0 1 0").field(), "line 7.synset_offset");      // truncated
  EXPECT_EQ(field("pot n 1 0 1 0 123").field(), "line 7.synset_offset");  // not 8 digits
  EXPECT_EQ(field("pot x 1 0 1 0 00000001").field(), "line 7.pos");
  EXPECT_EQ(field("pot n one 0 1 0 00000001").field(), "line 7.synset_cnt");
  EXPECT_EQ(field("pot n 1 0 2 0 00000001").field(), "line 7.sense_cnt");     // disagrees with synset_cnt
  EXPECT_EQ(field("pot n 1 0 1 5 00000001").field(), "line 7.tagsense_cnt");  // more tagged than senses
  const Error e = field("pot n 1 0 1 0 123");
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_EQ(e.file(), "index.noun");
}

TEST(WordNetParse, DataLine) {
  const Synset s = parse_wordnet_data_line(
      "04001265 06 n 02 pressure_cooker 0 Pressure_Pot 1 002 @ 02758960 n 0000 + 00336922 v 0102 | a kettle; \"she "
      "used a "
      "pressure cooker\"  ",
      "data.noun");
  EXPECT_EQ(s.offset, 4001265u);
  EXPECT_EQ(s.lex_filenum, 6);
  EXPECT_EQ(s.type, 'n');
  EXPECT_EQ(s.words, (std::vector<std::string>{"pressure_cooker", "Pressure_Pot"}));
  ASSERT_EQ(s.pointers.size(), 2u);
  EXPECT_EQ(s.pointers[0].symbol, "@");
  EXPECT_EQ(s.pointers[0].offset, 2758960u);
  EXPECT_EQ(s.pointers[1].pos, 'v');
  EXPECT_EQ(s.pointers[1].source, 1);
  EXPECT_EQ(s.pointers[1].target, 2);
  EXPECT_EQ(s.gloss, "a kettle; \"she used a pressure cooker\"");
  EXPECT_EQ(s.definition(), "a kettle");
  EXPECT_EQ(s.hypernyms(), (std::vector<std::uint32_t>{2758960}));  // "+" is no hypernym
}

TEST(WordNetParse, DataLineErrors) {
  auto err = [](const char* line) { return test::catch_error([&] { parse_wordnet_data_line(line, "data.noun"); }); };
  EXPECT_EQ(err("04001265 06 n 00 | empty").field(), "synset 04001265.w_cnt");
  EXPECT_EQ(err("04001265 06 n 01 pot 0 001 @ 123 n 0000 | x").field(), "synset 04001265.pointers[0]");
  EXPECT_EQ(err("04001265 06 n 01 pot 0 000 no gloss").field(), "synset 04001265.gloss");
  EXPECT_EQ(err("4001265 06 n 01 pot 0 000 | x").field(), "synset.synset_offset");
  EXPECT_EQ(err("04001265 06 n 01 pot 0 002 @ 00000001 n 0000 | truncated").field(), "synset 04001265.pointer_symbol");
  EXPECT_EQ(
      err("04001265 06 n 01 pot 0 001 @ 00000001 n 00zz | x").field(), "synset 04001265.pointers[0].source_target");
}

TEST(WordNetParse, ExceptionLine) {
  const auto [form, bases] = parse_wordnet_exception_line("axes ax axis", "noun.exc", "line 1");
  EXPECT_EQ(form, "axes");
  EXPECT_EQ(bases, (std::vector<std::string>{"ax", "axis"}));
  EXPECT_EQ(test::catch_error([] { parse_wordnet_exception_line("mice", "noun.exc", "line 2"); }).field(),
      "line 2.base form");
}

TEST(WordNetFake, IndexLookupAndSenses) {
  FakeWordNet f;
  const auto e = f.wn->index("ramekin");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->offsets, (std::vector<std::uint32_t>{f.off["ramekin_food"], f.off["ramekin_dish"]}));
  EXPECT_TRUE(f.wn->index("Pressure Cooker"));  // case and spaces folded to the index spelling
  EXPECT_FALSE(f.wn->index("glass"));
  EXPECT_FALSE(f.wn->index("  1"));  // the licence header is no entry
  EXPECT_FALSE(f.wn->index(""));
  // Every lemma of the file is found by the bisection, first and last included.
  for (const auto& s : test::fake_taxonomy())
    for (const auto& w : s.words) EXPECT_TRUE(f.wn->index(w)) << w;
  EXPECT_EQ(f.wn->senses("mouse"), (std::vector<std::uint32_t>{f.off["mouse_rodent"], f.off["mouse_device"]}));
}

TEST(WordNetFake, Morphology) {
  FakeWordNet f;
  EXPECT_EQ(f.wn->lemmas("pots"), (std::vector<std::string>{"pot"}));
  EXPECT_EQ(f.wn->lemmas("dishes"), (std::vector<std::string>{"dish"}));  // -shes
  EXPECT_EQ(f.wn->lemmas("mice"), (std::vector<std::string>{"mouse"}));   // noun.exc
  EXPECT_EQ(f.wn->lemmas("pressure cookers"), (std::vector<std::string>{"pressure_cooker"}));
  EXPECT_EQ(f.wn->lemmas("Pressure-Cooker"), (std::vector<std::string>{"pressure_cooker"}));
  EXPECT_EQ(f.wn->lemmas("computer_mouse"), (std::vector<std::string>{"computer_mouse"}));
  EXPECT_EQ(f.wn->lemmas("ramequins"), (std::vector<std::string>{"ramequin"}));
  EXPECT_TRUE(f.wn->lemmas("glass").empty());
  EXPECT_TRUE(f.wn->lemmas("").empty());
}

TEST(WordNetFake, SynsetAtOffset) {
  FakeWordNet f;
  const Synset s = f.wn->synset(f.off["ramekin_dish"]);
  EXPECT_EQ(s.words, (std::vector<std::string>{"ramekin", "ramequin"}));
  EXPECT_EQ(s.definition(), "a small fireproof dish used for baking and serving individual portions");
  EXPECT_EQ(f.wn->synset(f.off["pot"]).definition(), "a deep round vessel for cooking");
  const Error e = test::catch_error([&] { f.wn->synset(f.off["pot"] + 3); });
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_NE(e.problem().find("no synset line starts"), std::string::npos);
  EXPECT_EQ(test::catch_error([&] { f.wn->synset(1u << 30); }).code(), ErrorCode::parse);
}

TEST(WordNetFake, HypernymPathsFollowInstancesAndEveryParent) {
  FakeWordNet f;
  auto ids = [&](std::vector<std::string> names) {
    std::vector<std::uint32_t> v;
    for (const auto& n : names) v.push_back(f.off[n]);
    return v;
  };
  EXPECT_EQ(f.wn->hypernym_paths(f.off["pressure_cooker"]),
      (std::vector<std::vector<std::uint32_t>>{
          ids({"entity", "object", "container", "vessel", "kettle", "pressure_cooker"})}));
  EXPECT_EQ(f.wn->hypernym_paths(f.off["titanic"]),
      (std::vector<std::vector<std::uint32_t>>{ids({"entity", "object", "container", "vessel", "ship", "titanic"})}));
  EXPECT_EQ(f.wn->hypernym_paths(f.off["bowl"]),
      (std::vector<std::vector<std::uint32_t>>{ids({"entity", "object", "container", "dish", "bowl"}),
          ids({"entity", "object", "container", "vessel", "bowl"})}));
  EXPECT_EQ(f.wn->hypernym_paths(f.off["entity"]), (std::vector<std::vector<std::uint32_t>>{ids({"entity"})}));
}

TEST(WordNetFake, WuPalmerAndPathSimilarityByHand) {
  FakeWordNet f;
  auto p = [&](const char* id) { return f.wn->hypernym_paths(f.off[id]); };
  // 2 * depth(common ancestor) / (depth a + depth b), root depth 1.
  EXPECT_DOUBLE_EQ(wu_palmer(p("pressure_cooker"), p("kettle")), 2.0 * 5 / (6 + 5));
  EXPECT_DOUBLE_EQ(wu_palmer(p("pressure_cooker"), p("pot")), 2.0 * 4 / (6 + 5));
  EXPECT_DOUBLE_EQ(wu_palmer(p("bowl"), p("pot")), 2.0 * 4 / (5 + 5));  // through its vessel parent, not its dish one
  EXPECT_DOUBLE_EQ(wu_palmer(p("table"), p("pot")), 2.0 * 2 / (4 + 5));
  EXPECT_DOUBLE_EQ(wu_palmer(p("happiness"), p("table")), 2.0 * 1 / (3 + 4));
  EXPECT_DOUBLE_EQ(wu_palmer(p("pot"), p("pot")), 1.0);
  EXPECT_DOUBLE_EQ(wu_palmer(p("pot"), p("bowl")), wu_palmer(p("bowl"), p("pot")));
  EXPECT_DOUBLE_EQ(wu_palmer({}, p("pot")), 0.0);
  // 1 / (1 + links between them).
  EXPECT_DOUBLE_EQ(path_similarity(p("pressure_cooker"), p("kettle")), 1.0 / 2);
  EXPECT_DOUBLE_EQ(path_similarity(p("pressure_cooker"), p("pot")), 1.0 / 4);
  EXPECT_DOUBLE_EQ(path_similarity(p("bowl"), p("pot")), 1.0 / 3);
  EXPECT_DOUBLE_EQ(path_similarity(p("pot"), p("pot")), 1.0);
}

TEST(WordNetFake, SenseNames) {
  FakeWordNet f;
  EXPECT_EQ(f.wn->sense_name(f.off["ramekin_dish"]), "ramekin.n.02");
  EXPECT_EQ(f.wn->sense_name(f.off["mouse_device"]), "mouse.n.02");
  EXPECT_EQ(f.wn->find_sense("mouse.n.02"), f.off["mouse_device"]);
  EXPECT_EQ(f.wn->find_sense("computer_mouse.n.01"), f.off["mouse_device"]);
  EXPECT_EQ(f.wn->find_sense("titanic.n.01"), f.off["titanic"]);
  EXPECT_FALSE(f.wn->find_sense("mouse.n.03"));
  EXPECT_FALSE(f.wn->find_sense("mouse.n.0"));
  EXPECT_FALSE(f.wn->find_sense("mouse"));
}

TEST(WordNetFake, ACycleIsAnErrorNotAHang) {
  test::TempDir dir;
  auto s = test::fake_taxonomy();
  s.push_back({"loop_a", 6, {"loop_a"}, {{"@", "loop_b"}}, "one"});
  s.push_back({"loop_b", 6, {"loop_b"}, {{"@", "loop_a"}}, "two"});
  const auto off = test::write_fake_wordnet(dir.path(), s);
  const auto wn = WordNet::open(dir.path().string());
  const Error e = test::catch_error([&] { wn->hypernym_paths(off.at("loop_a")); });
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_NE(e.problem().find("cycle"), std::string::npos);
}

TEST(WordNetOpen, ErrorsNameTheFile) {
  test::TempDir dir;
  Error e = test::catch_error([&] { WordNet::open(dir.path().string()); });
  EXPECT_EQ(e.code(), ErrorCode::io);
  EXPECT_NE(e.file().find("index.noun"), std::string::npos);
  test::write_fake_wordnet(dir.path(), test::fake_taxonomy());
  test::write_text(dir / "noun.exc", "mice\n");
  e = test::catch_error([&] { WordNet::open(dir.path().string()); });
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_NE(e.file().find("noun.exc"), std::string::npos);
  test::write_text(dir / "index.noun", "pot n 1 0 1 0 00000001\n");  // no licence header
  e = test::catch_error([&] { WordNet::open(dir.path().string()); });
  EXPECT_EQ(e.code(), ErrorCode::version);
  test::write_text(dir / "index.noun", "");
  EXPECT_EQ(test::catch_error([&] { WordNet::open(dir.path().string()); }).code(), ErrorCode::parse);
  Limits small;
  small.max_file_bytes = 100;
  test::write_fake_wordnet(dir.path(), test::fake_taxonomy());
  EXPECT_EQ(test::catch_error([&] { WordNet::open(dir.path().string(), small); }).code(), ErrorCode::limit);
}

// A damaged database is blamed on its own file, and an exception list costs in proportion to a
// real one (a 50 MB line in noun.exc took 1.1 GB; a FIFO as noun.exc hung).
TEST(WordNetOpen, DamagedOrHostileFilesAreRefusedByName) {
  test::TempDir dir;
  test::write_fake_wordnet(dir.path(), test::fake_taxonomy());
  const std::string index = test::read_text(dir / "index.noun");
  // index.noun cut in its last line: refused here, not as an unknown sense of the knowledge base.
  test::write_text(dir / "index.noun", index.substr(0, index.size() - 5));
  Error e = test::catch_error([&] { WordNet::open(dir.path().string()); });
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_NE(e.file().find("index.noun"), std::string::npos) << e.what();
  EXPECT_NE(e.problem().find("truncated"), std::string::npos) << e.what();
  test::write_text(dir / "index.noun", index);
  const std::string data = test::read_text(dir / "data.noun");
  test::write_text(dir / "data.noun", data.substr(0, data.size() / 2));
  e = test::catch_error([&] { WordNet::open(dir.path().string()); });
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_NE(e.file().find("data.noun"), std::string::npos) << e.what();
  test::write_fake_wordnet(dir.path(), test::fake_taxonomy());
  // noun.exc: a line of 1 MiB, a file of 8 MiB, a form with 100 base forms, a FIFO.
  test::write_text(dir / "noun.exc", "mice mouse\n" + std::string(1 << 20, 'a') + " b\n");
  e = test::catch_error([&] { WordNet::open(dir.path().string()); });
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_EQ(e.field(), "line 2");
  std::string many = "geese";
  for (int i = 0; i < 100; ++i) many += " goose" + std::to_string(i);
  test::write_text(dir / "noun.exc", many + "\n");
  EXPECT_EQ(test::catch_error([&] { WordNet::open(dir.path().string()); }).code(), ErrorCode::parse);
  test::write_text(dir / "noun.exc", std::string(8 << 20, '\n'));
  e = test::catch_error([&] { WordNet::open(dir.path().string()); });
  EXPECT_EQ(e.code(), ErrorCode::limit);
  std::filesystem::remove(dir / "noun.exc");
  ASSERT_EQ(::mkfifo((dir / "noun.exc").c_str(), 0600), 0);
  e = test::catch_error([&] { WordNet::open(dir.path().string()); });
  EXPECT_EQ(e.code(), ErrorCode::io);
  EXPECT_NE(e.problem().find("FIFO"), std::string::npos) << e.what();
}

TEST(WordNetLocate, ExplicitEnvironmentAndSearchFolders) {
  EnvGuard guard("CSG_WORDNET_DIR");
  test::TempDir dir;
  test::write_fake_wordnet(dir / "wordnet", test::fake_taxonomy());
  const std::string db = (dir / "wordnet").string();
  ::unsetenv("CSG_WORDNET_DIR");
  EXPECT_EQ(locate_wordnet(db), db);
  EXPECT_EQ(test::catch_error([&] { locate_wordnet(dir.path().string()); }).code(), ErrorCode::io);
  // A search folder holding wordnet/ is found before the system paths.
  EXPECT_EQ(locate_wordnet({}, {dir.path().string()}), db);
  ::setenv("CSG_WORDNET_DIR", db.c_str(), 1);
  EXPECT_EQ(locate_wordnet(), db);
  ::setenv("CSG_WORDNET_DIR", "none", 1);
  EXPECT_FALSE(locate_wordnet({}, {dir.path().string()}));
  ::setenv("CSG_WORDNET_DIR", dir.path().c_str(), 1);
  EXPECT_EQ(test::catch_error([&] { locate_wordnet(); }).field(), "CSG_WORDNET_DIR");
}

TEST(WordNetReal, CollocationsPluralsAndIrregulars) {
  const auto wn = real_wordnet();
  REQUIRE_REAL_WORDNET(wn);
  EXPECT_EQ(wn->lemmas("pressure cookers"), (std::vector<std::string>{"pressure_cooker"}));
  EXPECT_EQ(wn->lemmas("mice"), (std::vector<std::string>{"mouse"}));
  EXPECT_EQ(wn->lemmas("knives"), (std::vector<std::string>{"knife"}));
  EXPECT_EQ(wn->lemmas("t shirt"), (std::vector<std::string>{"t-shirt"}));
  EXPECT_EQ(wn->lemmas("tooth brush"), (std::vector<std::string>{"toothbrush"}));
  const auto dutch = wn->senses("Dutch oven");
  ASSERT_EQ(dutch.size(), 2u);
  // Sense 2 is the cooking pot, sense 1 the oven (wn -over "dutch oven").
  const auto pot = wn->find_sense("pot.n.01");
  ASSERT_TRUE(pot);
  bool under_pot = false;
  for (const auto& path : wn->hypernym_paths(dutch[1]))
    under_pot = under_pot || std::find(path.begin(), path.end(), *pot) != path.end();
  EXPECT_TRUE(under_pot);
  EXPECT_NE(wn->synset(*wn->find_sense("mouse.n.04")).definition().find("cursor"), std::string::npos);
  EXPECT_EQ(wn->sense_name(dutch[1]), "dutch_oven.n.02");
}

TEST(WordNetReal, EveryPathStartsAtEntity) {
  const auto wn = real_wordnet();
  REQUIRE_REAL_WORDNET(wn);
  const auto entity = wn->find_sense("entity.n.01");
  ASSERT_TRUE(entity);
  for (const char* w : {"ramekin", "lamp", "Titanic", "happiness", "sofa"})
    for (std::uint32_t o : wn->senses(w))
      for (const auto& p : wn->hypernym_paths(o)) {
        ASSERT_FALSE(p.empty());
        EXPECT_EQ(p.front(), *entity) << w;
        EXPECT_EQ(p.back(), o) << w;
      }
  const auto a = wn->hypernym_paths(*wn->find_sense("dog.n.01")), b = wn->hypernym_paths(*wn->find_sense("cat.n.01"));
  EXPECT_GT(wu_palmer(a, b), 0.8);  // both carnivores
  EXPECT_LT(wu_palmer(a, wn->hypernym_paths(*wn->find_sense("sofa.n.01"))), 0.5);
}
