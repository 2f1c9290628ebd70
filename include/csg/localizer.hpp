#pragma once
/// @file localizer.hpp
/// The robot-facing seam of libcsg: from "scene + robot pose + request" to "goal" in one object
/// (paper Sec. IV; docs/method.md §1–5). A robot stack includes this header only: it brings the
/// errors (csg::Error, csg/error.hpp) and scene loading (io::load_scene for csg-scene JSON,
/// io::load_scenes for every importer's format) with it.
///
///     csg::Localizer loc = csg::Localizer::load("/usr/share/csg");   // model, knowledge, vectors
///     loc.prepare(scene);                                              // graph, grid, scorer state
///     const csg::LocalizeResult r = loc.localize("the mug", robot_xy); // items, regions, goal
///     loc.update({.objects = seen});                                   // during the search
///
/// **Caching.** prepare() builds the scene's Eq. 1 graph, its occupancy grid and a per-scene scorer
/// (SceneScorer: the model workspace). The link likelihoods p_i (Eq. 2) of a target are computed
/// once per *scene state* and reused by every later localize() of the same target: only the
/// Eq. 5–7 part, which depends on the robot position, runs again. The scene state changes when
/// update() adds a stationary item (the graph is rebuilt). A movable object seen becomes a known
/// object and joins the graph as a known movable node; it changes the scene state only
/// for a scorer that reads_known_nodes() (the shipped CSG-TL does: the next localize() scores the
/// grown graph). For a scorer that does not, seeing one keeps the likelihoods, bit for bit.
///
/// **Threads.** A Localizer is not thread-safe; the loaded model and knowledge are immutable and
/// shared, so fork() gives each thread its own Localizer (own scene, own workspace) cheaply.

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "csg/error.hpp"
#include "csg/io/load.hpp"
#include "csg/io/scene_json.hpp"
#include "csg/limits.hpp"
#include "csg/pipeline/localize.hpp"
#include "csg/pipeline/scorer.hpp"
#include "csg/scene.hpp"
#include "csg/shipped.hpp"
#include "csg/text/query.hpp"

namespace csg {

namespace text {
struct KnowledgeBundle;
}

/// The files a Localizer loads. in_share() fills them from an installed share folder
/// (share/csg: models/csg-tl.csgm, vectors/glove-wink-100d-q8.csgv, knowledge/categories.json
/// and knowledge/pairs.json, and a WordNet database found by text::locate_wordnet()).
struct LocalizerFiles {
  std::string model;                   ///< CSG-TL weights (.csgm)
  std::string vectors;                 ///< the word vectors the model was trained with (.csgv)
  std::vector<std::string> knowledge;  ///< knowledge-base files, merged in order (later ones override)
  std::string wordnet;                 ///< WordNet 3.0 folder for names the knowledge base lacks; empty = none
  std::string model_name = "csg-tl";   ///< the scorer's name in outputs
  /// The shipped files under `share_dir`; Error(io) naming the first one that is missing.
  static LocalizerFiles in_share(const std::string& share_dir);
};

/// What the robot perceived since the last update() (SearchLoop's detections, a robot's detector).
struct Observations {
  /// Objects seen, with category, position, role and an id (optional for a movable object:
  /// "<category>#seen<k>" is made up). A box not given (size and centre 0) is put at
  /// `position` (a point detection). New ids are added to the scene; a movable object (new, or
  /// one the scene had, whose entry is kept as it is) is marked known (Object::known) and
  /// becomes a known movable node of the graph; a stationary item the scene already has is
  /// ignored. A new stationary item changes the scene state.
  /// update() checks every object before changing anything: Error(invalid) naming the field
  /// ("observations.objects[2].position") for an empty category, a coordinate or size that is not
  /// finite (a size < 0), a stationary item without an id, a relation without a parent (or the
  /// reverse), an object that is its own parent.
  std::vector<Object> objects;
  /// Ids of graph items the robot checked without finding the target: their likelihood is 0 in
  /// every later localization of this scene (they stay in the ranking, last).
  std::vector<std::string> checked;
};

/// Scene → graph → features → model → Eq. 5 map → Eq. 6 regions → Eq. 7 goal (see the file comment).
class Localizer {
 public:
  /// Localizes with any scorer (CSG-TL, its ablation, a statistical prior). `knowledge` (may be
  /// null) resolves requests in resolve() / localize(string_view).
  Localizer(std::shared_ptr<const ItemScorer> scorer, std::shared_ptr<const text::KnowledgeBundle> knowledge = nullptr,
      LocalizeOptions options = {}, Limits limits = {});
  ~Localizer();
  Localizer(Localizer&&) noexcept;
  Localizer& operator=(Localizer&&) noexcept;

  /// Loads CSG-TL with its knowledge (Error(io / parse / verify) naming the file).
  static Localizer load(const LocalizerFiles& files, const Limits& limits = {});
  /// load(LocalizerFiles::in_share(share_dir)).
  static Localizer load(const std::string& share_dir, const Limits& limits = {});

  /// A Localizer sharing this one's scorer, knowledge, options and limits, with no scene.
  Localizer fork() const;

  /// The options of the next prepare() (edges, grid) and localize() (Eq. 5–7 parameters, top-k,
  /// room-hint factor).
  LocalizeOptions& options() noexcept { return opts_; }
  const LocalizeOptions& options() const noexcept { return opts_; }

  /// Prepares `scene`: its graph (Eq. 1, options().edges), its occupancy grid (options().grid)
  /// and the scorer's per-scene state. Replaces any earlier scene.
  void prepare(Scene scene);
  /// The same with a given grid (the robot's own map; the search loop's grid).
  void prepare(Scene scene, nav::OccupancyGrid grid);
  bool prepared() const noexcept { return prepared_ != nullptr; }
  /// The prepared scene, graph and grid; Error(usage) before prepare().
  const PreparedScene& scene() const;

  /// The request as the model sees it (text::Resolver, text/target.hpp): the category, its
  /// texts, the room hints. Error(usage) without knowledge.
  TargetQuery resolve(std::string_view request) const;

  /// p_i of Eq. 2 for every stationary graph item, in graph order, for the current scene state (computed on
  /// the first call for `target`, then reused; checked items are not zeroed here). The span is
  /// valid until the next prepare() or update(). No allocation once `target` has been scored.
  std::span<const double> likelihoods(const TargetQuery& target);
  /// For a scorer that shares_scene_work() (CSG-TL with a scene_cacheable() model such as
  /// csg-tl-cacheable: 30 targets' model passes ≈ 3× one): scores every target of `targets` not
  /// scored yet in this scene state in one ItemScorer::score_many call, so that likelihoods() /
  /// localize() of each read the cache. Those scores agree with a target scored alone to float
  /// rounding (1e-6 relative), not to the bit. Any other scorer, or fewer than two new targets:
  /// nothing is done, and each target is scored alone when it is asked for.
  void score_targets(std::span<const TargetQuery> targets);
  /// Items ranked by likelihood, the Eq. 5 map, the Eq. 6 regions ranked by the Eq. 7 cost and
  /// the goal. `robot` overrides the scene's robot pose (default: the scene's, else the middle of
  /// the free space). Error(invalid) for a robot far outside the map.
  LocalizeResult localize(const TargetQuery& target, const std::optional<Vec2>& robot = std::nullopt);
  /// localize(resolve(request), robot).
  LocalizeResult localize(std::string_view request, const std::optional<Vec2>& robot = std::nullopt);

  /// Adds what the robot saw (see Observations): seen movable objects become known objects, and
  /// the graph is rebuilt with them as known movable nodes; localize() then uses that graph
  /// (results still rank stationary items only). Error(usage) before prepare().
  void update(const Observations& seen);
  /// Incremented whenever the scene state the likelihoods depend on changes (prepare, a new
  /// stationary item, a new known object for a scorer that reads_known_nodes()).
  std::uint64_t scene_version() const noexcept { return version_; }
  /// How many times the scorer ran since construction (a measure of the cache, for tests).
  std::size_t scorer_calls() const noexcept { return scorer_calls_; }

  const ItemScorer& scorer() const noexcept { return *scorer_; }
  /// The same scorer, shared (for callers that score outside a Localizer: csg-eval, Python).
  const std::shared_ptr<const ItemScorer>& scorer_ptr() const noexcept { return scorer_; }
  /// The knowledge the requests are resolved with; null if none was given.
  const std::shared_ptr<const text::KnowledgeBundle>& knowledge() const noexcept { return knowledge_; }

 private:
  struct Cached;
  // scores_change: the scorer's graph changed (a stationary item, or a scorer reading known nodes).
  void rebuild_graph(bool scores_change);
  void mark_checked();
  const Cached& score_cached(const TargetQuery& target);
  const Cached* find_cached(const TargetQuery& target) const;
  // Checks the scores' count (Error(invalid) naming the scorer) and caches them.
  const Cached& add_cached(TargetQuery target, std::vector<double> p);

  std::shared_ptr<const ItemScorer> scorer_;
  std::shared_ptr<const text::KnowledgeBundle> knowledge_;
  LocalizeOptions opts_;
  Limits limits_;
  std::shared_ptr<Scene> scene_;             // owned, grows with update()
  std::unique_ptr<PreparedScene> prepared_;  // stable address: the SceneScorer refers to its graph
  std::unique_ptr<SceneScorer> session_;
  std::vector<std::unique_ptr<Cached>> cache_;  // one entry per target scored in this scene state
  std::vector<std::string> checked_ids_;        // Observations::checked so far
  std::vector<std::uint8_t> checked_;           // per graph node
  std::vector<double> work_;                    // likelihoods with checked items zeroed
  std::uint64_t version_ = 0;
  std::size_t scorer_calls_ = 0;
};

}  // namespace csg
