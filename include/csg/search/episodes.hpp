#pragma once
/// @file search/episodes.hpp
/// Search episodes and their evaluation (method.md §6): which targets and starts, the shortest
/// path ℓ that SPL compares against, SR / SPL, room types, and a trajectory drawing.
///
/// **Targets** of a scene are the categories of its movable objects that are *detectable* from
/// at least one free cell: not inside a closed receptacle, and within the success distance
/// (1.0 m) of a free cell with line of sight (Visibility::detectable_from) — so every episode
/// can be solved. Success is detecting *any* instance of the category.
/// **Starts** are uniformly random free cells (and headings) from which such a cell is
/// reachable and that are not already one of them (ℓ > 0).
/// **ℓ** is the geodesic distance (nav::dijkstra, 8-connected) from the start to the nearest
/// free cell from which an instance is detectable within the success distance; turning is
/// free, so the field of view does not enter it.
/// **SPL** = (1/N) Σ S_i ℓ_i / max(p_i, ℓ_i), p_i the path travelled; SR = (1/N) Σ S_i.
/// Episodes depend only on (scene, seed, options), never on the policy or the thread count.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "csg/nav/grid.hpp"
#include "csg/scene.hpp"
#include "csg/search/loop.hpp"
#include "csg/search/simulator.hpp"

namespace csg::search {

/// "kitchen" (FloorPlan1–30), "living_room" (201–230), "bedroom" (301–330), "bathroom"
/// (401–430), "house" (a ProcTHOR house or any scene with several rooms), else the single
/// room's canonical type, else "other".
std::string room_type_of(const Scene& scene);

/// One episode.
struct Episode {
  std::string scene;
  std::string room_type;
  int index = 0;          ///< within the scene
  std::string target;     ///< category
  std::string target_id;  ///< the instance the target was drawn from
  GridPose start;
  double shortest_path = 0.0;  ///< ℓ, metres
  std::uint64_t seed = 0;      ///< per-episode seed (detector misses, random policy)
};

/// How episodes are drawn.
struct EpisodeOptions {
  int per_scene = 10;
  double success_distance = 1.0;
  int max_start_attempts = 2000;
};

/// Cells (grid indices) from which some instance of `category` is detectable within
/// `max_distance` (free cells only).
std::vector<std::size_t> detection_cells(const Visibility& vis, std::string_view category, double max_distance);

/// ℓ from `start`: the geodesic distance to the nearest of `cells`; nullopt if none is reachable.
std::optional<double> shortest_path_to(
    const nav::OccupancyGrid& grid, nav::Cell start, const std::vector<std::size_t>& cells);

/// The episodes of one scene (see the file comment). Targets cycle through the detectable
/// categories in a seeded random order. Fewer episodes come back when the scene has no
/// detectable target or no valid start.
std::vector<Episode> make_episodes(
    const Scene& scene, const Visibility& vis, const EpisodeOptions& options, std::uint64_t seed);

/// One SPL term: S · ℓ / max(p, ℓ) (1 when S and ℓ = p = 0).
double spl_term(bool success, double shortest, double path) noexcept;

/// SR and SPL of a set of episodes.
struct Metrics {
  std::size_t episodes = 0;
  std::size_t successes = 0;
  double sr = 0.0;
  double spl = 0.0;
};
/// Accumulates (success, ℓ, p) triples.
class MetricsAccumulator {
 public:
  void add(bool success, double shortest, double path) noexcept;
  Metrics result() const noexcept;

 private:
  std::size_t n_ = 0, s_ = 0;
  double spl_sum_ = 0.0;
};

/// An episode's result as one JSON line's object.
nlohmann::ordered_json episode_json(const Episode& e, const std::string& policy, const SearchResult& r);

/// An SVG of one episode: free / inflated / obstacle cells, item footprints, the target
/// instances, goals, start (green) and the trajectory (blue).
std::string trajectory_svg(const Scene& truth, const nav::OccupancyGrid& grid, const Episode& e,
    const std::string& policy, const SearchResult& r);

}  // namespace csg::search
