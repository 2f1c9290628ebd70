#pragma once
/// @file common/knowledge_report.hpp (csg-knowledge only; not installed)
/// The reports of csg-knowledge (docs/knowledge-format.md): how the categories of data sets
/// resolve (check), the Eq. 1 pair counts with the pairs the knowledge base has (pairs), and one
/// entry or what a name that is no entry falls back to (show). Each comes as text and as JSON.

#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "csg/io/json.hpp"
#include "csg/scene.hpp"
#include "csg/text/coverage.hpp"
#include "csg/text/knowledge.hpp"
#include "csg/text/resolver.hpp"

namespace csg::text {

/// {"category", "matched_by", "confidence", "low_confidence", and "matched", "wordnet_sense",
/// "category_sense", "gloss" where set} of a resolution.
io::ordered_json resolution_json(const Resolution& r);
/// "mug (wordnet, 0.93, via \"cup\", cup.n.01 ~ mug.n.04)" — a resolution on one line.
std::string resolution_text(const Resolution& r);

/// The category names of one data set, each with the role it is resolved as.
struct DatasetNames {
  std::string label;
  std::string source;
  struct Name {
    std::string raw;
    ResolveRole role = ResolveRole::any;
  };
  std::vector<Name> names;
};

/// Scene categories with the roles they occur in: movable only, stationary only, or both (any).
class SceneNames {
 public:
  void add(const Scene& s);
  void merge(const SceneNames& other);
  std::vector<DatasetNames::Name> names() const;

 private:
  std::map<std::string, std::pair<bool, bool>> roles_;  // raw category -> (movable seen, stationary seen)
};

/// Coverage (Eq. 1 texts) and scene category names of one set of scenes: an accumulator that
/// workers fill per input and merge in input order.
struct CheckCounter {
  CheckCounter(const KnowledgeBase& kb, const EdgeRuleOptions& rule, const Limits& limits)
      : coverage(kb, rule, limits) {}
  void add(const Scene& s) {
    coverage.add(s);
    names.add(s);
  }
  void merge(const CheckCounter& o) {
    coverage.merge(o.coverage);
    names.merge(o.names);
  }
  CoverageCounter coverage;
  SceneNames names;
};

/// `csg-knowledge check`: the Eq. 1 text coverage of the scenes and, per data set, how many
/// distinct categories are entries (a key or alias) and how the others fall back (WordNet, head
/// noun, embedding, unknown), plus the row "all" over every data set.
struct CheckReport {
  struct Row {
    std::string label, source;
    std::size_t categories = 0, entry = 0;
    std::map<std::string, std::size_t> by_kind;
    std::vector<std::pair<std::string, Resolution>> fallbacks;
  };
  CoverageReport coverage;
  std::vector<Row> rows;
  Row all{"all", "", 0, 0, {}, {}};
  std::string knowledge;  ///< the knowledge base's source files
  std::string wordnet;    ///< the WordNet folder, empty without one

  /// Resolves the names of every data set with `resolver`.
  static CheckReport make(const CoverageReport& coverage, const std::vector<DatasetNames>& datasets,
      const Resolver& resolver, const std::string& knowledge, const std::string& wordnet);
  /// The report; at most `missing` missing categories and pairs listed (0 = all).
  std::string to_text(std::size_t missing) const;
  io::ordered_json to_json(std::size_t missing) const;
};

/// `csg-knowledge pairs`: the `top` most frequent pairs of `counted` (0 = all), marked with
/// whether `kb` (when not null) has their texts, as a tab-separated table or JSON.
std::string pairs_report(
    const std::vector<PairCount>& counted, std::size_t scenes, std::size_t top, const KnowledgeBase* kb, bool as_json);

/// `csg-knowledge show`: the entry `name` resolves to as `role`, or (not an entry) what every
/// tool makes of it; `wordnet` says whether the resolver has a WordNet database.
std::pair<io::ordered_json, std::string> describe_category(
    const std::string& name, const Resolver& resolver, ResolveRole role, bool wordnet);
/// The same for the pair of `a` and `b`: its texts, or the documented fallback.
std::pair<io::ordered_json, std::string> describe_pair(
    const std::string& a, const std::string& b, const KnowledgeBase& kb);

}  // namespace csg::text
