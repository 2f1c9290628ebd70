// Link-prediction metrics against hand-worked graphs, AUROC against a brute-force pair count and
// the tie-aware top-k hit against an enumeration of every tie-breaking order.
#include <gtest/gtest.h>

#include "csg/error.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

#include "csg/eval/metrics.hpp"

namespace {

using namespace csg::eval;
using Scores = std::vector<double>;
using Truth = std::vector<std::uint8_t>;

TEST(LinkMetrics, HandWorkedGraph) {
  // Predicted (>= 0.5): items 0, 1, 4; linked: items 0, 2.
  const Scores p = {0.9, 0.6, 0.4, 0.2, 0.7};
  const Truth t = {1, 0, 1, 0, 0};
  const LinkMetrics m = link_metrics(p, t);
  EXPECT_EQ(m.nodes, 5u);
  EXPECT_EQ(m.positives, 2u);
  EXPECT_EQ(m.predicted, 3u);
  EXPECT_EQ(m.true_positives, 1u);
  EXPECT_DOUBLE_EQ(*m.recall, 0.5);
  EXPECT_DOUBLE_EQ(*m.precision, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(*m.f1, 2.0 * (0.5 * (1.0 / 3.0)) / (0.5 + 1.0 / 3.0));
  // Positive 0.9 beats all three negatives, 0.4 beats only 0.2: 4 of 6 pairs.
  EXPECT_DOUBLE_EQ(*m.auroc, 4.0 / 6.0);
  EXPECT_DOUBLE_EQ(*m.top1, 1.0);  // 0.9 is linked
  EXPECT_DOUBLE_EQ(*m.top3, 1.0);
}

TEST(LinkMetrics, TopKMissesWhenLinksRankLow) {
  const Scores p = {0.1, 0.8, 0.7, 0.6, 0.05};
  const Truth t = {1, 0, 0, 0, 1};
  const LinkMetrics m = link_metrics(p, t);
  EXPECT_DOUBLE_EQ(*m.top1, 0.0);
  EXPECT_DOUBLE_EQ(*m.top3, 0.0);
  EXPECT_DOUBLE_EQ(*m.recall, 0.0);
  EXPECT_DOUBLE_EQ(*m.precision, 0.0);
  EXPECT_DOUBLE_EQ(*m.f1, 0.0);
  EXPECT_DOUBLE_EQ(*m.auroc, 0.0);
}

TEST(LinkMetrics, ThresholdIsInclusive) {
  const LinkMetrics m = link_metrics(Scores{0.5, 0.49999}, Truth{1, 1});
  EXPECT_EQ(m.predicted, 1u);
  EXPECT_DOUBLE_EQ(*m.recall, 0.5);
  EXPECT_DOUBLE_EQ(*m.precision, 1.0);
  EXPECT_FALSE(m.auroc);  // no negative
}

TEST(LinkMetrics, ConstantScorerGetsChanceRates) {
  // Everything tied at 0.5: all predicted; one link among four items.
  const LinkMetrics m = link_metrics(Scores{0.5, 0.5, 0.5, 0.5}, Truth{0, 0, 1, 0});
  EXPECT_DOUBLE_EQ(*m.recall, 1.0);
  EXPECT_DOUBLE_EQ(*m.precision, 0.25);
  EXPECT_DOUBLE_EQ(*m.f1, 0.4);
  EXPECT_DOUBLE_EQ(*m.auroc, 0.5);
  EXPECT_DOUBLE_EQ(*m.top1, 0.25);  // the link is first in 1 of 4 orders
  EXPECT_DOUBLE_EQ(*m.top3, 0.75);  // C(3,3)/C(4,3) = 1/4 orders miss it
}

TEST(LinkMetrics, NoPositivesLeavesMetricsUndefined) {
  const LinkMetrics m = link_metrics(Scores{0.9, 0.1}, Truth{0, 0});
  EXPECT_EQ(m.positives, 0u);
  EXPECT_EQ(m.predicted, 1u);
  EXPECT_FALSE(m.recall || m.precision || m.f1 || m.auroc || m.top1 || m.top3);
}

TEST(LinkMetrics, NoPredictionsGivesPrecisionZero) {
  const LinkMetrics m = link_metrics(Scores{0.2, 0.3, 0.1}, Truth{0, 1, 0});
  EXPECT_EQ(m.predicted, 0u);
  EXPECT_DOUBLE_EQ(*m.precision, 0.0);
  EXPECT_DOUBLE_EQ(*m.recall, 0.0);
  EXPECT_DOUBLE_EQ(*m.f1, 0.0);
  EXPECT_DOUBLE_EQ(*m.auroc, 1.0);
  EXPECT_DOUBLE_EQ(*m.top1, 1.0);
}

TEST(LinkMetrics, FewerNodesThanK) {
  EXPECT_DOUBLE_EQ(*top_k_hit(Scores{0.0, 0.0}, Truth{0, 1}, 3), 1.0);
  EXPECT_DOUBLE_EQ(*top_k_hit(Scores{0.3}, Truth{1}, 1), 1.0);
  EXPECT_DOUBLE_EQ(*top_k_hit(Scores{0.3, 0.4}, Truth{1, 0}, 0), 0.0);
  EXPECT_FALSE(top_k_hit(Scores{}, Truth{}, 3));
  EXPECT_FALSE(auroc(Scores{}, Truth{}));
}

TEST(LinkMetrics, RejectsMismatchedOrNonFiniteInput) {
  EXPECT_THROW(link_metrics(Scores{0.1, 0.2}, Truth{1}), csg::Error);
  EXPECT_THROW(link_metrics(Scores{std::nan("")}, Truth{1}), csg::Error);
  EXPECT_THROW(auroc(Scores{0.1, INFINITY}, Truth{1, 0}), csg::Error);
}

// Pr(pos > neg) + ½ Pr(pos = neg) over every (positive, negative) pair.
double brute_auroc(const Scores& p, const Truth& t) {
  double num = 0.0, pairs = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = 0; j < p.size(); ++j)
      if (t[i] && !t[j]) {
        pairs += 1.0;
        num += p[i] > p[j] ? 1.0 : (p[i] == p[j] ? 0.5 : 0.0);
      }
  return num / pairs;
}

// Average over every permutation used as the tie-breaker: the k first items after sorting by
// (score descending, permutation rank).
double brute_top_k(const Scores& p, const Truth& t, std::size_t k) {
  std::vector<std::size_t> perm(p.size());
  std::iota(perm.begin(), perm.end(), std::size_t{0});
  double hits = 0.0, orders = 0.0;
  do {
    std::vector<std::size_t> idx(p.size());
    std::iota(idx.begin(), idx.end(), std::size_t{0});
    std::sort(idx.begin(), idx.end(),
        [&](std::size_t a, std::size_t b) { return p[a] != p[b] ? p[a] > p[b] : perm[a] < perm[b]; });
    bool hit = false;
    for (std::size_t r = 0; r < std::min(k, idx.size()); ++r) hit = hit || t[idx[r]];
    hits += hit ? 1.0 : 0.0;
    orders += 1.0;
  } while (std::next_permutation(perm.begin(), perm.end()));
  return hits / orders;
}

TEST(LinkMetrics, AurocAndTopKMatchBruteForceWithTies) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 60; ++trial) {
    const std::size_t n = 2 + rng() % 6;  // up to 7 items: 5040 tie-breaking orders
    Scores p(n);
    Truth t(n);
    for (std::size_t i = 0; i < n; ++i) {
      p[i] = static_cast<double>(rng() % 4) / 4.0;  // few distinct values: many ties
      t[i] = rng() % 3 == 0 ? 1 : 0;
    }
    t[rng() % n] = 1;
    const std::size_t pos = static_cast<std::size_t>(std::count(t.begin(), t.end(), 1));
    if (pos < n) {
      ASSERT_TRUE(auroc(p, t));
      EXPECT_NEAR(*auroc(p, t), brute_auroc(p, t), 1e-12) << "trial " << trial;
    } else {
      EXPECT_FALSE(auroc(p, t));
    }
    for (std::size_t k : {1u, 2u, 3u})
      EXPECT_NEAR(*top_k_hit(p, t, k), brute_top_k(p, t, k), 1e-12) << "trial " << trial << " k " << k;
  }
}

TEST(LinkMetrics, AurocMatchesBruteForceOnLargerGraphs) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const std::size_t n = 50 + rng() % 200;
    Scores p(n);
    Truth t(n);
    for (std::size_t i = 0; i < n; ++i) {
      p[i] = trial % 2 ? std::round(u(rng) * 10.0) / 10.0 : u(rng);
      t[i] = u(rng) < 0.2 ? 1 : 0;
    }
    t[0] = 1;
    t[1] = 0;
    EXPECT_NEAR(*auroc(p, t), brute_auroc(p, t), 1e-12);
  }
}

TEST(LinkSummary, MeansOverGraphsWithCounts) {
  LinkSummary s;
  s.add(link_metrics(Scores{0.9, 0.6, 0.4, 0.2, 0.7}, Truth{1, 0, 1, 0, 0}));  // recall .5, precision 1/3
  s.add(link_metrics(Scores{0.2, 0.3, 0.1}, Truth{0, 1, 0}));                  // recall 0, precision 0
  s.add(link_metrics(Scores{0.9, 0.1}, Truth{0, 0}));                          // no positives: not averaged
  s.add(link_metrics(Scores{0.8}, Truth{1}));                                  // recall 1, no AUROC
  EXPECT_EQ(s.graphs, 4u);
  EXPECT_EQ(s.graphs_without_positives, 1u);
  EXPECT_EQ(s.graphs_without_predictions, 1u);
  EXPECT_EQ(s.recall.count, 3u);
  EXPECT_DOUBLE_EQ(s.recall.mean(), (0.5 + 0.0 + 1.0) / 3.0);
  EXPECT_DOUBLE_EQ(s.precision.mean(), (1.0 / 3.0 + 0.0 + 1.0) / 3.0);
  EXPECT_DOUBLE_EQ(s.f1.mean(), (0.4 + 0.0 + 1.0) / 3.0);
  EXPECT_EQ(s.auroc.count, 2u);
  EXPECT_DOUBLE_EQ(s.auroc.mean(), (4.0 / 6.0 + 1.0) / 2.0);
  EXPECT_DOUBLE_EQ(s.top1.mean(), (1.0 + 1.0 + 1.0) / 3.0);
  EXPECT_EQ(s.positives, 2u + 1u + 0u + 1u);
  EXPECT_EQ(s.true_positives, 2u);

  const auto j = s.to_json();
  EXPECT_EQ(j["graphs"], 4);
  EXPECT_DOUBLE_EQ(j["recall"].get<double>(), (0.5 + 0.0 + 1.0) / 3.0);
  EXPECT_EQ(j["counts"]["graphs_without_positives"], 1);
  EXPECT_EQ(j["counts"]["auroc_graphs"], 2);

  LinkSummary empty;
  EXPECT_TRUE(std::isnan(empty.recall.mean()));
  EXPECT_TRUE(empty.to_json()["recall"].is_null());

  LinkSummary a, b;
  a.add(link_metrics(Scores{0.9, 0.6, 0.4, 0.2, 0.7}, Truth{1, 0, 1, 0, 0}));
  b.add(link_metrics(Scores{0.8}, Truth{1}));
  a.merge(b);
  EXPECT_EQ(a.graphs, 2u);
  EXPECT_DOUBLE_EQ(a.recall.mean(), 0.75);
}

}  // namespace
