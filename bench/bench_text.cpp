// Load time of the shipped word-vector file, sentence-encoding throughput, and the WordNet reader
// and target resolver: opening the database, the resolver's first (index-building) lookup, and a
// lookup after that.
// Run: build/bench/csg_bench_text [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <vector>

#include "csg/io/json.hpp"
#include "csg/text/encoder.hpp"
#include "csg/text/knowledge.hpp"
#include "csg/text/resolver.hpp"
#include "csg/text/tokenize.hpp"
#include "csg/text/vectors.hpp"
#include "csg/text/wordnet.hpp"

namespace {

std::string shipped() {
  // The benchmark runs from anywhere; the source tree is named by the build (not __FILE__, which
  // a compiler cache may make relative).
  return std::string(CSG_BENCH_SOURCE_DIR) + "/data/vectors/glove-wink-100d-q8.csgv";
}

std::string shipped_categories() { return std::string(CSG_BENCH_SOURCE_DIR) + "/data/knowledge/categories.json"; }

// The shipped knowledge base (1.9 MB, the largest part of a tool's start-up) by each reader
// (KnowledgeBase::Reader: 0 automatic = simdjson, 1 tree), and a JSON tree of the same text by
// each lexer (io::JsonLexer: 0 automatic = simdjson's values as nlohmann's events, 1 nlohmann).
// The ratios of the pairs are the speed-ups the start-up figures of docs/performance.md rest on.
void BM_KnowledgeParse(benchmark::State& state) {
  const std::string text = csg::io::read_file(shipped_categories());
  const auto reader =
      state.range(0) == 0 ? csg::text::KnowledgeBase::Reader::automatic : csg::text::KnowledgeBase::Reader::tree;
  for (auto _ : state)
    benchmark::DoNotOptimize(csg::text::KnowledgeBase::parse(text, "categories.json", {}, reader).categories().size());
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
}
BENCHMARK(BM_KnowledgeParse)->ArgName("tree")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(1.0);

void BM_JsonTree(benchmark::State& state) {
  const std::string text = csg::io::read_file(shipped_categories());
  const csg::io::JsonLexer before =
      csg::io::set_json_lexer(state.range(0) == 0 ? csg::io::JsonLexer::automatic : csg::io::JsonLexer::nlohmann);
  for (auto _ : state) benchmark::DoNotOptimize(csg::io::parse_json(text, "categories.json").size());
  csg::io::set_json_lexer(before);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
}
BENCHMARK(BM_JsonTree)->ArgName("nlohmann")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(1.0);

const std::vector<std::string> kSentences = {
    "Kitchens on countertops, shelves and in cabinets; also on desks and coffee tables.",
    "A handled cup for drinking hot drinks such as coffee or tea.",
    "A mug sits under the coffee machine's spout or beside it on the counter.", "PaperTowelRoll",
    "In bathrooms next to the toilet, on the wall-mounted ToiletPaperHanger.",
    "A low table in front of the sofa in the living room, often under the TV.", "the cup I left in the living room",
    "Used to heat and cook food quickly with microwaves."};

void BM_LoadVectors(benchmark::State& state) {
  const std::string path = shipped();
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("data/vectors/glove-wink-100d-q8.csgv not found");
    return;
  }
  std::size_t words = 0;
  for (auto _ : state) {
    auto t = csg::text::VectorTable::load(path);
    words = t.size();
    benchmark::DoNotOptimize(t);
  }
  state.counters["words"] = static_cast<double>(words);
  state.counters["MB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
}
BENCHMARK(BM_LoadVectors)->Unit(benchmark::kMillisecond)->MinTime(2.0);

std::string shipped_kb(const char* file) { return std::string(CSG_BENCH_SOURCE_DIR) + "/data/knowledge/" + file; }

// Opening maps index.noun and data.noun and reads noun.exc: what every tool pays at start-up.
void BM_WordNetOpen(benchmark::State& state) {
  const auto dir = csg::text::locate_wordnet();
  if (!dir) {
    state.SkipWithError("WordNet not installed (wordnet-base)");
    return;
  }
  for (auto _ : state) {
    auto wn = csg::text::WordNet::open(*dir);
    benchmark::DoNotOptimize(wn);
  }
}
BENCHMARK(BM_WordNetOpen)->Unit(benchmark::kMillisecond)->MinTime(1.0);

// A lemma lookup with morphology and its senses (binary search over the mapped index).
void BM_WordNetSenses(benchmark::State& state) {
  const auto dir = csg::text::locate_wordnet();
  if (!dir) {
    state.SkipWithError("WordNet not installed (wordnet-base)");
    return;
  }
  const auto wn = csg::text::WordNet::open(*dir);
  const std::vector<std::string> words = {"pressure cookers", "mice", "ramekin", "dutch oven", "tooth brush"};
  for (auto _ : state)
    for (const auto& w : words) benchmark::DoNotOptimize(wn->senses(w));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * words.size()));
}
BENCHMARK(BM_WordNetSenses)->Unit(benchmark::kMicrosecond);

struct ResolverWorld {
  csg::text::KnowledgeBase kb =
      csg::text::KnowledgeBase::load(std::vector<std::string>{shipped_kb("categories.json"), shipped_kb("pairs.json")});
  csg::text::VectorTable vectors = csg::text::VectorTable::load(shipped());
  csg::text::SentenceEncoder enc{vectors};
  std::shared_ptr<const csg::text::WordNet> wn;
  explicit ResolverWorld(const std::string& dir) : wn(csg::text::WordNet::open(dir)) {}
};

// The first lookup that needs WordNet builds the resolver's index (every category's senses and
// hypernym paths, every name's encoding): paid once per process, only when a name is not an entry.
void BM_ResolverFirstLookup(benchmark::State& state) {
  const auto dir = csg::text::locate_wordnet();
  if (!dir || !std::filesystem::exists(shipped())) {
    state.SkipWithError("WordNet or the shipped data not found");
    return;
  }
  const ResolverWorld w(*dir);
  for (auto _ : state) {
    const csg::text::Resolver r(w.kb, &w.enc, w.wn);
    benchmark::DoNotOptimize(r.resolve("pressure cooker"));
  }
}
BENCHMARK(BM_ResolverFirstLookup)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_ResolverLookup(benchmark::State& state) {
  const auto dir = csg::text::locate_wordnet();
  if (!dir || !std::filesystem::exists(shipped())) {
    state.SkipWithError("WordNet or the shipped data not found");
    return;
  }
  const ResolverWorld w(*dir);
  const csg::text::Resolver r(w.kb, &w.enc, w.wn);
  const std::vector<std::string> names = {"mug", "pressure cooker", "bottom cabinet", "ramekin", "the red stand mixer"};
  r.resolve("warm-up");
  for (auto _ : state)
    for (const auto& n : names) benchmark::DoNotOptimize(r.resolve(n));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * names.size()));
}
BENCHMARK(BM_ResolverLookup)->Unit(benchmark::kMicrosecond);

void BM_Tokenize(benchmark::State& state) {
  std::size_t n = 0;
  for (auto _ : state) {
    for (const auto& s : kSentences) {
      auto t = csg::text::tokenize(s);
      benchmark::DoNotOptimize(t);
    }
    n += kSentences.size();
  }
  state.counters["sentences/s"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Tokenize);

void BM_EncodeSentence(benchmark::State& state) {
  const std::string path = shipped();
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("data/vectors/glove-wink-100d-q8.csgv not found");
    return;
  }
  static const auto table = csg::text::VectorTable::load(path);
  const csg::text::SentenceEncoder enc(table);
  std::size_t n = 0;
  for (auto _ : state) {
    for (const auto& s : kSentences) {
      auto v = enc.encode(s);
      benchmark::DoNotOptimize(v.data());
    }
    n += kSentences.size();
  }
  state.counters["sentences/s"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EncodeSentence);

}  // namespace

BENCHMARK_MAIN();
