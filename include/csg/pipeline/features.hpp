#pragma once
/// @file pipeline/features.hpp
/// Node and edge features of the commonsense scene graph (paper Sec. IV-A): a node is
/// `[x_cat, x_loc, x_usage]`, the sentence encodings of its category name, its location text and
/// its usage text; an edge is `[e_geo, e_fun]`, the encodings of the pair's geometric and
/// functional texts, optionally followed by numeric geometric attributes on scene
/// (stationary–stationary) edges. Texts come from the knowledge base; what happens when one is
/// missing is fixed here and documented in docs/knowledge-format.md ("Fallbacks").

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <nlohmann/json.hpp>

#include "csg/graph.hpp"
#include "csg/model/graph_input.hpp"
#include "csg/model/model.hpp"
#include "csg/text/encoder.hpp"
#include "csg/text/knowledge.hpp"
#include "csg/text/resolver.hpp"

namespace csg {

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

/// The feature configuration; recorded in the weights file so that inference builds the
/// features the model was trained on.
struct FeatureOptions {
  FeatureMode mode = FeatureMode::commonsense;
  EdgeNumeric numeric = EdgeNumeric::geometry;
  /// Every text encoding (unit L2 norm) is multiplied by this, so that feature entries are of
  /// order 1 (√dim makes them unit variance) rather than 1/√dim; it speeds up training.
  float text_scale = 1.0f;

  nlohmann::ordered_json to_json() const;
  /// Inverse of to_json(); Error(parse / invalid) naming `file` and the field.
  static FeatureOptions from_json(const nlohmann::json& j, const std::string& file);
  bool operator==(const FeatureOptions&) const = default;
};

/// A target as the model sees it: a category and its location / usage texts, possibly refined
/// by a free-form request (pipeline/target.hpp).
struct TargetQuery {
  std::string request;   ///< what the user asked ("the cup I left in the living room"), or the category
  std::string category;  ///< knowledge-base key, or the normalised name when the KB lacks it
  std::string location;  ///< location text (the KB's, refined by hints)
  std::string usage;     ///< usage text
  std::vector<std::string> room_hints;  ///< canonical room types named by the request
  text::MatchKind matched_by = text::MatchKind::unknown;  ///< how the category was found
  double confidence = 0;        ///< 1 for a name or alias, the similarity otherwise (text/resolver.hpp)
  bool low_confidence = false;  ///< the match is a guess (confidence below the resolver's bar)
  std::string matched;          ///< the words of the request that matched ("cabinet" of "bottom cabinet")
  std::string sense;            ///< the WordNet sense used, if any ("ramekin.n.02")
  bool known = false;           ///< a knowledge-base category was found
};

/// The query for a plain category name, resolved exactly as csg-localize resolves a request
/// (resolve_target(), pipeline/target.hpp), so that csg-eval and csg-localize feed the model the
/// same inputs for the same (scene, target). The texts are the category's, or the documented
/// fallback (docs/knowledge-format.md, "Fallbacks").
TargetQuery category_target(std::string_view category, const text::Resolver& resolver);
/// The same with a resolver of `kb` alone (no word vectors, no WordNet): names, aliases, head
/// nouns, else the fallback.
TargetQuery category_target(std::string_view category, const text::KnowledgeBase& kb);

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
  /// `base` with the three widths above filled in.
  model::ModelConfig model_config(model::ModelConfig base = {}) const;

  /// The feature row of a stationary item's category.
  Eigen::RowVectorXf node_feature(std::string_view category) const;
  /// The feature row of a target.
  Eigen::RowVectorXf target_feature(const TargetQuery& target) const;

  /// The model input for `target` against the stationary items of `graph`: node rows in graph
  /// order, scene edges as in the graph, one edge-table row per distinct category pair (scene
  /// pairs first, then the target's pairs).
  model::GraphInput build(const SceneGraph& graph, const TargetQuery& target) const;
  /// The scene part only (target fields empty): for model::BasicModel::prepare_scene().
  model::GraphInput build_scene(const SceneGraph& graph) const;
  /// Appends the target's edge-table rows to `scene` (built by build_scene() from `graph`) and
  /// returns the N row indices (target_edge_feature) and fills `target_row`.
  std::vector<std::int32_t> add_target(const SceneGraph& graph, const TargetQuery& target,
                                       model::GraphInput& scene, Eigen::RowVectorXf& target_row) const;

  FeatureStats stats() const;
  const text::KnowledgeBase& knowledge_base() const noexcept { return *kb_; }
  const text::SentenceEncoder& encoder() const noexcept { return *enc_; }

 private:
  struct Cache;
  const text::KnowledgeBase* kb_;
  const text::SentenceEncoder* enc_;
  FeatureOptions opts_;
  std::unique_ptr<Cache> cache_;
};

}  // namespace csg
