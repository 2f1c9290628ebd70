#include "csg/eval/metrics.hpp"

#include "csg/eval/ranking.hpp"

#include "csg/error.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <vector>

namespace csg::eval {

namespace {

void check_sizes(std::span<const double> scores, std::span<const std::uint8_t> truth) {
  if (scores.size() != truth.size())
    throw Error(ErrorCode::invalid, "link metrics", "scores",
        std::to_string(scores.size()) + " scores for " + std::to_string(truth.size()) + " ground-truth entries");
  for (const double s : scores)
    if (!std::isfinite(s)) throw Error(ErrorCode::invalid, "link metrics", "scores", "a score is not finite");
}

}  // namespace

std::optional<double> auroc(std::span<const double> scores, std::span<const std::uint8_t> truth) {
  check_sizes(scores, truth);
  const std::size_t n = scores.size();
  std::size_t pos = 0;
  for (const std::uint8_t t : truth) pos += t != 0 ? 1u : 0u;
  const std::size_t neg = n - pos;
  if (pos == 0 || neg == 0) return std::nullopt;

  // Mann-Whitney U from mid-ranks: a tied block shares its average rank, which counts every
  // tied (positive, negative) pair as ½.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return scores[a] < scores[b]; });
  double rank_sum = 0.0;
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j < n && scores[order[j]] == scores[order[i]]) ++j;
    const double mid_rank = 0.5 * (static_cast<double>(i + 1) + static_cast<double>(j));
    for (std::size_t q = i; q < j; ++q)
      if (truth[order[q]] != 0) rank_sum += mid_rank;
    i = j;
  }
  const double p = static_cast<double>(pos);
  const double u = rank_sum - p * (p + 1.0) / 2.0;
  return u / (p * static_cast<double>(neg));
}

std::optional<double> top_k_hit(std::span<const double> scores, std::span<const std::uint8_t> truth, std::size_t k) {
  check_sizes(scores, truth);
  const std::size_t n = scores.size();
  std::size_t pos = 0;
  for (const std::uint8_t t : truth) pos += t != 0 ? 1u : 0u;
  if (pos == 0) return std::nullopt;
  if (k == 0) return 0.0;
  if (k >= n) return 1.0;

  std::vector<double> sorted(scores.begin(), scores.end());
  std::nth_element(
      sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(k - 1), sorted.end(), std::greater<double>());
  const double kth = sorted[k - 1];
  std::size_t above = 0, tied = 0, tied_pos = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (scores[i] > kth) {
      if (truth[i] != 0) return 1.0;
      ++above;
    } else if (scores[i] == kth) {
      ++tied;
      if (truth[i] != 0) ++tied_pos;
    }
  }
  // `places` of the `tied` items are picked at random; the chance that none is positive is
  // C(tied - tied_pos, places) / C(tied, places).
  const std::size_t places = k - above;
  const std::size_t tied_neg = tied - tied_pos;
  if (tied_pos == 0) return 0.0;
  if (tied_neg < places) return 1.0;
  double miss = 1.0;
  for (std::size_t j = 0; j < places; ++j) miss *= static_cast<double>(tied_neg - j) / static_cast<double>(tied - j);
  return 1.0 - miss;
}

LinkMetrics link_metrics(std::span<const double> scores, std::span<const std::uint8_t> truth, double threshold) {
  check_sizes(scores, truth);
  LinkMetrics m;
  m.nodes = scores.size();
  for (std::size_t i = 0; i < scores.size(); ++i) {
    const bool t = truth[i] != 0;
    const bool p = scores[i] >= threshold;
    m.positives += t ? 1u : 0u;
    m.predicted += p ? 1u : 0u;
    m.true_positives += (t && p) ? 1u : 0u;
    m.calibration.add(scores[i], t);
  }
  if (m.positives == 0) return m;
  const double tp = static_cast<double>(m.true_positives);
  m.recall = tp / static_cast<double>(m.positives);
  m.precision = m.predicted == 0 ? 0.0 : tp / static_cast<double>(m.predicted);
  m.f1 = 2.0 * tp / static_cast<double>(m.positives + m.predicted);
  m.auroc = auroc(scores, truth);
  m.top1 = top_k_hit(scores, truth, 1);
  m.top3 = top_k_hit(scores, truth, 3);
  m.ap = average_precision(scores, truth);
  return m;
}

void CalibrationStats::add(double p, bool linked) noexcept {
  p = std::clamp(p, 0.0, 1.0);
  const int b = std::min(kBins - 1, static_cast<int>(p * kBins));
  count[static_cast<std::size_t>(b)] += 1.0;
  p_sum[static_cast<std::size_t>(b)] += p;
  y_sum[static_cast<std::size_t>(b)] += linked ? 1.0 : 0.0;
  const double e = p - (linked ? 1.0 : 0.0);
  squared_error += e * e;
  ++items;
}

void CalibrationStats::merge(const CalibrationStats& o) noexcept {
  for (std::size_t b = 0; b < count.size(); ++b) {
    count[b] += o.count[b];
    p_sum[b] += o.p_sum[b];
    y_sum[b] += o.y_sum[b];
  }
  squared_error += o.squared_error;
  items += o.items;
}

double CalibrationStats::brier() const noexcept {
  return items == 0 ? std::numeric_limits<double>::quiet_NaN() : squared_error / static_cast<double>(items);
}

double CalibrationStats::ece() const noexcept {
  if (items == 0) return std::numeric_limits<double>::quiet_NaN();
  double e = 0;
  for (std::size_t b = 0; b < count.size(); ++b)
    if (count[b] > 0) e += std::abs(p_sum[b] - y_sum[b]);  // n_b/n · |mean p − mean y| = |Σp − Σy| / n
  return e / static_cast<double>(items);
}

double MetricMean::mean() const noexcept {
  return count == 0 ? std::numeric_limits<double>::quiet_NaN() : sum / static_cast<double>(count);
}

void LinkSummary::add(const LinkMetrics& m) noexcept {
  ++graphs;
  calibration.merge(m.calibration);
  nodes += m.nodes;
  positives += m.positives;
  predicted += m.predicted;
  true_positives += m.true_positives;
  if (m.positives == 0) {
    ++graphs_without_positives;
    return;
  }
  if (m.predicted == 0) ++graphs_without_predictions;
  recall.add(m.recall);
  precision.add(m.precision);
  f1.add(m.f1);
  auroc.add(m.auroc);
  top1.add(m.top1);
  top3.add(m.top3);
  ap.add(m.ap);
}

void LinkSummary::merge(const LinkSummary& o) noexcept {
  graphs += o.graphs;
  graphs_without_positives += o.graphs_without_positives;
  graphs_without_predictions += o.graphs_without_predictions;
  positives += o.positives;
  predicted += o.predicted;
  true_positives += o.true_positives;
  nodes += o.nodes;
  calibration.merge(o.calibration);
  for (auto [a, b] : {std::pair{&recall, &o.recall}, std::pair{&precision, &o.precision}, std::pair{&f1, &o.f1},
           std::pair{&auroc, &o.auroc}, std::pair{&top1, &o.top1}, std::pair{&top3, &o.top3}, std::pair{&ap, &o.ap}}) {
    a->sum += b->sum;
    a->count += b->count;
  }
}

nlohmann::ordered_json LinkSummary::to_json() const {
  auto value = [](const MetricMean& m) -> nlohmann::ordered_json {
    if (m.count == 0) return nullptr;
    return m.mean();
  };
  nlohmann::ordered_json j;
  j["graphs"] = graphs;
  j["recall"] = value(recall);
  j["precision"] = value(precision);
  j["f1"] = value(f1);
  j["auroc"] = value(auroc);
  j["top1"] = value(top1);
  j["top3"] = value(top3);
  j["ap"] = value(ap);
  const auto num = [](double v) -> nlohmann::ordered_json {
    if (std::isnan(v)) return nullptr;
    return v;
  };
  j["brier"] = num(calibration.brier());
  j["ece"] = num(calibration.ece());
  j["counts"] = {{"graphs_without_positives", graphs_without_positives},
      {"graphs_without_predictions", graphs_without_predictions}, {"auroc_graphs", auroc.count}, {"nodes", nodes},
      {"positives", positives}, {"predicted", predicted}, {"true_positives", true_positives}};
  return j;
}

}  // namespace csg::eval
