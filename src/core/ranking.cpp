#include "csg/eval/ranking.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "csg/error.hpp"
#include "csg/eval/metrics.hpp"

namespace csg::eval {

namespace {

void check_sizes(std::span<const double> scores, std::span<const std::uint8_t> truth) {
  if (scores.size() != truth.size())
    throw Error(ErrorCode::invalid, "ranking metrics", "scores",
        std::to_string(scores.size()) + " scores for " + std::to_string(truth.size()) + " relevance entries");
  for (const double s : scores)
    if (!std::isfinite(s)) throw Error(ErrorCode::invalid, "ranking metrics", "scores", "a score is not finite");
}

void check_counts(std::size_t n, std::size_t r) {
  if (r > n)
    throw Error(ErrorCode::invalid, "ranking metrics", "relevant",
        std::to_string(r) + " relevant items of " + std::to_string(n));
}

}  // namespace

std::optional<double> average_precision(std::span<const double> scores, std::span<const std::uint8_t> truth) {
  check_sizes(scores, truth);
  const std::size_t n = scores.size();
  std::size_t total = 0;
  for (const std::uint8_t t : truth) total += t != 0 ? 1u : 0u;
  if (total == 0) return std::nullopt;
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return scores[a] > scores[b]; });
  double sum = 0.0;
  std::size_t above = 0, relevant_above = 0;  // a and c of the block being summed
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i, r = 0;
    while (j < n && scores[order[j]] == scores[order[i]]) r += truth[order[j++]] != 0 ? 1u : 0u;
    const std::size_t t = j - i;
    if (r > 0) {
      const double share = static_cast<double>(r) / static_cast<double>(t);
      const double others = t > 1 ? static_cast<double>(r - 1) / static_cast<double>(t - 1) : 0.0;
      for (std::size_t q = 0; q < t; ++q) {  // rank k = above + 1 + q
        const double k = static_cast<double>(above + 1 + q);
        sum += share * (static_cast<double>(relevant_above) + 1.0 + static_cast<double>(q) * others) / k;
      }
    }
    above += t;
    relevant_above += r;
    i = j;
  }
  return sum / static_cast<double>(total);
}

std::optional<double> random_average_precision(std::size_t n, std::size_t r) {
  check_counts(n, r);
  if (r == 0) return std::nullopt;
  if (n == 1) return 1.0;
  double h = 0.0;
  for (std::size_t k = n; k >= 1; --k) h += 1.0 / static_cast<double>(k);  // smallest terms first
  const double nd = static_cast<double>(n);
  return (h + static_cast<double>(r - 1) / (nd - 1.0) * (nd - h)) / nd;
}

std::optional<double> random_top_k(std::size_t n, std::size_t r, std::size_t k) {
  check_counts(n, r);
  if (r == 0) return std::nullopt;
  if (k == 0) return 0.0;
  if (k >= n || n - r < k) return 1.0;
  double miss = 1.0;  // C(n - r, k) / C(n, k)
  for (std::size_t j = 0; j < k; ++j) miss *= static_cast<double>(n - r - j) / static_cast<double>(n - j);
  return 1.0 - miss;
}

RankingMetrics ranking_metrics(std::span<const double> scores, std::span<const std::uint8_t> truth) {
  RankingMetrics m;
  m.ap = average_precision(scores, truth);  // checks the spans
  m.items = scores.size();
  for (const std::uint8_t t : truth) m.relevant += t != 0 ? 1u : 0u;
  if (m.relevant == 0) return m;
  m.top1 = top_k_hit(scores, truth, 1);
  m.top3 = top_k_hit(scores, truth, 3);
  m.random_top1 = random_top_k(m.items, m.relevant, 1);
  m.random_top3 = random_top_k(m.items, m.relevant, 3);
  m.random_ap = random_average_precision(m.items, m.relevant);
  return m;
}

}  // namespace csg::eval
