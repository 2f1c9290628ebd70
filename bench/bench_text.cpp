// Load time of the shipped word-vector file and sentence-encoding throughput (issue 3).
// Run: build/bench/csg_bench_text [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <vector>

#include "csg/text/encoder.hpp"
#include "csg/text/tokenize.hpp"
#include "csg/text/vectors.hpp"


namespace {

std::string shipped() {
  // The benchmark runs from anywhere: find the source tree from this file's location.
  const std::filesystem::path here = std::filesystem::path(__FILE__).parent_path().parent_path();
  return (here / "data/vectors/glove-wink-100d-q8.csgv").string();
}

const std::vector<std::string> kSentences = {
    "Kitchens on countertops, shelves and in cabinets; also on desks and coffee tables.",
    "A handled cup for drinking hot drinks such as coffee or tea.",
    "A mug sits under the coffee machine's spout or beside it on the counter.",
    "PaperTowelRoll",
    "In bathrooms next to the toilet, on the wall-mounted ToiletPaperHanger.",
    "A low table in front of the sofa in the living room, often under the TV.",
    "the cup I left in the living room",
    "Used to heat and cook food quickly with microwaves.",
};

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
