#pragma once
/// @file model/features.hpp
/// Node and edge features of the commonsense scene graph (paper Sec. IV-A): a node is
/// `[x_cat, x_loc, x_usage]`, the sentence encodings of its category name, its location text and
/// its usage text; an edge is `[e_geo, e_fun]`, the encodings of the pair's geometric and
/// functional texts, optionally followed by numeric geometric attributes on scene
/// (stationary–stationary) edges. Texts come from the knowledge base; what happens when one is
/// missing is fixed here and documented in docs/knowledge-format.md ("Fallbacks").

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "csg/graph.hpp"
#include "csg/limits.hpp"
#include "csg/model/graph_input.hpp"
#include "csg/model/model.hpp"
#include "csg/model/priors.hpp"
#include "csg/scene.hpp"
#include "csg/text/encoder.hpp"
#include "csg/text/knowledge.hpp"
#include "csg/text/query.hpp"
#include "csg/text/resolver.hpp"

namespace csg::model {

/// What the features carry.
enum class FeatureMode : std::uint8_t {
  commonsense,    ///< [x_cat, x_loc, x_usage] and [e_geo, e_fun] (the paper's CSG)
  category_only,  ///< the "no commonsense" ablation: x = [x_cat], e = [x_cat(a), x_cat(b)]
};
const char* to_string(FeatureMode m) noexcept;
bool parse_feature_mode(std::string_view s, FeatureMode& out) noexcept;

/// Numeric geometric attributes appended to scene edges (never to target edges, which must
/// not reveal where the target is: method.md §2).
enum class EdgeNumeric : std::uint8_t {
  none,      ///< G = 0
  geometry,  ///< G = 4: [distance (m), dz (m), on (+1 src on dst, -1 dst on src), in (+1 / -1)]
};
const char* to_string(EdgeNumeric m) noexcept;
bool parse_edge_numeric(std::string_view s, EdgeNumeric& out) noexcept;

/// Map attributes of each stationary item (GraphInput::node_attributes; never of the target).
enum class NodeAttributes : std::uint8_t {
  none,       ///< A = 0
  map,        ///< A = 11: log box size x, y, z (m); top and bottom height (m); log footprint area (m²);
              ///< openable; room type one-hot (kitchen, living_room, bedroom, bathroom)
  map_rooms,  ///< A = 26: the same seven, then the room kind one-hot over room_kinds() (19)
};
const char* to_string(NodeAttributes a) noexcept;
bool parse_node_attributes(std::string_view s, NodeAttributes& out) noexcept;
inline constexpr int kMapAttributes = 11;
/// A of each NodeAttributes mode.
int attribute_count(NodeAttributes a) noexcept;

/// Knowledge-match features of each (target, item) pair (docs/method.md §2.4), appended to the
/// pair priors: how well the item's category and room fit the target's receptacle and room lists.
enum class KnowledgeMatch : std::uint8_t {
  none,   ///< K = 0
  lists,  ///< K = 6: [receptacle named, item is a kind of a named receptacle, related (a common
          ///< broader category), name similarity to a named receptacle, room named, receptacle x room]
};
const char* to_string(KnowledgeMatch k) noexcept;
bool parse_knowledge_match(std::string_view s, KnowledgeMatch& out) noexcept;
inline constexpr int kKnowledgeMatchFeatures = 6;

/// Context features of each (target, item) pair from the known movable objects linked to the item
/// (docs/method.md §1.1), appended after the knowledge-match features when
/// FeatureOptions::known_nodes is set. With s_j = max(0, cosine) of the target's and known object
/// j's names: [max s_j over the j linked to the item, 1 if one of them is of the target's own
/// category, ln(1 + their number)]. Zero for an item no known object is linked to, and on the
/// known nodes' own rows.
inline constexpr int kContextFeatures = 3;

/// The feature configuration; recorded in the weights file so that inference builds the
/// features the model was trained on.
struct FeatureOptions {
  FeatureMode mode = FeatureMode::commonsense;
  EdgeNumeric numeric = EdgeNumeric::geometry;
  /// Every text encoding (unit L2 norm) is multiplied by this, so that feature entries are of
  /// order 1 (√dim makes them unit variance) rather than 1/√dim; it speeds up training.
  float text_scale = 1.0f;
  NodeAttributes attributes = NodeAttributes::none;
  /// Standardisation of the raw attributes, (a − mean) / scale, measured on the training scenes
  /// (FeatureBuilder::attribute_statistics); empty = identity.
  std::vector<float> attribute_mean, attribute_scale;
  /// Pair priors (GraphInput::pair_priors); null = none.
  std::shared_ptr<const PriorTables> priors;
  /// Knowledge-match features, the last K columns of GraphInput::pair_priors.
  KnowledgeMatch knowledge = KnowledgeMatch::none;
  /// Known movable objects are graph nodes (docs/method.md §1.1): each node's attributes end
  /// with a node-type column (1 for a known movable object, 0 for a stationary item; never
  /// standardised), and the pair features end with the kContextFeatures context columns. Off:
  /// a model that reads the stationary items only.
  bool known_nodes = false;

  nlohmann::ordered_json to_json() const;
  /// Inverse of to_json(); Error(parse / invalid) naming `file` and the field. `read`: as in
  /// PriorTables::from_json().
  static FeatureOptions from_json(
      const nlohmann::json& j, const std::string& file, detail::PriorCountsReader* read = nullptr);
  /// from_json() of JSON text (LoadedModel::features_json); Error(parse) naming `file` for bad JSON.
  /// `document`, if given, receives the parsed text without its count tables (the metadata a
  /// weights file keeps beside the options: "vectors", "training", ...).
  static FeatureOptions parse(std::string_view json_text, const std::string& file, const Limits& limits = {},
      nlohmann::json* document = nullptr);
};

/// How many features fell back, for reports (csg-knowledge check, csg-eval).
struct FeatureStats {
  std::size_t nodes = 0, nodes_fallback = 0;
  std::size_t pairs = 0, pairs_fallback = 0;  ///< distinct category pairs encoded
};

/// Builds model inputs from scene graphs. Encodings of categories and pairs are computed once
/// and cached; the builder is safe to use from several threads.
class FeatureBuilder {
 public:
  /// `kb` and `encoder` must outlive the builder.
  FeatureBuilder(const text::KnowledgeBase& kb, const text::SentenceEncoder& encoder, FeatureOptions opts = {});
  ~FeatureBuilder();

  const FeatureOptions& options() const noexcept { return opts_; }
  /// F: 3·dim (commonsense) or dim (category_only).
  int node_width() const noexcept;
  /// D_text: 2·dim.
  int edge_text_width() const noexcept;
  /// G: 0 or 4.
  int edge_numeric_width() const noexcept;
  /// A: attribute_count() of the mode (0, kMapAttributes or 26), plus the node-type column
  /// with known_nodes.
  int attribute_width() const noexcept;
  /// The prior tables' width (0 without priors).
  int prior_width() const noexcept;
  /// K: the knowledge-match features' width (0 or kKnowledgeMatchFeatures).
  int knowledge_width() const noexcept;
  /// C: the context features' width (kContextFeatures with known_nodes, else 0).
  int context_width() const noexcept { return opts_.known_nodes ? kContextFeatures : 0; }
  /// P of the model: prior_width() + knowledge_width() + context_width() (the pair_priors columns;
  /// the model's knowledge_features are the last K + C).
  int pair_width() const noexcept { return prior_width() + knowledge_width() + context_width(); }
  /// `base` with the five widths above filled in.
  model::ModelConfig model_config(model::ModelConfig base = {}) const;

  /// The key a category has in the knowledge base and the prior tables: its knowledge-base key,
  /// or its normalised name when the knowledge base lacks it.
  std::string category_key(std::string_view category) const;
  /// The feature row of a stationary item's category.
  Eigen::RowVectorXf node_feature(std::string_view category) const;
  /// The feature row of a target.
  Eigen::RowVectorXf target_feature(const TargetQuery& target) const;

  /// The raw (unstandardised) map attributes of a stationary item of `scene` (mode `map`).
  static std::array<float, kMapAttributes> raw_attributes(const Scene& scene, const Object& item);
  /// The raw map attributes of `mode` (attribute_count(mode) values).
  static std::vector<float> raw_attributes(const Scene& scene, const Object& item, NodeAttributes mode);
  /// Mean and scale (standard deviation, at least 1e-3) of the raw attributes over every
  /// stationary item of `scenes`.
  static std::pair<std::vector<float>, std::vector<float>> attribute_statistics(
      const std::vector<Scene>& scenes, NodeAttributes mode = NodeAttributes::map);

  /// Names a resolver for items whose category the knowledge base lacks: such an item then gets
  /// the texts and lists of its resolution as a stationary thing (docs/knowledge-format.md,
  /// "The target's own commonsense"), and x_cat of its own name. Null (the default): its
  /// normalised name for every text. The resolver must outlive the builder.
  void set_resolver(const text::Resolver* resolver) noexcept { resolver_ = resolver; }

  /// The knowledge-match features (kKnowledgeMatchFeatures values) of `target` against an item
  /// of category `item_category` in a room of kind `room_kind` (csg/room_kind.hpp; empty when
  /// unknown). docs/method.md §2.4.
  std::array<float, kKnowledgeMatchFeatures> knowledge_match(
      const TargetQuery& target, std::string_view item_category, std::string_view room_kind) const;

  /// `t`, the target part of `target` (add_target() with `exclude`), as a target whose category is
  /// not known (category dropout in training, docs/method.md §4.4): its x_cat is zero and its
  /// prior columns are those of a category the tables never saw (backing off to the broader
  /// categories `target` is a kind of, as add_target() does for one); texts, pair texts and
  /// knowledge-match features stay.
  model::TargetInput blur(model::TargetInput t, const SceneGraph& graph, const TargetQuery& target,
      std::span<const CooccurrenceTable* const> exclude = {}) const;

  /// The model input for `target` against the nodes of `graph` (built from `scene`; known movable
  /// nodes only with known_nodes, Error(invalid) otherwise): node rows in graph order, scene edges as in the graph, one
  /// edge-table row per distinct category pair (scene pairs first, then the target's pairs). `exclude`: see
  /// add_target().
  model::GraphInput build(const Scene& scene, const SceneGraph& graph, const TargetQuery& target,
      std::span<const CooccurrenceTable* const> exclude = {}) const;
  /// The scene part only (target fields empty): for model::BasicModel::prepare_scene().
  model::GraphInput build_scene(const Scene& scene, const SceneGraph& graph) const;
  /// The target part against `scene_in` (built by build_scene() from `graph`): appends the
  /// target's edge-table rows to `scene_in` and returns the target row, its N edge rows and its
  /// pair priors. `exclude` (one entry per prior table, each null or counts to subtract) leaves a
  /// training scene's own counts out of its priors (PriorTables::features).
  model::TargetInput add_target(const SceneGraph& graph, const TargetQuery& target, model::GraphInput& scene_in,
      std::span<const CooccurrenceTable* const> exclude = {}) const;

  FeatureStats stats() const;
  const text::KnowledgeBase& knowledge_base() const noexcept { return *kb_; }
  const text::SentenceEncoder& encoder() const noexcept { return *enc_; }

 private:
  struct Cache;
  const text::KnowledgeBase* kb_;
  const text::SentenceEncoder* enc_;
  const text::Resolver* resolver_ = nullptr;
  FeatureOptions opts_;
  std::unique_ptr<Cache> cache_;
};

}  // namespace csg::model
