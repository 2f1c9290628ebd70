#include "csg/model/trainer.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <limits>
#include <mutex>
#include <numbers>
#include <thread>

#include <Eigen/Dense>

#include "csg/error.hpp"
#include "kernels.hpp"
#include "loss.hpp"
#include "workspace.hpp"

namespace csg::model {

namespace {

using detail::splitmix64;

std::uint64_t mix(std::uint64_t seed, std::uint64_t a, std::uint64_t b) noexcept {
  return splitmix64(splitmix64(splitmix64(seed) + a) + b);
}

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

/// Runs compute(thread, j, slot) for the graphs j < count of a batch on `threads` threads and
/// add(j, slot) for each of them in graph order (one at a time, on whichever thread is free), so
/// that every parameter sums its graphs' gradients in the order j = 0, 1, ...: the same bits for
/// any thread count. Graph j uses slot j % ring, free again once graph j - ring has been added:
/// a batch needs `ring` gradient buffers instead of one per graph, and they stay in cache.
template <typename Compute, typename Add>
void ordered_batch(std::size_t count, std::size_t ring, int threads, Compute&& compute, Add&& add) {
  std::mutex mu;
  std::condition_variable freed;
  std::vector<std::uint8_t> done(count, 0);
  std::size_t added = 0;  // graphs [0, added) are added
  bool adding = false, failed = false;
  std::exception_ptr failure;
  std::atomic<std::size_t> next{0};
  auto worker = [&](std::size_t t) {
    try {
      for (std::size_t j = next++; j < count; j = next++) {
        {
          std::unique_lock lock(mu);
          freed.wait(lock, [&] { return failed || added + ring > j; });
          if (failed) return;
        }
        compute(t, j, j % ring);
        std::unique_lock lock(mu);
        done[j] = 1;
        if (adding) continue;  // the thread adding takes this graph in its turn
        adding = true;
        while (added < count && done[added]) {
          const std::size_t a = added;
          lock.unlock();
          add(a, a % ring);
          lock.lock();
          added = a + 1;
          freed.notify_all();
        }
        adding = false;
      }
    } catch (...) {
      const std::lock_guard lock(mu);
      if (!failure) failure = std::current_exception();
      failed = true;
      freed.notify_all();
    }
  };
  std::vector<std::thread> pool;
  const auto spawn = static_cast<std::size_t>(std::max(1, threads)) - 1;
  for (std::size_t id = 1; id <= spawn && id < count; ++id) pool.emplace_back(worker, id);
  worker(0);
  for (auto& th : pool) th.join();
  if (failure) std::rethrow_exception(failure);
}

int resolve_threads(int threads) noexcept {
  if (threads > 0) return std::min(threads, 256);
  return static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 256u));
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
    if (const auto& b = ex[k].blurred) {
      // Category and prior dropout swap these in at a step, which does not check its input again.
      const ModelConfig& cfg = model.config();
      if (b->features.size() != cfg.node_features || !detail::all_finite(b->features))
        throw Error(ErrorCode::invalid, "TrainingExample", at + ".blurred.features",
            "must have " + std::to_string(cfg.node_features) + " finite entries, as input.target_features" + who);
      if (b->pair_priors.rows() != ex[k].input.pair_priors.rows() ||
          b->pair_priors.cols() != ex[k].input.pair_priors.cols() || !detail::all_finite(b->pair_priors))
        throw Error(ErrorCode::invalid, "TrainingExample", at + ".blurred.pair_priors",
            "must be finite and of the shape of input.pair_priors" + who);
    }
    if (ex[k].labels.size() != static_cast<std::size_t>(ex[k].input.num_scored()))
      throw Error(ErrorCode::invalid, "TrainingExample", at + ".labels",
          "has " + std::to_string(ex[k].labels.size()) + " entries for " + std::to_string(ex[k].input.num_scored()) +
              " scored nodes" + who);
    for (std::size_t i = 0; i < ex[k].labels.size(); ++i)
      if (!(ex[k].labels[i] >= 0.0f && ex[k].labels[i] <= 1.0f))
        throw Error(ErrorCode::invalid, "TrainingExample", at + ".labels[" + std::to_string(i) + "]",
            "must be in [0, 1]" + who);
    if (!(ex[k].weight >= 0.0f && std::isfinite(ex[k].weight)))
      throw Error(ErrorCode::invalid, "TrainingExample", at + ".weight", "must be a finite number >= 0" + who);
  }
}

void check_options(const TrainOptions& o) {
  auto fail = [](const char* field, const std::string& problem) {
    throw Error(ErrorCode::invalid, "TrainOptions", field, problem);
  };
  auto rate = [&](float p, const char* field) {
    if (!(p >= 0 && p < 1)) fail(field, "must be in [0, 1)");
  };
  if (o.epochs < 1 || o.epochs > 1000000) fail("epochs", "must be in 1..1000000");
  if (o.batch_size < 1 || o.batch_size > 65536) fail("batch_size", "must be in 1..65536");
  if (!(o.lr > 0 && std::isfinite(o.lr))) fail("lr", "must be a positive finite number");
  if (!(o.warmup_epochs >= 0 && std::isfinite(o.warmup_epochs))) fail("warmup_epochs", "must be >= 0");
  if (!(o.weight_decay >= 0 && o.weight_decay * o.lr < 1))
    fail("weight_decay", "must be >= 0 with lr * weight_decay < 1");
  if (!(o.pos_weight >= 0 && std::isfinite(o.pos_weight))) fail("pos_weight", "must be >= 0 (0 = auto)");
  if (!(o.max_auto_pos_weight >= 1 && std::isfinite(o.max_auto_pos_weight)))
    fail("max_auto_pos_weight", "must be a finite number >= 1");
  if (!(o.bce_weight >= 0 && std::isfinite(o.bce_weight))) fail("bce_weight", "must be >= 0");
  if (!(o.listwise_weight >= 0 && std::isfinite(o.listwise_weight))) fail("listwise_weight", "must be >= 0");
  if (!(o.bce_weight > 0 || o.listwise_weight > 0)) fail("bce_weight", "the loss needs a BCE or a listwise term");
  rate(o.attention_dropout, "attention_dropout");
  rate(o.feature_dropout, "feature_dropout");
  rate(o.input_dropout, "input_dropout");
  rate(o.context_dropout, "context_dropout");
  rate(o.category_dropout, "category_dropout");
  rate(o.prior_dropout, "prior_dropout");
  if (!(o.ema >= 0 && o.ema < 1)) fail("ema", "must be in [0, 1)");
  if (o.patience < 0) fail("patience", "must be >= 0 (0 = no early stopping)");
  if (!valid_criterion(o.select)) fail("select", "unknown criterion '" + o.select + "'");
  if (o.threads < 0 || o.threads > 256) fail("threads", "must be in 0..256 (0 = all cores)");
}

std::string duration(double s) {
  char buf[32];
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%.1f s", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  else
    std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s) / 3600, static_cast<int>(s) / 60 % 60);
  return buf;
}

nlohmann::ordered_json figures_json(const SetFigures& f) {
  nlohmann::ordered_json j = f.links.to_json();
  j.erase("counts");
  j["loss"] = f.loss;
  return j;
}

}  // namespace

bool valid_criterion(std::string_view by) noexcept {
  return by == "top1" || by == "top3" || by == "auroc" || by == "f1" || by == "recall" || by == "loss" || by == "rank";
}

double SetFigures::criterion(std::string_view by) const {
  auto m = [](const eval::MetricMean& v) { return v.count == 0 ? 0.0 : v.mean(); };
  if (by == "top1") return m(links.top1);
  if (by == "top3") return m(links.top3);
  if (by == "auroc") return m(links.auroc);
  if (by == "f1") return m(links.f1);
  if (by == "recall") return m(links.recall);
  if (by == "loss") return -loss;
  if (by == "rank") return (m(links.top1) + m(links.top3) + m(links.auroc)) / 3.0;
  throw Error(ErrorCode::invalid, "TrainOptions", "select", "unknown criterion '" + std::string(by) + "'");
}

bool parse_schedule(std::string_view s, Schedule& out) noexcept {
  if (s == "constant")
    out = Schedule::constant;
  else if (s == "cosine")
    out = Schedule::cosine;
  else
    return false;
  return true;
}

nlohmann::ordered_json EpochRecord::to_json() const {
  nlohmann::ordered_json j;
  j["epoch"] = epoch;
  j["lr"] = lr;
  j["train_loss"] = train_loss;
  j["grad_norm"] = grad_norm;
  j["train"] = figures_json(train);
  j["val"] = figures_json(val);
  j["improved"] = improved;
  j["seconds"] = seconds;
  j["graphs_per_second"] = graphs_per_second;
  return j;
}

void print_progress(const TrainProgress& p) {
  const EpochRecord& r = *p.record;
  auto mean = [](const eval::MetricMean& v) { return v.count == 0 ? 0.0 : v.mean(); };
  const auto& t = r.train.links;
  const auto& v = r.val.links;
  if (r.val.links.graphs > 0)
    std::fprintf(stderr,
        "epoch %3d/%d lr %.1e | train loss %.4f top1 %.3f top3 %.3f | val loss %.4f top1 %.3f top3 %.3f AUROC "
        "%.3f F1 %.3f %s  %s, ~%s left\n",
        r.epoch, p.max_epochs, r.lr, r.train.loss, mean(t.top1), mean(t.top3), r.val.loss, mean(v.top1), mean(v.top3),
        mean(v.auroc), mean(v.f1), r.improved ? "*" : " ", duration(p.elapsed_s).c_str(),
        duration(p.remaining_s).c_str());
  else
    std::fprintf(stderr, "epoch %3d/%d lr %.1e | train loss %.4f top1 %.3f top3 %.3f %s  %s, ~%s left\n", r.epoch,
        p.max_epochs, r.lr, r.train.loss, mean(t.top1), mean(t.top3), r.improved ? "*" : " ",
        duration(p.elapsed_s).c_str(), duration(p.remaining_s).c_str());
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

namespace {

// With `validated`, the examples have passed check_examples and each forward skips the input check.
SetFigures evaluate_examples(const Model& model, const std::vector<TrainingExample>& examples, const LossOptions& lo,
    int threads, bool validated) {
  threads = resolve_threads(threads);
  std::vector<Workspace<float>> ws(static_cast<std::size_t>(threads));
  std::vector<eval::LinkMetrics> per(examples.size());
  std::vector<double> loss(examples.size());
  std::vector<std::vector<double>> scores(static_cast<std::size_t>(threads));
  std::vector<std::vector<std::uint8_t>> truth(static_cast<std::size_t>(threads));
  parallel_for(examples.size(), threads, [&](std::size_t t, std::size_t k) {
    const auto p = validated ? detail::forward_validated(model, examples[k].input, ws[t].impl())
                             : model.forward(examples[k].input, ws[t]);
    const auto& y = examples[k].labels;
    loss[k] = static_cast<double>(detail::graph_loss<float>(model.last_logits(ws[t]).first(y.size()), y, lo, {}));
    scores[t].assign(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(y.size()));
    truth[t].resize(y.size());
    for (std::size_t i = 0; i < y.size(); ++i) truth[t][i] = y[i] >= 0.5f ? 1 : 0;
    per[k] = eval::link_metrics(scores[t], truth[t]);
  });
  SetFigures f;
  for (std::size_t k = 0; k < examples.size(); ++k) {  // fixed order: the same sums for any thread count
    f.links.add(per[k]);
    f.loss += loss[k];
  }
  if (!examples.empty()) f.loss /= static_cast<double>(examples.size());
  return f;
}

}  // namespace

SetFigures evaluate_set(
    const Model& model, const std::vector<TrainingExample>& examples, const LossOptions& lo, int threads) {
  return evaluate_examples(model, examples, lo, threads, false);
}

Calibration fit_calibration(const Model& model, const std::vector<TrainingExample>& examples, int threads) {
  threads = resolve_threads(threads);
  std::vector<Workspace<float>> ws(static_cast<std::size_t>(threads));
  std::vector<std::vector<float>> logits(examples.size());
  parallel_for(examples.size(), threads, [&](std::size_t t, std::size_t k) {
    model.forward(examples[k].input, ws[t]);
    const auto z = model.last_logits(ws[t]).first(examples[k].labels.size());
    logits[k].assign(z.begin(), z.end());
  });
  // Newton's method on the negative log-likelihood of σ(θ·x), x = (z, 1, ln N); it is convex in θ.
  // When every graph has the same size, ln N is a multiple of the constant: it is left out.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& z : logits)
    if (!z.empty()) {
      lo = std::min(lo, std::log(static_cast<double>(z.size())));
      hi = std::max(hi, std::log(static_cast<double>(z.size())));
    }
  const int k = hi - lo > 1e-6 ? 3 : 2;
  Eigen::Vector3d theta(1, 0, 0);
  auto nll = [&](const Eigen::Vector3d& t) {
    double s = 0;
    for (std::size_t e = 0; e < examples.size(); ++e) {
      const double shift = t(1) + t(2) * std::log(static_cast<double>(std::max<std::size_t>(logits[e].size(), 1)));
      for (std::size_t i = 0; i < logits[e].size(); ++i) {
        const double u = t(0) * static_cast<double>(logits[e][i]) + shift,
                     y = static_cast<double>(examples[e].labels[i]);
        s += y * detail::softplus(-u) + (1 - y) * detail::softplus(u);
      }
    }
    return s;
  };
  double cur = nll(theta);
  for (int it = 0; it < 100; ++it) {
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    for (std::size_t e = 0; e < examples.size(); ++e) {
      const Eigen::Vector3d x0(0, 1, std::log(static_cast<double>(std::max<std::size_t>(logits[e].size(), 1))));
      for (std::size_t i = 0; i < logits[e].size(); ++i) {
        Eigen::Vector3d x = x0;
        x(0) = static_cast<double>(logits[e][i]);
        const double p = detail::sigmoid(theta.dot(x)), r = p - static_cast<double>(examples[e].labels[i]);
        g += r * x;
        H += p * (1 - p) * x * x.transpose();
      }
    }
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    const auto sol = H.topLeftCorner(k, k).ldlt();
    if (sol.info() != Eigen::Success || !(sol.vectorD().minCoeff() > 1e-12)) break;
    d.head(k) = sol.solve(g.head(k));
    double step = 1;
    bool moved = false;
    for (int h = 0; h < 30; ++h, step *= 0.5) {
      const Eigen::Vector3d next = theta - step * d;
      const double v = nll(next);
      if (v < cur) {
        theta = next, cur = v, moved = true;
        break;
      }
    }
    if (!moved || (step * d).cwiseAbs().maxCoeff() < 1e-9) break;
  }
  Calibration c;
  // A non-positive slope would reverse the ranking; that means no usable signal: keep identity.
  if (theta(0) > 1e-6 && theta.allFinite()) c = {theta(0), theta(1), theta(2)};
  return c;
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
  model.set_calibration({});  // training and selection see the raw logits
  res.pos_weight = o.pos_weight > 0 ? o.pos_weight : auto_pos_weight(train_set, o.max_auto_pos_weight);
  LossOptions lo;
  lo.pos_weight = static_cast<double>(res.pos_weight);
  lo.bce_weight = o.bce_weight;
  lo.listwise_weight = o.listwise_weight;
  const int threads = resolve_threads(o.threads);
  const std::size_t P = model.num_parameters(), n = train_set.size();
  const auto B = static_cast<std::size_t>(o.batch_size);
  const std::size_t slots = std::min(B, n);
  std::vector<Workspace<float>> ws(static_cast<std::size_t>(threads));
  std::vector<GraphInput> scratch(static_cast<std::size_t>(threads));  // a graph with its target blurred
  // Gradient buffers in flight: enough that no thread waits for a slot behind a slow graph.
  const std::size_t ring = std::min(slots, 4 * static_cast<std::size_t>(threads));
  std::vector<std::vector<float>> graph_grad(ring, std::vector<float>(P));
  std::vector<float> grad(P), graph_loss(slots);
  std::vector<float> best_params(model.parameters().begin(), model.parameters().end());
  std::vector<float> ema(o.ema > 0 ? P : 0), live(o.ema > 0 ? P : 0);
  if (o.ema > 0) std::copy(model.parameters().begin(), model.parameters().end(), ema.begin());
  std::vector<std::size_t> order(n);
  Adam adam(P, o.lr, 0.9, 0.999, 1e-8, o.weight_decay);
  const std::size_t steps_per_epoch = (n + B - 1) / B;
  const double total_steps = static_cast<double>(steps_per_epoch) * o.epochs;
  const double warm = o.schedule == Schedule::cosine ? o.warmup_epochs * static_cast<double>(steps_per_epoch) : 0.0;
  auto lr_at = [&](double step) {
    if (o.schedule == Schedule::constant) return o.lr;
    if (step < warm) return o.lr * (step + 1) / warm;
    return o.lr * 0.5 * (1 + std::cos(std::numbers::pi * (step - warm) / std::max(1.0, total_steps - warm)));
  };
  // The training graphs evaluated every epoch: a seeded subset, the same each epoch.
  std::vector<TrainingExample> train_eval;
  {
    std::vector<std::size_t> idx(n);
    for (std::size_t i = 0; i < n; ++i) idx[i] = i;
    const std::size_t keep = o.train_eval_graphs == 0 ? n : std::min(n, o.train_eval_graphs);
    for (std::size_t i = 0; i < keep; ++i) std::swap(idx[i], idx[i + splitmix64(o.seed ^ 0x5EEDull ^ i) % (n - i)]);
    std::sort(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(keep));
    for (std::size_t i = 0; i < keep; ++i) train_eval.push_back(train_set[idx[i]]);
  }
  double best = 0;
  int since_best = 0;
  long step = 0;

  for (int epoch = 1; epoch <= o.epochs; ++epoch) {
    const auto te = clock::now();
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    // Own Fisher-Yates: std::shuffle's sequence is implementation-defined.
    const std::uint64_t shuffle_seed = mix(o.seed, static_cast<std::uint64_t>(epoch), 0xC0FFEEull);
    for (std::size_t i = n - 1; i > 0; --i) std::swap(order[i], order[splitmix64(shuffle_seed + i) % (i + 1)]);
    double epoch_loss = 0, weight_sum = 0, norm_sum = 0;
    std::size_t batches = 0;
    for (std::size_t b0 = 0; b0 < n; b0 += B) {
      const std::size_t nb = std::min(B, n - b0);
      // grad = Σ_j w_j g_j / Σ_j w_j in graph order (ordered_batch); each g_j is added as soon as
      // it and the graphs before it are done, and its buffer cleared for the graph that reuses it.
      std::fill(grad.begin(), grad.end(), 0.0f);
      auto compute = [&](std::size_t t, std::size_t j, std::size_t slot) {
        const std::size_t k = order[b0 + j];
        // graph_grad[slot] is all zeros here: allocated so, and cleared when its last graph was added.
        TrainingNoise noise;
        noise.seed = mix(o.seed, static_cast<std::uint64_t>(epoch), k + 1);
        noise.attention_dropout = o.attention_dropout;
        noise.feature_dropout = o.feature_dropout;
        noise.input_dropout = o.input_dropout;
        noise.context_dropout = o.context_dropout;
        const TrainingExample& ex = train_set[k];
        const GraphInput* in = &ex.input;
        // Category and prior dropout: pure functions of (seed, epoch, graph), like the dropout masks.
        auto draw = [&](std::uint64_t salt) {
          return static_cast<double>(splitmix64(mix(o.seed, static_cast<std::uint64_t>(epoch), k + 1) ^ salt) >> 11) *
                 0x1.0p-53;
        };
        const bool drop_cat =
            ex.blurred && o.category_dropout > 0 && draw(0xCA7Eull) < static_cast<double>(o.category_dropout);
        const bool drop_prior =
            ex.blurred && o.prior_dropout > 0 && draw(0x9210ull) < static_cast<double>(o.prior_dropout);
        if (drop_cat || drop_prior) {
          scratch[t] = ex.input;
          if (drop_cat) scratch[t].target_features = ex.blurred->features;
          if (drop_prior) scratch[t].pair_priors = ex.blurred->pair_priors;
          in = &scratch[t];
        }
        graph_loss[j] = detail::loss_and_gradient_validated(
            model, *in, ex.labels, lo, ws[t], std::span<float>(graph_grad[slot]), noise);
      };
      auto add = [&](std::size_t j, std::size_t slot) {
        const float wj = train_set[order[b0 + j]].weight;
        float* __restrict acc = grad.data();
        float* __restrict g = graph_grad[slot].data();
        for (std::size_t i = 0; i < P; ++i) {
          acc[i] += wj * g[i];
          g[i] = 0.0f;
        }
      };
      ordered_batch(nb, ring, threads, compute, add);
      float wsum = 0;
      for (std::size_t j = 0; j < nb; ++j) wsum += train_set[order[b0 + j]].weight;
      if (!(wsum > 0)) continue;  // a batch of weight-0 graphs teaches nothing
      const float inv = 1.0f / wsum;
      for (float& g : grad) g *= inv;
      double norm = 0;
      for (const float g : grad) norm += static_cast<double>(g) * static_cast<double>(g);
      norm_sum += std::sqrt(norm);
      ++batches;
      for (std::size_t j = 0; j < nb; ++j) {
        epoch_loss += static_cast<double>(train_set[order[b0 + j]].weight) * static_cast<double>(graph_loss[j]);
        weight_sum += static_cast<double>(train_set[order[b0 + j]].weight);
      }
      adam.lr = lr_at(static_cast<double>(step++));
      adam.step(model.parameters(), grad);
      if (o.ema > 0) {
        const auto p = model.parameters();
        for (std::size_t i = 0; i < P; ++i)
          ema[i] = static_cast<float>(o.ema * static_cast<double>(ema[i]) + (1 - o.ema) * static_cast<double>(p[i]));
      }
    }
    const double train_seconds = since(te);
    // Evaluate (and keep) the averaged weights when there are any.
    if (o.ema > 0) {
      std::copy(model.parameters().begin(), model.parameters().end(), live.begin());
      std::copy(ema.begin(), ema.end(), model.parameters().begin());
    }
    EpochRecord rec;
    rec.epoch = epoch;
    rec.lr = adam.lr;
    rec.train_loss = weight_sum > 0 ? epoch_loss / weight_sum : 0.0;
    rec.grad_norm = batches > 0 ? norm_sum / static_cast<double>(batches) : 0.0;
    rec.graphs_per_second = train_seconds > 0 ? static_cast<double>(n) / train_seconds : 0.0;
    rec.train = evaluate_examples(model, train_eval, lo, threads, true);
    if (!val.empty()) rec.val = evaluate_examples(model, val, lo, threads, true);
    const double crit = val.empty() ? -rec.train.loss : rec.val.criterion(o.select);
    rec.improved = epoch == 1 || crit > best;
    if (rec.improved) {
      best = crit;
      res.best_epoch = epoch;
      res.best = rec.val;
      std::copy(model.parameters().begin(), model.parameters().end(), best_params.begin());
      since_best = 0;
    } else {
      ++since_best;
    }
    if (o.ema > 0) std::copy(live.begin(), live.end(), model.parameters().begin());
    rec.seconds = since(te);
    res.history.push_back(rec);
    const bool stop = o.patience > 0 && since_best >= o.patience;
    if (o.progress) {
      TrainProgress p;
      p.record = &res.history.back();
      p.max_epochs = o.epochs;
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
  if (o.calibrate && !val.empty()) {
    res.calibration = fit_calibration(model, val, threads);
    model.set_calibration(res.calibration);
  }
  res.seconds = since(t0);
  return res;
}

}  // namespace csg::model
