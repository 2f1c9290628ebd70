#pragma once
/// @file model/cooccurrence.hpp
/// Pair statistics of training scenes: the co-occurrence counts behind CSG-TL's pair priors
/// (model/priors.hpp) and the statistical baselines (eval/statistical.hpp), and ProcTHOR's
/// receptacle prior; a likelihood per (target category, item category) that ignores the layout.
///
///  - Co-occurrence: p(linked | target category, item category) counted on training scenes. For
///    every movable object t and every stationary item i of its scene, the pair is one trial and
///    it is linked when GT[t, i] of Eq. (1) is set. A pair never seen in training scores the
///    target category's marginal link rate (linked / trials over all its items); a target category
///    never seen scores the overall marginal rate (or 0 with Unseen::zero). Saved as
///    "csg-cooccurrence" v1 (docs/eval.md).
///  - Receptacle prior: ProcTHOR's receptacles.json (receptacle type -> object types placed on /
///    in it, with counts). An item whose type lists the target type scores 0.5 + 0.5·c / c_max,
///    c the count of that (receptacle, object) pair and c_max the target type's largest count over
///    all receptacle types, so every listed receptacle is predicted linked (p >= 0.5) and the
///    usual ones rank first; any other item scores 0.
/// Category names are compared after text::normalize_name().

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "csg/edge_rule.hpp"
#include "csg/limits.hpp"
#include "csg/scene.hpp"

namespace csg::model {

namespace detail {
class TargetCountsReader;
}

inline constexpr const char* kCooccurrenceFormat = "csg-cooccurrence";
inline constexpr int kCooccurrenceVersion = 1;

/// Trials and links of one (target category, item category) pair.
struct PairCount {
  std::uint64_t linked = 0;
  std::uint64_t total = 0;
};

/// Counts per target category (normalised name).
struct TargetCounts {
  PairCount all;                           ///< over every item of the target's scenes
  std::map<std::string, PairCount> items;  ///< per item category
};

/// What an unseen pair scores.
enum class Unseen : std::uint8_t {
  marginal,  ///< the target category's marginal link rate (overall rate for an unseen target)
  zero,      ///< 0
};
const char* to_string(Unseen u) noexcept;
bool parse_unseen(std::string_view s, Unseen& out) noexcept;

/// Category co-occurrence counts (the data behind the co-occurrence baseline).
class CooccurrenceTable {
 public:
  /// Adds one scene: builds its graph with `opts` and counts every (movable, stationary) pair.
  void add_scene(const Scene& scene, const EdgeRuleOptions& opts = {}, const Limits& limits = {});
  /// The same with the scene's graph already built and the categories mapped to table keys by
  /// `key` (e.g. knowledge-base keys), which must return normalised names. With `count_target`,
  /// only the targets whose key it accepts are counted (categories held out from training).
  void add_scene(const Scene& scene, const SceneGraph& graph, const EdgeRuleOptions& opts,
      const std::function<std::string(std::string_view)>& key,
      const std::function<bool(std::string_view)>& count_target = {});
  /// Adds one pair observation directly (names are normalised here).
  void add(std::string_view target_category, std::string_view item_category, bool linked);
  /// Adds every count of `other`.
  void merge(const CooccurrenceTable& other);

  const std::map<std::string, TargetCounts>& targets() const noexcept { return targets_; }
  /// The counts of a target category (normalised name), or nullptr.
  const TargetCounts* find_target(const std::string& normalized) const;
  /// The counts of a (target, item) pair (normalised names), or nullptr.
  const PairCount* find_pair(const std::string& target, const std::string& item) const;
  const PairCount& overall() const noexcept { return overall_; }
  std::size_t scenes() const noexcept { return scenes_; }
  const EdgeRuleOptions& edge_rule() const noexcept { return rule_; }
  void set_edge_rule(const EdgeRuleOptions& r) noexcept { rule_ = r; }

  /// p(linked | target, item) as described in the file comment.
  double probability(
      std::string_view target_category, std::string_view item_category, Unseen unseen = Unseen::marginal) const;

  /// The "csg-cooccurrence" v1 document (sorted keys: deterministic).
  std::string to_json() const;
  /// to_json() written atomically.
  void save(const std::string& path) const;
  /// Reads a document; Error(io / parse / version / invalid / limit) naming `path` and the field
  /// (e.g. "targets.mug.items.table: linked 5 exceeds total 3").
  static CooccurrenceTable load(const std::string& path, const Limits& limits = {});
  static CooccurrenceTable parse(std::string_view json_text, const std::string& file, const Limits& limits = {});
  /// parse() of a document already parsed (e.g. a table inside a weights file's features).
  /// `read`: the reader that took the document's "targets" object while it was parsed (that
  /// object is then empty in `doc`; src/model/count_reader.hpp), or null.
  static CooccurrenceTable from_json(const nlohmann::json& doc, const std::string& file, const Limits& limits = {},
      detail::TargetCountsReader* read = nullptr);

 private:
  std::map<std::string, TargetCounts> targets_;
  PairCount overall_;
  std::size_t scenes_ = 0;
  EdgeRuleOptions rule_;
};

/// ProcTHOR's receptacle prior: per object type (normalised), the receptacle types holding it
/// and how often.
class ReceptaclePrior {
 public:
  /// Reads receptacles.json ({receptacle type: {object type: {"count": n, "p": x}}}).
  static ReceptaclePrior load(const std::string& path, const Limits& limits = {});
  static ReceptaclePrior parse(std::string_view json_text, const std::string& file, const Limits& limits = {});
  /// Adds one (receptacle, object, count) entry (names normalised here; counts add up).
  void add(std::string_view receptacle, std::string_view object, std::uint64_t count);
  /// 0.5 + 0.5·c / c_max for a listed receptacle, else 0 (file comment).
  double probability(std::string_view target_category, std::string_view item_category) const;
  std::size_t num_object_types() const noexcept { return objects_.size(); }
  /// True if some receptacle lists the object type (normalised name).
  bool has_object(const std::string& normalized) const { return objects_.count(normalized) > 0; }

 private:
  struct Entry {
    std::map<std::string, std::uint64_t> receptacles;
    std::uint64_t max_count = 0;
  };
  std::map<std::string, Entry> objects_;
};

}  // namespace csg::model
