// libcsg side of bench/pytorch_compare.py: writes a model + inputs, and times forward passes.
//   csg_bench_compare gen DIR N...
//       DIR/model.csgmodel (random weights, bench widths F = 300, D_text = 200, G = 4) and
//       DIR/input_<N>.json (GraphInput JSON, graphs with the real in-degree distribution)
//   csg_bench_compare time MODEL INPUT [--threads T] [--batch B] [--min-time S] [--targets K]
//       prints one JSON object: sizes, per-query latency (median / min over repetitions, one
//       thread), with T > 1 the wall time per query of a batch of B queries spread over T threads
//       (one Workspace each), the amortised time per target of K targets against one prepared
//       scene, and the probabilities of one forward(). One-thread figures are given both as
//       wall-clock and as thread CPU time (median_cpu_us; per_target_us and gflops use it).
//   csg_bench_compare mem N [VECTORS.csgv]
//       one forward() of a bench-width model on an N-node query (optionally after loading a
//       word-vector file), then prints the weights' size and the process's peak RSS (getrusage)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <sys/resource.h>
#include <time.h>

#include "csg/error.hpp"
#include "csg/io/json.hpp"
#include "csg/model/model.hpp"
#include "csg/model/weights_file.hpp"
#include "csg/text/vectors.hpp"
#include "synthetic_graph.hpp"

using namespace csg::model;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Repeats `f` until `min_time` seconds and at least 5 runs; returns the run times (s), sorted:
/// wall-clock, or this thread's CPU time with `cpu` (robust when other processes share the cores).
template <typename F>
std::vector<double> repeat(F&& f, double min_time, bool cpu = false) {
  for (int i = 0; i < 3; ++i) f();  // warm-up: workspace growth, caches, clock ramp
  std::vector<double> t;
  const auto start = Clock::now();
  while (t.size() < 5 || seconds_since(start) < min_time) {
    const auto t0 = Clock::now();
    const double c0 = thread_cpu_seconds();
    f();
    t.push_back(cpu ? thread_cpu_seconds() - c0 : seconds_since(t0));
    if (t.size() >= 100000) break;
  }
  std::sort(t.begin(), t.end());
  return t;
}

int gen(const std::string& dir, const std::vector<int>& sizes) {
  std::filesystem::create_directories(dir);
  const ModelConfig c = csg::bench::bench_config();
  Model m(c);
  m.init_random(2026);
  save_model(dir + "/model.csgmodel", m, {{"driver", "bench-compare"}}, {});
  for (int N : sizes) {
    const GraphInput in =
        csg::bench::synthetic_query(c, N, csg::bench::kRealProfile, 1000 + static_cast<std::uint64_t>(N));
    std::ofstream(dir + "/input_" + std::to_string(N) + ".json") << graph_input_to_json(in).dump();
  }
  std::printf("%s: model (%zu parameters) and %zu inputs\n", dir.c_str(), m.num_parameters(), sizes.size());
  return 0;
}

int time_it(const std::string& model_path, const std::string& input_path, int threads, int batch, double min_time,
    int targets) {
  const LoadedModel lm = load_model(model_path);
  const Model& m = lm.model;
  const GraphInput in = graph_input_from_json(csg::io::read_json_file(input_path), input_path, "");
  Workspace<float> ws;
  const auto p = m.forward(in, ws);
  const std::vector<float> prob(p.begin(), p.end());
  const std::vector<double> one = repeat([&] { m.forward(in, ws); }, min_time);
  const std::vector<double> one_cpu = repeat([&] { m.forward(in, ws); }, min_time, true);

  nlohmann::ordered_json out;
  out["N"] = in.num_nodes();
  out["E"] = in.num_edges();
  out["U"] = in.edge_table.rows();
  out["parameters"] = m.num_parameters();
  out["median_us"] = one[one.size() / 2] * 1e6;
  out["min_us"] = one.front() * 1e6;
  out["reps"] = one.size();
  out["median_cpu_us"] = one_cpu[one_cpu.size() / 2] * 1e6;
  const auto fl =
      csg::bench::flops(m.config(), in.num_nodes(), in.num_edges(), static_cast<double>(in.edge_table.rows()));
  out["flop"] = fl.total();
  out["gflops"] = fl.total() / one_cpu[one_cpu.size() / 2] / 1e9;

  if (threads > 1) {
    // A batch of independent queries (a batch evaluation, or several robots' queries): each
    // thread takes every threads-th query with its own workspace.
    std::vector<Workspace<float>> wss(static_cast<std::size_t>(threads));
    auto run_batch = [&] {
      std::vector<std::jthread> pool;
      for (int t = 0; t < threads; ++t)
        pool.emplace_back([&, t] {
          for (int q = t; q < batch; q += threads) m.forward(in, wss[static_cast<std::size_t>(t)]);
        });
    };
    const std::vector<double> tb = repeat(run_batch, min_time);
    out["threads"] = threads;
    out["batch"] = batch;
    out["batch_per_query_us"] = tb[tb.size() / 2] * 1e6 / batch;
    // the same batch on one thread, for the scaling factor
    const std::vector<double> t1 = repeat(
        [&] {
          for (int q = 0; q < batch; ++q) m.forward(in, ws);
        },
        min_time);
    out["batch_1thread_per_query_us"] = t1[t1.size() / 2] * 1e6 / batch;
  }
  if (targets > 0 && m.config().flow == TargetFlow::into_target) {
    SceneCache<float> cache;
    const std::vector<double> tt = repeat(
        [&] {
          m.prepare_scene(in, cache);
          for (int k = 0; k < targets; ++k) m.forward_target(cache, target_input(in), ws);
        },
        min_time, true);
    out["targets"] = targets;
    out["per_target_us"] = tt[tt.size() / 2] * 1e6 / targets;
  }
  out["prob"] = prob;
  std::printf("%s\n", out.dump().c_str());
  return 0;
}

long peak_rss_kb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss;  // KiB on Linux
}

int mem(int N, const std::string& vectors) {
  nlohmann::ordered_json out;
  out["rss_start_MB"] = static_cast<double>(peak_rss_kb()) / 1024.0;
  std::size_t words = 0;
  csg::text::VectorTable table;
  if (!vectors.empty()) {
    table = csg::text::VectorTable::load(vectors);
    words = table.size();
  }
  const ModelConfig c = csg::bench::bench_config();
  Model m(c);
  m.init_random(2026);
  const GraphInput in = csg::bench::synthetic_query(c, N, csg::bench::kRealProfile, 7);
  Workspace<float> ws;
  const auto p = m.forward(in, ws);
  out["N"] = N;
  out["E"] = in.num_edges();
  out["parameters"] = m.num_parameters();
  out["weights_MB"] = static_cast<double>(m.num_parameters()) * 4.0 / 1e6;
  out["vector_words"] = words;
  out["p0"] = p.empty() ? 0.0f : p[0];
  out["peak_rss_MB"] = static_cast<double>(peak_rss_kb()) / 1024.0;
  std::printf("%s\n", out.dump().c_str());
  return 0;
}

int usage(const char* argv0) {
  std::fprintf(stderr,
      "usage: %s gen DIR N...\n"
      "       %s time MODEL INPUT [--threads T] [--batch B] [--min-time S] [--targets K]\n"
      "       %s mem N [VECTORS.csgv]\n",
      argv0, argv0, argv0);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::vector<std::string> a;
    for (int i = 1; i < argc; ++i)  // CI runs every csg_bench_* with Google Benchmark flags
      if (!std::string(argv[i]).starts_with("--benchmark")) a.emplace_back(argv[i]);
    if (a.empty() && argc > 1) return mem(10, {});  // a smoke run
    if (a.size() >= 3 && a[0] == "gen") {
      std::vector<int> sizes;
      for (std::size_t i = 2; i < a.size(); ++i) {
        const int n = std::atoi(a[i].c_str());
        if (n < 1 || n > 1'000'000) return usage(argv[0]);
        sizes.push_back(n);
      }
      return gen(a[1], sizes);
    }
    if (a.size() >= 3 && a[0] == "time") {
      int threads = 1, batch = 32, targets = 0;
      double min_time = 0.5;
      for (std::size_t i = 3; i < a.size(); i += 2) {
        if (i + 1 >= a.size()) return usage(argv[0]);
        const std::string& k = a[i];
        const std::string& v = a[i + 1];
        if (k == "--threads")
          threads = std::clamp(std::atoi(v.c_str()), 1, 256);
        else if (k == "--batch")
          batch = std::clamp(std::atoi(v.c_str()), 1, 1'000'000);
        else if (k == "--min-time")
          min_time = std::clamp(std::atof(v.c_str()), 0.0, 600.0);
        else if (k == "--targets")
          targets = std::clamp(std::atoi(v.c_str()), 0, 100'000);
        else
          return usage(argv[0]);
      }
      return time_it(a[1], a[2], threads, batch, min_time, targets);
    }
    if ((a.size() == 2 || a.size() == 3) && a[0] == "mem") {
      const int n = std::atoi(a[1].c_str());
      if (n < 1 || n > 1'000'000) return usage(argv[0]);
      return mem(n, a.size() == 3 ? a[2] : std::string());
    }
    return usage(argv[0]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
