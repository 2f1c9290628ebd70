#pragma once
/// @file search/policies.hpp
/// The search policies compared in csg-search, all driving the same loop (search/loop.hpp):
///  - RankingPolicy: CSG-OS (method.md §5–6). Scores the known scene's items with an ItemScorer
///    (CSG-TL → "csg-os", the no-commonsense model → "csg-os-nocs", the statistical prior →
///    "statistical") through a csg::Localizer (csg/localizer.hpp), builds the Eq. 5 map and
///    Eq. 6 squares, drops the squares already visited (or found unreachable, or within 1 m of a
///    place where the robot looked around), recomputes Eq. 7 over the rest and goes to the
///    cheapest one's candidate point, then looks around. Re-localizes at every decision from the
///    robot's new position; the objects the loop adds to the known scene are passed to
///    Localizer::update() (they become known movable nodes of its graph, which the shipped CSG-TL
///    models read as context), and the items are scored once per scene state (again after
///    every update that adds an object the scorer reads). When every square with W_R > 0 has been visited it falls
///    back to frontier exploration (below).
///  - FrontierPolicy: greedy nearest-frontier exploration: look around at the start, then go to
///    the nearest (path length) free, unseen cell next to a seen free cell, skipping cells within
///    `revisit_radius` of earlier goals, and look around; stops when no frontier is left.
///  - RandomWalkPolicy: each step MoveAhead with probability ½ (a RotateLeft / RotateRight
///    instead when the map says the move is blocked), else RotateLeft or RotateRight with ¼ each.

#include <memory>
#include <optional>
#include <string>

#include "csg/localizer.hpp"
#include "csg/pipeline/localize.hpp"
#include "csg/pipeline/scorer.hpp"
#include "csg/search/loop.hpp"

namespace csg::search {

/// Greedy nearest-frontier exploration.
class FrontierPolicy final : public Policy {
 public:
  explicit FrontierPolicy(double revisit_radius = 0.5, double min_distance = 0.3)
      : revisit_(revisit_radius), min_dist_(min_distance) {}
  std::string name() const override { return "frontier"; }
  Decision decide(const SearchState& state) override;

 private:
  double revisit_, min_dist_;
};

/// Random walk.
class RandomWalkPolicy final : public Policy {
 public:
  explicit RandomWalkPolicy(MotionModel motion = {}) : motion_(motion) {}
  std::string name() const override { return "random"; }
  Decision decide(const SearchState& state) override;

 private:
  MotionModel motion_;
};

/// CSG-OS ranking with any ItemScorer (see the file comment).
class RankingPolicy final : public Policy {
 public:
  /// `scorer` must outlive the policy. `options.top_regions` is ignored (all regions are used).
  /// Squares whose candidate point lies within `revisit_radius` of a goal the robot reached (and
  /// looked around at) count as visited too: that look covered them.
  RankingPolicy(const ItemScorer* scorer, std::string name, LocalizeOptions options, double revisit_radius = 1.0);
  std::string name() const override { return name_; }
  Decision decide(const SearchState& state) override;

  /// The tag of an Eq. 6 square ("square:<ix>,<iy>" of its lower-left cell).
  static std::string square_tag(const nav::Region& r);
  /// The last localization (for drawings and tests); nullopt before the first decision.
  const std::optional<LocalizeResult>& last() const noexcept { return last_; }
  /// The localizer of the episode (null before the first decision).
  const Localizer* localizer() const noexcept { return localizer_ ? &*localizer_ : nullptr; }

 private:
  const ItemScorer* scorer_;
  std::string name_;
  LocalizeOptions opts_;
  double revisit_;
  const Scene* prepared_for_ = nullptr;  // the loop's known scene the localizer was prepared from
  std::size_t objects_passed_ = 0;       // its objects the localizer has
  std::optional<Localizer> localizer_;
  std::optional<LocalizeResult> last_;
  FrontierPolicy fallback_;
};

}  // namespace csg::search
