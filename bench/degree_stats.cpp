// In-degree distribution of the Eq. 1 graphs of real scenes: the numbers that
// bench/synthetic_graph.hpp reproduces for the model benchmarks.
//   csg_bench_degrees [DATA_DIR]      (default: CSG_DATA_DIR, i.e. ../shared/data)
// Prints one Markdown table (per data set: scenes, N, directed E, in-degree mean / std / max,
// in-degree histogram, distinct category pairs on edges) and exits 0; exits 77 when the data is
// absent so that CTest treats it as skipped (0 when run with --benchmark_* flags, as CI does).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "csg/edge_rule.hpp"
#include "csg/io/load.hpp"

namespace {

struct Stats {
  std::string name;
  std::size_t scenes = 0, nodes = 0, edges = 0, max_deg = 0, isolated = 0, pairs = 0, max_n = 0,
              min_n = ~std::size_t{0};
  double sum = 0, sum2 = 0, sum_edge_ratio = 0;
  std::map<std::size_t, std::size_t> hist;

  void add(const csg::SceneGraph& g) {
    const std::size_t n = g.num_nodes();
    if (n == 0) return;
    ++scenes;
    nodes += n;
    edges += g.num_edges();
    max_n = std::max(max_n, n);
    min_n = std::min(min_n, n);
    std::set<std::pair<std::string, std::string>> cat_pairs;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t d = g.in_edges(i).size();
      sum += static_cast<double>(d);
      sum2 += static_cast<double>(d * d);
      max_deg = std::max(max_deg, d);
      isolated += d == 0;
      ++hist[std::min<std::size_t>(d, 12)];
      for (const auto& e : g.in_edges(i))
        cat_pairs.emplace(g.nodes()[static_cast<std::size_t>(e.src)].category, g.nodes()[i].category);
    }
    pairs += cat_pairs.size();
    sum_edge_ratio +=
        static_cast<double>(cat_pairs.size()) / static_cast<double>(std::max<std::size_t>(g.num_edges(), 1));
  }
};

void print(const Stats& s) {
  const double n = static_cast<double>(s.nodes);
  const double mean = s.sum / n, sd = std::sqrt(std::max(0.0, s.sum2 / n - mean * mean));
  std::printf("| %s | %zu | %.1f (%zu–%zu) | %.1f | %.2f | %.2f | %zu | %.1f%% | %.2f |\n", s.name.c_str(), s.scenes,
      n / static_cast<double>(s.scenes), s.min_n, s.max_n, static_cast<double>(s.edges) / static_cast<double>(s.scenes),
      mean, sd, s.max_deg, 100.0 * static_cast<double>(s.isolated) / n,
      s.sum_edge_ratio / static_cast<double>(s.scenes));
}

void print_hist(const Stats& s) {
  std::printf("%s in-degree histogram (fraction of nodes; 12 = 12 or more):", s.name.c_str());
  for (const auto& [d, c] : s.hist) std::printf(" %zu:%.3f", d, static_cast<double>(c) / static_cast<double>(s.nodes));
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
#ifdef CSG_BENCH_DATA_DIR
  std::filesystem::path data = CSG_BENCH_DATA_DIR;
#else
  std::filesystem::path data = "../shared/data";
#endif
  // CI runs every csg_bench_* with Google Benchmark flags: accept and ignore them, and then treat
  // absent data as a pass (a smoke run) rather than as "skipped".
  bool smoke = false;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]).starts_with("--benchmark"))
      smoke = true;
    else
      data = argv[i];
  }
  const std::vector<std::pair<std::string, std::filesystem::path>> sets = {
      {"iTHOR rooms", data / "ithor" / "rooms"}, {"ProcTHOR houses", data / "procthor" / "houses"}};
  for (const auto& [name, dir] : sets)
    if (!std::filesystem::is_directory(dir)) {
      std::fprintf(stderr, "SKIP: %s not found (public data absent)\n", dir.string().c_str());
      return smoke ? 0 : 77;
    }
  try {
    std::printf("Eq. 1 graphs (d_thre = 1 m, centre-3d, nearest fallback), directed edges; in-degree = out-degree\n\n");
    std::printf(
        "| data | scenes | N mean (min–max) | E mean | in-degree mean | std | max | isolated | category pairs / E |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|\n");
    std::vector<Stats> all;
    for (const auto& [name, dir] : sets) {
      Stats s;
      s.name = name;
      csg::io::LoadOptions opts;
      csg::io::SceneLoader loader(opts);
      for (const std::string& in : csg::io::expand_inputs(dir.string())) {
        if (in.find("asset-database") != std::string::npos) continue;
        for (const csg::Scene& sc : loader.load(in)) s.add(csg::build_graph(sc));
      }
      print(s);
      all.push_back(std::move(s));
    }
    std::printf("\n");
    for (const Stats& s : all) print_hist(s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
