#include "csg/model/trainer.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>

#include "csg/error.hpp"
#include "csg/model/training.hpp"

namespace csg::model {

namespace {

std::uint64_t splitmix64(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

std::uint64_t mix(std::uint64_t seed, std::uint64_t a, std::uint64_t b) noexcept {
  return splitmix64(splitmix64(splitmix64(seed) + a) + b);
}

double softplus(double x) noexcept { return x > 0 ? x + std::log1p(std::exp(-x)) : std::log1p(std::exp(x)); }

/// Runs fn(thread, item) for item < count on `threads` threads (the calling thread is thread 0).
/// Which thread takes which item varies; callers write per-item results only.
template <typename Fn>
void parallel_for(std::size_t count, int threads, Fn&& fn) {
  const auto t = static_cast<std::size_t>(std::max(1, threads));
  if (t == 1 || count <= 1) {
    for (std::size_t i = 0; i < count; ++i) fn(std::size_t{0}, i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&](std::size_t id) {
    try {
      for (std::size_t i = next++; i < count; i = next++) fn(id, i);
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next = count;
    }
  };
  std::vector<std::thread> pool;
  const std::size_t spawn = std::min(t, count) - 1;
  pool.reserve(spawn);
  for (std::size_t id = 1; id <= spawn; ++id) pool.emplace_back(worker, id);
  worker(0);
  for (auto& th : pool) th.join();
  if (failure) std::rethrow_exception(failure);
}

struct GraphFigures {
  double loss = 0, recall = 0, precision = 0, f1 = 0;
  bool scored = false;
};

GraphFigures graph_figures(std::span<const float> prob, std::span<const float> logits, const std::vector<float>& y,
                           double pos_weight) {
  GraphFigures g;
  const std::size_t N = y.size();
  if (N == 0) return g;
  std::size_t tp = 0, truth = 0, predicted = 0;
  for (std::size_t i = 0; i < N; ++i) {
    const double z = logits[i], yi = y[i];
    g.loss += pos_weight * yi * softplus(-z) + (1 - yi) * softplus(z);
    const bool t = y[i] >= 0.5f, p = prob[i] >= 0.5f;
    truth += t;
    predicted += p;
    tp += t && p;
  }
  g.loss /= static_cast<double>(N);
  if (truth > 0) {
    g.scored = true;
    g.recall = static_cast<double>(tp) / static_cast<double>(truth);
    g.precision = predicted > 0 ? static_cast<double>(tp) / static_cast<double>(predicted) : 0.0;
    g.f1 = g.recall + g.precision > 0 ? 2 * g.recall * g.precision / (g.recall + g.precision) : 0.0;
  }
  return g;
}

void check_examples(const Model& model, const std::vector<TrainingExample>& ex, const char* set) {
  for (std::size_t k = 0; k < ex.size(); ++k) {
    const std::string at = std::string(set) + "[" + std::to_string(k) + "]";
    const std::string who = ex[k].name.empty() ? "" : " (" + ex[k].name + ")";
    try {
      model.validate(ex[k].input);
    } catch (const Error& e) {
      throw Error(e.code(), "TrainingExample", at + ".input." + e.field(), e.problem() + who);
    }
    if (ex[k].labels.size() != static_cast<std::size_t>(ex[k].input.num_nodes()))
      throw Error(ErrorCode::invalid, "TrainingExample", at + ".labels",
                  "has " + std::to_string(ex[k].labels.size()) + " entries for " +
                      std::to_string(ex[k].input.num_nodes()) + " scene nodes" + who);
    for (std::size_t i = 0; i < ex[k].labels.size(); ++i)
      if (!(ex[k].labels[i] >= 0.0f && ex[k].labels[i] <= 1.0f))
        throw Error(ErrorCode::invalid, "TrainingExample", at + ".labels[" + std::to_string(i) + "]",
                    "must be in [0, 1]" + who);
  }
}

void check_options(const TrainOptions& o) {
  auto fail = [](const char* field, const std::string& problem) {
    throw Error(ErrorCode::invalid, "TrainOptions", field, problem);
  };
  if (o.epochs < 1 || o.epochs > 1000000) fail("epochs", "must be in 1..1000000");
  if (o.batch_size < 1 || o.batch_size > 65536) fail("batch_size", "must be in 1..65536");
  if (!(o.lr > 0 && std::isfinite(o.lr))) fail("lr", "must be a positive finite number");
  if (!(o.pos_weight >= 0 && std::isfinite(o.pos_weight))) fail("pos_weight", "must be >= 0 (0 = auto)");
  if (!(o.max_auto_pos_weight >= 1 && std::isfinite(o.max_auto_pos_weight)))
    fail("max_auto_pos_weight", "must be a finite number >= 1");
  if (!(o.attention_dropout >= 0 && o.attention_dropout < 1)) fail("attention_dropout", "must be in [0, 1)");
  if (!(o.feature_dropout >= 0 && o.feature_dropout < 1)) fail("feature_dropout", "must be in [0, 1)");
  if (o.patience < 0) fail("patience", "must be >= 0 (0 = no early stopping)");
  if (o.threads < 0 || o.threads > 256) fail("threads", "must be in 0..256 (0 = all cores)");
}

/// True if `a` is strictly better than `b` by `by`.
bool better(const LinkMetrics& a, const LinkMetrics& b, SelectBy by) noexcept {
  switch (by) {
    case SelectBy::recall: return a.recall > b.recall;
    case SelectBy::loss: return a.loss < b.loss;
    case SelectBy::f1: break;
  }
  return a.f1 > b.f1;
}

int resolve_threads(int threads) noexcept {
  if (threads > 0) return std::min(threads, 256);
  return static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 256u));
}

std::string duration(double s) {
  char buf[32];
  if (s < 60) std::snprintf(buf, sizeof buf, "%.1f s", s);
  else if (s < 3600) std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  else std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s) / 3600, static_cast<int>(s) / 60 % 60);
  return buf;
}

}  // namespace

void print_progress(const TrainProgress& p) {
  if (p.val.graphs > 0)
    std::fprintf(stderr, "epoch %3d/%d  train %.4f | val loss %.4f recall %.3f prec %.3f F1 %.3f %s  %s, ~%s left\n",
                 p.epoch, p.max_epochs, p.train_loss, p.val.loss, p.val.recall, p.val.precision, p.val.f1,
                 p.improved ? "*" : " ", duration(p.elapsed_s).c_str(), duration(p.remaining_s).c_str());
  else
    std::fprintf(stderr, "epoch %3d/%d  train %.4f %s  %s, ~%s left\n", p.epoch, p.max_epochs, p.train_loss,
                 p.improved ? "*" : " ", duration(p.elapsed_s).c_str(), duration(p.remaining_s).c_str());
}

float auto_pos_weight(const std::vector<TrainingExample>& examples, float max_weight) {
  double pos = 0, neg = 0;
  for (const auto& e : examples)
    for (const float y : e.labels) {
      pos += static_cast<double>(y);
      neg += 1.0 - static_cast<double>(y);
    }
  if (pos <= 0 || neg <= 0) return 1.0f;
  return static_cast<float>(std::clamp(std::sqrt(neg / pos), 1.0, static_cast<double>(std::max(1.0f, max_weight))));
}

LinkMetrics evaluate_links(const Model& model, const std::vector<TrainingExample>& examples, float pos_weight,
                           int threads) {
  threads = resolve_threads(threads);
  std::vector<Workspace<float>> ws(static_cast<std::size_t>(threads));
  std::vector<GraphFigures> fig(examples.size());
  parallel_for(examples.size(), threads, [&](std::size_t t, std::size_t k) {
    const auto p = model.forward(examples[k].input, ws[t]);
    fig[k] = graph_figures(p, model.last_logits(ws[t]), examples[k].labels, pos_weight);
  });
  LinkMetrics m;
  m.graphs = examples.size();
  for (const auto& g : fig) {  // fixed order: the same sums for any thread count
    m.loss += g.loss;
    if (!g.scored) continue;
    ++m.scored;
    m.recall += g.recall;
    m.precision += g.precision;
    m.f1 += g.f1;
  }
  if (m.graphs > 0) m.loss /= static_cast<double>(m.graphs);
  if (m.scored > 0) {
    const auto s = static_cast<double>(m.scored);
    m.recall /= s;
    m.precision /= s;
    m.f1 /= s;
  }
  return m;
}

TrainResult train(Model& model, const std::vector<TrainingExample>& train_set, const std::vector<TrainingExample>& val,
                  const TrainOptions& o) {
  check_options(o);
  if (train_set.empty()) throw Error(ErrorCode::invalid, "TrainingExample", "train", "no training graphs");
  check_examples(model, train_set, "train");
  check_examples(model, val, "val");
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const auto since = [](clock::time_point a) { return std::chrono::duration<double>(clock::now() - a).count(); };

  TrainResult res;
  res.pos_weight = o.pos_weight > 0 ? o.pos_weight : auto_pos_weight(train_set, o.max_auto_pos_weight);
  const int threads = resolve_threads(o.threads);
  const std::size_t P = model.num_parameters(), n = train_set.size();
  const auto B = static_cast<std::size_t>(o.batch_size);
  const std::size_t slots = std::min(B, n);
  std::vector<Workspace<float>> ws(static_cast<std::size_t>(threads));
  std::vector<std::vector<float>> graph_grad(slots, std::vector<float>(P));
  std::vector<float> grad(P), graph_loss(slots), best_params(model.parameters().begin(), model.parameters().end());
  std::vector<std::size_t> order(n);
  Adam adam(P, o.lr);
  LinkMetrics best;
  int since_best = 0;

  for (int epoch = 1; epoch <= o.epochs; ++epoch) {
    const auto te = clock::now();
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    // Own Fisher-Yates: std::shuffle's sequence is implementation-defined.
    const std::uint64_t shuffle_seed = mix(o.seed, static_cast<std::uint64_t>(epoch), 0xC0FFEEull);
    for (std::size_t i = n - 1; i > 0; --i)
      std::swap(order[i], order[splitmix64(shuffle_seed + i) % (i + 1)]);
    double epoch_loss = 0;
    for (std::size_t b0 = 0; b0 < n; b0 += B) {
      const std::size_t nb = std::min(B, n - b0);
      parallel_for(nb, threads, [&](std::size_t t, std::size_t j) {
        const std::size_t k = order[b0 + j];
        std::fill(graph_grad[j].begin(), graph_grad[j].end(), 0.0f);
        TrainingNoise noise;
        noise.seed = mix(o.seed, static_cast<std::uint64_t>(epoch), k + 1);
        noise.attention_dropout = o.attention_dropout;
        noise.feature_dropout = o.feature_dropout;
        graph_loss[j] = loss_and_gradient(model, train_set[k].input, train_set[k].labels, res.pos_weight, ws[t],
                                          std::span<float>(graph_grad[j]), noise);
      });
      // Sum in graph order, split by parameter range: deterministic for any thread count.
      const float inv = 1.0f / static_cast<float>(nb);
      const auto chunks = static_cast<std::size_t>(threads);
      parallel_for(chunks, threads, [&](std::size_t, std::size_t c) {
        const std::size_t lo = P * c / chunks, hi = P * (c + 1) / chunks;
        for (std::size_t i = lo; i < hi; ++i) {
          float s = 0;
          for (std::size_t j = 0; j < nb; ++j) s += graph_grad[j][i];
          grad[i] = s * inv;
        }
      });
      for (std::size_t j = 0; j < nb; ++j) epoch_loss += static_cast<double>(graph_loss[j]);
      adam.step(model.parameters(), grad);
    }
    EpochRecord rec;
    rec.epoch = epoch;
    rec.train_loss = epoch_loss / static_cast<double>(n);
    if (!val.empty()) {
      rec.val = evaluate_links(model, val, res.pos_weight, threads);
    } else {
      rec.val.loss = rec.train_loss;  // selection falls back to the training loss
    }
    rec.seconds = since(te);
    const bool improved =
        epoch == 1 || (val.empty() ? rec.train_loss < best.loss : better(rec.val, best, o.select));
    if (improved) {
      best = rec.val;
      res.best_epoch = epoch;
      std::copy(model.parameters().begin(), model.parameters().end(), best_params.begin());
      since_best = 0;
    } else {
      ++since_best;
    }
    res.history.push_back(rec);
    const bool stop = o.patience > 0 && since_best >= o.patience;
    if (o.progress) {
      TrainProgress p;
      p.epoch = epoch;
      p.max_epochs = o.epochs;
      p.train_loss = rec.train_loss;
      p.val = val.empty() ? LinkMetrics{} : rec.val;
      p.improved = improved;
      p.best_epoch = res.best_epoch;
      p.elapsed_s = since(t0);
      p.remaining_s = stop ? 0.0 : p.elapsed_s / epoch * (o.epochs - epoch);
      o.progress(p);
    }
    if (stop) {
      res.stopped_early = epoch < o.epochs;
      break;
    }
  }
  std::copy(best_params.begin(), best_params.end(), model.parameters().begin());
  res.best = val.empty() ? LinkMetrics{} : best;
  if (val.empty()) res.best.loss = best.loss;
  res.seconds = since(t0);
  return res;
}

}  // namespace csg::model
