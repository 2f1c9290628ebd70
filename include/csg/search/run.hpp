#pragma once
/// @file search/run.hpp
/// The episodes of one scene for a set of policies (method.md §6): draw the episodes
/// (make_episodes), run each policy on each from the same start and seed in a Simulator, and
/// return every result. csg-search and the Python module run scenes through this one function,
/// so a scene gives the same episode lines whichever of them runs it.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "csg/limits.hpp"
#include "csg/pipeline/scorer.hpp"
#include "csg/scene.hpp"
#include "csg/search/episodes.hpp"
#include "csg/text/resolver.hpp"

namespace csg::search {

/// A policy by name: "frontier", "random", or a ranking policy (CSG-OS, a statistical prior)
/// over `scorer`, which must then be non-null and outlive the run.
struct PolicySpec {
  std::string name;
  const ItemScorer* scorer = nullptr;
};

/// Options of run_scene_episodes(); the defaults are csg-search's.
struct SceneSearchOptions {
  int per_scene = 20;             ///< episodes drawn per scene
  std::uint64_t seed = 1;         ///< episodes, detector misses and the random walk
  int max_steps = 100;            ///< step limit in a single room
  int max_steps_house = 500;      ///< step limit in a multi-room house (room_type_of() == "house")
  double radius = 0.75;           ///< r of Eq. 5 / 6 (m)
  double miss_probability = 0.0;  ///< per-look probability that a visible object is missed
  double visibility = 1.5;        ///< visibility distance (m)
  double cell_size = 0.05;        ///< occupancy grid cell (m)
  Limits limits;
};

/// One (episode, policy) run.
struct EpisodeRun {
  Episode episode;
  std::string policy;
  SearchResult result;
};

/// Runs every policy on every episode of `truth`, episodes in order and policies in the given
/// order within each. Targets are resolved with `resolver` when given (category_target), else
/// used as the category itself. `on_run`, when given, sees each run with the scene's grid (for
/// drawing). `source` names the scene in errors. Throws Error(usage) for a ranking policy
/// without a scorer; the grid's and scorers' errors as they are.
std::vector<EpisodeRun> run_scene_episodes(
    const Scene& truth, const std::vector<PolicySpec>& policies, const SceneSearchOptions& options,
    const text::Resolver* resolver = nullptr, const std::string& source = {},
    const std::function<void(const EpisodeRun&, const nav::OccupancyGrid&)>& on_run = {});

}  // namespace csg::search
