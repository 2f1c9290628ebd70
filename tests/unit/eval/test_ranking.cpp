// Ranking metrics (eval/ranking.hpp): average precision and top-k against hand-worked lists, the
// tie-aware expected AP against an enumeration of every tie-breaking order, and the random
// baselines' closed forms against a brute force over all permutations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "csg/error.hpp"
#include "csg/eval/metrics.hpp"
#include "csg/eval/ranking.hpp"

namespace {

using namespace csg::eval;
using Scores = std::vector<double>;
using Truth = std::vector<std::uint8_t>;

// AP of items listed in rank order (no ties): (1/R) Σ precision at each relevant rank.
double plain_ap(const Truth& ranked) {
  double sum = 0;
  std::size_t hits = 0;
  for (std::size_t k = 0; k < ranked.size(); ++k)
    if (ranked[k]) sum += static_cast<double>(++hits) / static_cast<double>(k + 1);
  return sum / static_cast<double>(hits);
}

// The mean over every order of the n items used as the tie-break (n! orders, each as likely) of
// the metric of the ranking by (score descending, tie-break order): the expectation under
// uniformly random tie-breaking, by enumeration.
template <class Metric>
double enumerate_ties(const Scores& s, const Truth& t, Metric metric) {
  std::vector<std::size_t> prio(s.size());
  std::iota(prio.begin(), prio.end(), std::size_t{0});
  double sum = 0;
  std::size_t count = 0;
  do {
    std::vector<std::size_t> order(s.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(),
        [&](std::size_t a, std::size_t b) { return s[a] != s[b] ? s[a] > s[b] : prio[a] < prio[b]; });
    Truth ranked;
    for (const std::size_t i : order) ranked.push_back(t[i]);
    sum += metric(ranked);
    ++count;
  } while (std::next_permutation(prio.begin(), prio.end()));
  return sum / static_cast<double>(count);
}

TEST(Ranking, HandWorkedAveragePrecision) {
  // Relevant at ranks 2 and 4: (1/2 + 2/4) / 2.
  EXPECT_DOUBLE_EQ(*average_precision(Scores{0.9, 0.8, 0.7, 0.6}, Truth{0, 1, 0, 1}), 0.5);
  // Relevant at rank 1 only.
  EXPECT_DOUBLE_EQ(*average_precision(Scores{0.2, 0.9, 0.1}, Truth{0, 1, 0}), 1.0);
  // Relevant at ranks 1 and 3: (1 + 2/3) / 2.
  EXPECT_DOUBLE_EQ(*average_precision(Scores{0.9, 0.1, 0.5}, Truth{1, 1, 0}), 5.0 / 6.0);
  // The relevant item ties with an irrelevant one for ranks 2-3: (1/2 + 1/3) / 2.
  EXPECT_DOUBLE_EQ(*average_precision(Scores{0.9, 0.5, 0.5}, Truth{0, 1, 0}), 5.0 / 12.0);
  // Two relevant of three tied items below one relevant: ranks {1, 2, 3}, {1, 2, 4} or {1, 3, 4}
  // with probability 1/3 each: APs 1, (1 + 1 + 3/4)/3, (1 + 2/3 + 3/4)/3.
  EXPECT_NEAR(
      *average_precision(Scores{1, 0.5, 0.5, 0.5}, Truth{1, 1, 0, 1}), (1.0 + 11.0 / 12.0 + 29.0 / 36.0) / 3.0, 1e-15);
  EXPECT_FALSE(average_precision(Scores{0.3, 0.2}, Truth{0, 0}));
  EXPECT_THROW(average_precision(Scores{0.3}, Truth{1, 0}), csg::Error);
  EXPECT_THROW(average_precision(Scores{NAN, 0.2}, Truth{1, 0}), csg::Error);
}

TEST(Ranking, HandWorkedRandomBaselines) {
  // n = 3, R = 1: the item is at rank 1, 2 or 3: (1 + 1/2 + 1/3) / 3.
  EXPECT_DOUBLE_EQ(*random_average_precision(3, 1), 11.0 / 18.0);
  // n = 4, R = 2: the six rank pairs {1,2} .. {3,4} give 1, 5/6, 3/4, 7/12, 1/2, 5/12.
  EXPECT_DOUBLE_EQ(*random_average_precision(4, 2), 49.0 / 72.0);
  EXPECT_DOUBLE_EQ(*random_average_precision(5, 5), 1.0);
  EXPECT_DOUBLE_EQ(*random_average_precision(1, 1), 1.0);
  EXPECT_FALSE(random_average_precision(4, 0));
  EXPECT_THROW(random_average_precision(2, 3), csg::Error);
  // top-1: R / n; top-3 of n = 5, R = 1: 3 / 5; of n = 5, R = 2: 1 - C(3,3)/C(5,3) = 9/10.
  EXPECT_DOUBLE_EQ(*random_top_k(8, 2, 1), 0.25);
  EXPECT_DOUBLE_EQ(*random_top_k(5, 1, 3), 0.6);
  EXPECT_DOUBLE_EQ(*random_top_k(5, 2, 3), 0.9);
  EXPECT_DOUBLE_EQ(*random_top_k(5, 3, 3), 1.0);  // only two irrelevant items
  EXPECT_DOUBLE_EQ(*random_top_k(2, 1, 3), 1.0);
  EXPECT_DOUBLE_EQ(*random_top_k(5, 1, 0), 0.0);
  EXPECT_FALSE(random_top_k(5, 0, 3));
}

TEST(Ranking, RandomBaselinesMatchEveryPermutation) {
  // Every order of n items with the first r relevant, for n = 1..7 (5,040 orders at n = 7).
  for (std::size_t n = 1; n <= 7; ++n)
    for (std::size_t r = 1; r <= n; ++r) {
      std::vector<std::size_t> perm(n);
      std::iota(perm.begin(), perm.end(), std::size_t{0});
      double ap = 0, top1 = 0, top3 = 0;
      std::size_t count = 0;
      do {
        Truth ranked(n);
        for (std::size_t k = 0; k < n; ++k) ranked[k] = perm[k] < r ? 1 : 0;
        ap += plain_ap(ranked);
        top1 += ranked[0];
        top3 += std::any_of(ranked.begin(), ranked.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(3, n)),
                    [](std::uint8_t v) { return v != 0; })
                    ? 1.0
                    : 0.0;
        ++count;
      } while (std::next_permutation(perm.begin(), perm.end()));
      const double c = static_cast<double>(count);
      EXPECT_NEAR(*random_average_precision(n, r), ap / c, 1e-12) << n << " " << r;
      EXPECT_NEAR(*random_top_k(n, r, 1), top1 / c, 1e-12) << n << " " << r;
      EXPECT_NEAR(*random_top_k(n, r, 3), top3 / c, 1e-12) << n << " " << r;
      // A constant scorer is a random ranking.
      const Scores flat(n, 0.25);
      Truth truth(n, 0);
      for (std::size_t k = 0; k < r; ++k) truth[n - 1 - k] = 1;
      EXPECT_NEAR(*average_precision(flat, truth), ap / c, 1e-12) << n << " " << r;
      EXPECT_NEAR(*top_k_hit(flat, truth, 3), top3 / c, 1e-12) << n << " " << r;
    }
}

TEST(Ranking, TiedAveragePrecisionMatchesEveryTieBreak) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> level(0, 2), coin(0, 1);
  std::uniform_int_distribution<std::size_t> size(1, 7);
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t n = size(rng);
    Scores s(n);
    Truth t(n);
    for (std::size_t i = 0; i < n; ++i) {
      s[i] = 0.5 * level(rng);  // three levels: many ties
      t[i] = static_cast<std::uint8_t>(coin(rng));
    }
    if (std::count(t.begin(), t.end(), 1) == 0) {
      EXPECT_FALSE(average_precision(s, t));
      continue;
    }
    EXPECT_NEAR(*average_precision(s, t), enumerate_ties(s, t, plain_ap), 1e-12) << trial;
    const RankingMetrics m = ranking_metrics(s, t);
    EXPECT_NEAR(*m.top1, enumerate_ties(s, t, [](const Truth& r) { return double(r[0]); }), 1e-12) << trial;
    EXPECT_EQ(m.items, n);
    EXPECT_EQ(m.relevant, static_cast<std::size_t>(std::count(t.begin(), t.end(), 1)));
    EXPECT_DOUBLE_EQ(*m.random_ap, *random_average_precision(n, m.relevant));
  }
}

TEST(Ranking, MetricsOfOneList) {
  const RankingMetrics m = ranking_metrics(Scores{0.1, 0.9, 0.8, 0.3, 0.7}, Truth{1, 0, 0, 0, 1});
  EXPECT_EQ(m.items, 5u);
  EXPECT_EQ(m.relevant, 2u);
  EXPECT_DOUBLE_EQ(*m.top1, 0.0);
  EXPECT_DOUBLE_EQ(*m.top3, 1.0);                        // 0.7 is third
  EXPECT_DOUBLE_EQ(*m.ap, (1.0 / 3.0 + 2.0 / 5.0) / 2);  // ranks 3 and 5
  EXPECT_DOUBLE_EQ(*m.random_top1, 0.4);
  EXPECT_DOUBLE_EQ(*m.random_top3, 0.9);
  const RankingMetrics none = ranking_metrics(Scores{0.1, 0.2}, Truth{0, 0});
  EXPECT_FALSE(none.ap);
  EXPECT_FALSE(none.top1);
  EXPECT_FALSE(none.random_ap);
}

}  // namespace
