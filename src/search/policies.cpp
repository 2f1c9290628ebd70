#include "csg/search/policies.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "csg/nav/planner.hpp"

namespace csg::search {

namespace {

bool near_visited(const nav::OccupancyGrid& g, const std::vector<VisitedGoal>& visited, nav::Cell c, double radius) {
  const Vec2 p = g.cell_center(c);
  for (const VisitedGoal& v : visited)
    if ((g.cell_center(v.cell) - p).norm() <= radius) return true;
  return false;
}

}  // namespace

// --- frontier ---------------------------------------------------------------------------------

Decision FrontierPolicy::decide(const SearchState& state) {
  if (state.look_arounds == 0) return Decision::look();
  const nav::OccupancyGrid& g = *state.grid;
  const ExplorationMap& seen = *state.explored;
  const std::optional<nav::Cell> from =
      g.free(state.pose.cell) ? std::optional<nav::Cell>(state.pose.cell) : g.nearest_free(state.position, 1.0);
  if (!from) return Decision::stop();
  const nav::DistanceField df = nav::dijkstra(g, *from);
  constexpr int kN4[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  double best = std::numeric_limits<double>::infinity();
  std::optional<nav::Cell> pick;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const nav::Cell c = g.cell_of_index(i);
    if (!g.free(c) || seen.seen(c)) continue;
    const double d = df.distance(c);
    if (!(d < best) || d < min_dist_) continue;
    bool frontier = false;
    for (const auto& o : kN4) {
      const nav::Cell n{c.x + o[0], c.y + o[1]};
      if (g.free(n) && seen.seen(n)) {
        frontier = true;
        break;
      }
    }
    if (!frontier || near_visited(g, state.visited, c, revisit_)) continue;
    best = d;
    pick = c;
  }
  if (!pick) return Decision::stop();
  return Decision::navigate(*pick, "frontier");
}

// --- random walk ------------------------------------------------------------------------------

Decision RandomWalkPolicy::decide(const SearchState& state) {
  Rng& rng = *state.rng;
  const double u = rng.uniform();
  if (u < 0.5) {
    bool moved = false;
    motion_.apply(*state.grid, state.pose, Action::move_ahead, &moved);
    if (moved) return Decision::act(Action::move_ahead);
    return Decision::act(rng.uniform() < 0.5 ? Action::rotate_left : Action::rotate_right);
  }
  return Decision::act(u < 0.75 ? Action::rotate_left : Action::rotate_right);
}

// --- CSG-OS ranking ---------------------------------------------------------------------------

RankingPolicy::RankingPolicy(const ItemScorer* scorer, std::string name, LocalizeOptions options, double revisit_radius)
    : scorer_(scorer), name_(std::move(name)), opts_(std::move(options)), revisit_(revisit_radius) {
  opts_.top_regions = 0;
  opts_.top_items = 0;
}

std::string RankingPolicy::square_tag(const nav::Region& r) {
  return "square:" + std::to_string(r.first.x) + "," + std::to_string(r.first.y);
}

Decision RankingPolicy::decide(const SearchState& state) {
  if (!scorer_) return fallback_.decide(state);
  // The loop appends the objects it sees at the end of the known scene: the localizer gets the
  // new ones, and keeps its likelihoods unless one of them is a graph (stationary) item.
  if (!localizer_ || prepared_for_ != state.known) {
    // Non-owning: the caller keeps the scorer alive for the policy's lifetime.
    localizer_.emplace(std::shared_ptr<const ItemScorer>(std::shared_ptr<const ItemScorer>(), scorer_), nullptr, opts_);
    localizer_->prepare(*state.known, *state.grid);
    prepared_for_ = state.known;
    objects_passed_ = state.known->objects.size();
  } else if (state.known->objects.size() > objects_passed_) {
    Observations seen;
    seen.objects.assign(
        state.known->objects.begin() + static_cast<std::ptrdiff_t>(objects_passed_), state.known->objects.end());
    localizer_->update(seen);
    objects_passed_ = state.known->objects.size();
  }
  last_ = localizer_->localize(*state.target, state.position);
  const nav::Localization& loc = last_->localization;

  std::vector<const nav::Region*> left;
  for (const nav::Region& r : loc.regions) {
    const std::string tag = square_tag(r);
    const Vec2 p = state.grid->cell_center(r.point);
    const bool done = std::any_of(state.visited.begin(), state.visited.end(), [&](const VisitedGoal& v) {
      return v.tag == tag || (v.reached && (state.grid->cell_center(v.cell) - p).norm() <= revisit_);
    });
    if (!done) left.push_back(&r);
  }
  if (left.empty()) return fallback_.decide(state);
  // Eq. 7 over the squares still to visit, so the normalising maxima ignore visited squares.
  double max_w = 0.0, max_d = 0.0;
  for (const nav::Region* r : left) {
    max_w = std::max(max_w, r->weight);
    max_d = std::max(max_d, r->distance);
  }
  const double alpha = opts_.params.hyper.alpha, beta = opts_.params.hyper.beta;
  const nav::Region* best = nullptr;
  double best_cost = std::numeric_limits<double>::infinity();
  for (const nav::Region* r : left) {  // regions are in cost order, so ties keep the first
    const double cost = nav::navigation_cost(r->weight, r->distance, max_w, max_d, alpha, beta);
    if (cost < best_cost - 1e-12) {
      best_cost = cost;
      best = r;
    }
  }
  return Decision::navigate(best->point, square_tag(*best));
}

}  // namespace csg::search
