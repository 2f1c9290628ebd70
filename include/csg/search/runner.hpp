#pragma once
/// @file search/runner.hpp
/// The object-search evaluation behind csg-search (docs/method.md §6): the policies compared
/// (an enum and one factory), the episodes of one scene run with each of them, and the SR / SPL
/// summary per room type (Markdown table and JSON).

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "csg/limits.hpp"
#include "csg/pipeline/localize.hpp"
#include "csg/pipeline/scorer.hpp"
#include "csg/search/episodes.hpp"
#include "csg/search/loop.hpp"
#include "csg/text/resolver.hpp"

namespace csg::search {

/// The policies of csg-search (search/policies.hpp).
enum class PolicyKind : std::uint8_t {
  csg_os,       ///< RankingPolicy with CSG-TL ("csg-os")
  csg_os_nocs,  ///< RankingPolicy with the no-commonsense model ("csg-os-nocs")
  statistical,  ///< RankingPolicy with the co-occurrence prior ("statistical")
  frontier,     ///< FrontierPolicy ("frontier")
  random,       ///< RandomWalkPolicy ("random")
};
/// The name used on the command line and in the outputs ("csg-os", ...).
const char* to_string(PolicyKind kind) noexcept;
/// Inverse of to_string(); nullopt for another name.
std::optional<PolicyKind> parse_policy_kind(std::string_view name) noexcept;
/// Every kind, in the order of the paper's tables.
std::span<const PolicyKind> all_policy_kinds() noexcept;
/// "csg-os,frontier" → {csg_os, frontier} (spaces ignored, empty entries skipped). Error(usage)
/// naming `field` for an unknown name, a name given twice or an empty list.
std::vector<PolicyKind> parse_policy_list(std::string_view list, const std::string& field = "--policies");
/// Whether the kind ranks items with a scorer (the three RankingPolicy kinds).
bool uses_scorer(PolicyKind kind) noexcept;

/// The scorers of the ranking policies; null for a kind that is not run.
struct PolicyScorers {
  std::shared_ptr<const ItemScorer> csg_os, csg_os_nocs, statistical;
  /// The scorer of `kind`; null for frontier and random.
  const ItemScorer* of(PolicyKind kind) const noexcept;
};

/// A fresh policy of `kind` for one episode: RankingPolicy over `scorers.of(kind)` with `ranking`
/// (Eq. 5–7 parameters), FrontierPolicy, or RandomWalkPolicy with `motion`. Error(usage) when a
/// ranking kind has no scorer.
std::unique_ptr<Policy> make_policy(
    PolicyKind kind, const PolicyScorers& scorers, const LocalizeOptions& ranking, const MotionModel& motion = {});

/// How csg-search runs the episodes of a scene.
struct RunOptions {
  int per_scene = 20;             ///< episodes drawn per scene
  std::uint64_t seed = 1;         ///< of episodes, detector misses and the random walk
  int max_steps = 100;            ///< step limit in a single room
  int max_steps_house = 500;      ///< step limit in a multi-room house (room_type_of() == "house")
  double radius = 0.75;           ///< r of Eq. 5 / 6 (m)
  double miss_probability = 0.0;  ///< per-look probability that the simulator misses a visible object
  double visibility = 1.5;        ///< m
  double cell_size = 0.05;        ///< occupancy grid cell (m)
  Limits limits;
};

/// Which episode's trajectory to draw (trajectory_svg()).
struct DrawRequest {
  bool scene = false;  ///< draw in this scene
  int episode = 0;     ///< index within the scene
  PolicyKind policy = PolicyKind::csg_os;
};

/// One (episode, policy) outcome, for the summary.
struct EpisodeRow {
  std::string room_type;
  PolicyKind policy = PolicyKind::csg_os;
  bool success = false;
  double shortest = 0.0;  ///< ℓ (m)
  double path = 0.0;      ///< p (m)
};

/// The episodes of one scene run with every policy.
struct SceneRun {
  std::string jsonl;             ///< one episode_json() line per (episode, policy), episodes first
  std::vector<EpisodeRow> rows;  ///< in the same order
  std::string svg;               ///< the requested drawing, if it is in this scene
  std::size_t episodes = 0;
};

/// Draws the episodes of `truth` (make_episodes(), seeded by `options.seed`) and runs each with a
/// fresh policy of every kind in `policies` on the robot's known map (known_map()). Targets are
/// resolved with `resolver` like csg-eval's (category_target()); without one the category name
/// is used as it is. `file` names the input in errors. Depends only on the inputs, never on the
/// thread that runs it.
SceneRun run_scene_episodes(const Scene& truth, const std::vector<PolicyKind>& policies, const PolicyScorers& scorers,
    const text::Resolver* resolver, const RunOptions& options, const DrawRequest& draw = {},
    const std::string& file = {});

/// The rows of episode files that csg-search --out wrote (for instance the --shard runs of one
/// search), in file order; `policies` receives the policies in order of first appearance. ℓ and p
/// come from the lines' shortest_path_length and path_length (rounded to 0.1 mm there), so a merged
/// table equals the single run's except where a printed percentage sits on a rounding boundary.
/// Error(parse) names file:line and the field of a line that is not an episode line.
std::vector<EpisodeRow> read_episode_rows(
    const std::vector<std::string>& files, std::vector<PolicyKind>& policies, const Limits& limits = {});

/// The room type of the summary's total row; no scene or episode line may have it (a room type
/// "all" made two "all" rows).
inline constexpr const char* kAllRoomTypes = "all";

/// SR and SPL (episodes.hpp) per room type and policy. Room types are printed with control
/// characters as \xNN and '|' escaped (markdown()); add() refuses the room type "all" (Error(invalid)).
class SearchSummary {
 public:
  explicit SearchSummary(std::vector<PolicyKind> policies);
  void add(const EpisodeRow& row);
  /// The room types seen, the paper's first (kitchen, living_room, bedroom, bathroom, house), then
  /// the others in the order they came, then "all"; empty when no row was added.
  std::vector<std::string> room_types() const;
  /// The metrics of one cell ("all" = every room type).
  Metrics metrics(const std::string& room_type, PolicyKind policy) const;
  /// The table csg-search prints: a row per room type, SR % and SPL % per policy (one decimal).
  std::string markdown() const;
  /// {"format": "csg-search-summary", "version": 1, "policies": [...], "rows": [{"room_type",
  /// "episodes", "policies": {name: {"episodes", "successes", "sr", "spl"}}}]}.
  nlohmann::ordered_json to_json() const;

 private:
  std::vector<PolicyKind> policies_;
  std::map<std::pair<std::string, PolicyKind>, MetricsAccumulator> cells_;
  std::vector<std::string> seen_;
};

}  // namespace csg::search
