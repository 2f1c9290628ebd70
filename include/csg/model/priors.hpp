#pragma once
/// @file model/priors.hpp
/// Pair priors of CSG-TL (docs/method.md §2.3): for a target category t and an item category i,
/// statistics of the training scenes that a model may use without knowing where the target is —
/// per prior table (a named set of training scenes), the smoothed log-odds that an item of
/// category i is an Eq. 1 link of a target of category t, how many (t, i) trials the table has,
/// and whether it has seen t at all. The tables travel inside the weights file.

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "csg/model/cooccurrence.hpp"

namespace csg::model {

namespace detail {
class PriorCountsReader;
}

/// Prior tables and the feature they give. Immutable after construction; thread-safe to read.
class PriorTables {
 public:
  /// Features per table: [log-odds, log(1 + trials), target seen (0/1)].
  static constexpr int kPerTable = 3;

  struct Table {
    std::string name;          ///< e.g. "ithor", "procthor"
    CooccurrenceTable counts;  ///< keyed by knowledge-base keys
  };

  PriorTables() = default;
  /// `smoothing` a > 0: p = (linked + a·p_t) / (trials + a) with p_t = (linked_t + a·p_all) / (trials_t + a).
  explicit PriorTables(std::vector<Table> tables, double smoothing = 2.0);

  bool empty() const noexcept { return tables_.empty(); }
  std::size_t size() const noexcept { return tables_.size(); }
  const std::vector<Table>& tables() const noexcept { return tables_; }
  double smoothing() const noexcept { return smoothing_; }
  /// P = kPerTable · size().
  int width() const noexcept { return kPerTable * static_cast<int>(tables_.size()); }

  /// Writes width() features of (target key, item key) into `out`. With `exclude` (one entry per
  /// table, each null or a table of counts to subtract), the counts of one's own scene are left
  /// out: how a training graph is featurised so that it sees what an unseen scene would see.
  void features(const std::string& target, const std::string& item, std::span<float> out,
      std::span<const CooccurrenceTable* const> exclude = {}) const;
  /// The same with a back-off (docs/method.md §2.3): per table, the first of `targets` (the
  /// target's own key, then the broader categories it is a kind of) that the table has seen;
  /// its "seen" feature is 1 for the first key, 0.5 for a broader one, 0 for none.
  void features(std::span<const std::string> targets, const std::string& item, std::span<float> out,
      std::span<const CooccurrenceTable* const> exclude = {}) const;

  nlohmann::ordered_json to_json() const;
  /// Inverse of to_json(); Error(parse / invalid) naming `file` and the field under "priors".
  /// `read`: the reader that took the tables' counts while `j` was parsed
  /// (src/model/count_reader.hpp), or null.
  static PriorTables from_json(
      const nlohmann::json& j, const std::string& file, detail::PriorCountsReader* read = nullptr);

 private:
  std::vector<Table> tables_;
  double smoothing_ = 2.0;
};

}  // namespace csg::model
