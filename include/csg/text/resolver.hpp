#pragma once
/// @file text/resolver.hpp
/// The one resolver from a name ("pressure cooker", "CoffeeMug", "bottom cabinet") to a
/// knowledge-base category, with the texts the model then sees. Every tool and the library API
/// resolve through it (text/target.hpp adds free-form requests on top), so csg-eval,
/// csg-localize, csg-search and csg-knowledge always agree. docs/knowledge-format.md
/// ("Resolution") states the rules; in order:
///
///  1. **category / alias**: the normalised name, or its singular (-s, -es, -ies, WordNet's
///     irregular plurals), is a key or an alias — any role, since the name says what it is;
///  2. **wordnet**: the whole name is a WordNet noun (collocations with spaces, '_' or '-'); its
///     senses, most frequent first, are compared by Wu–Palmer similarity with the senses of
///     every eligible category; the best one at or above the acceptance threshold (0.8) wins, a
///     later sense paying 0.02 per rank; equal similarities go to the category whose texts share
///     more words with the sense's gloss;
///  3. **head_noun**: "X of / for / with Y" resolves as X, and otherwise the phrase's last words
///     ("cabinet" of "bottom cabinet", "pressure cooker" of "red pressure cooker") resolve by
///     steps 1–2, longest first;
///  4. **embedding**: the eligible category name nearest by word-vector cosine, if it reaches
///     0.6 (flagged low_confidence when a category the role rules out is nearer);
///  5. **unknown**: nothing matched — also when WordNet knows the name but none of its senses is
///     a physical thing (an abstraction such as "happiness" is never forced onto a category).
///
/// Eligible: a movable target is never mapped by steps 2–4 to a stationary-only category (a
/// stationary item never to a movable-only one); steps 1 and 3's exact names may, because the
/// name itself names the category. A result below 0.5 confidence is flagged low_confidence.
/// WordNet and the encoder are optional: without them their steps are skipped.

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "csg/text/encoder.hpp"
#include "csg/text/knowledge.hpp"
#include "csg/text/match_kind.hpp"
#include "csg/text/query.hpp"
#include "csg/text/wordnet.hpp"

namespace csg::text {

/// What the thing being resolved is: it restricts the similarity steps (2–4).
enum class ResolveRole : std::uint8_t {
  movable,     ///< a search target: never a stationary-only category by similarity
  stationary,  ///< a scene item: never a movable-only category by similarity
  any,         ///< no restriction
};

/// The result of Resolver::resolve().
struct Resolution {
  std::string name;  ///< the normalised input
  MatchKind kind = MatchKind::unknown;
  CategoryRelation relation = CategoryRelation::none;  ///< what `entry` is to the thing
  const CategoryKnowledge* entry = nullptr;            ///< the matched category, or nullptr when unknown
  /// entry->key when it stands in for the thing (relation same or kind_of), else `name`
  std::string category;
  std::string matched;                    ///< the words that matched ("cabinet" of "bottom cabinet")
  double confidence = 0;                  ///< 1 for a name, the similarity for wordnet / embedding
  bool low_confidence = false;            ///< confidence below ResolverOptions::low_confidence
  std::string sense;                      ///< WordNet sense of `matched` when WordNet was used ("ramekin.n.02")
  std::string category_sense;             ///< the category's sense it was closest to ("dish.n.01")
  std::string gloss;                      ///< the WordNet definition of `sense` (or of the name's first sense)
  std::string location;                   ///< location text for the model (docs/knowledge-format.md, "Fallbacks")
  std::string usage;                      ///< usage text for the model
  std::vector<WeightedName> rooms;        ///< room kinds where it usually is (the entry's, inherited or lent)
  std::vector<WeightedName> receptacles;  ///< knowledge-base keys of what it usually rests on / in
  bool described = false;                 ///< it has texts of its own: an entry, a gloss or known words

  /// A category stands in for the thing (relation same or kind_of).
  bool known() const noexcept { return entry != nullptr && relation != CategoryRelation::near; }
};

/// Thresholds of the resolver (defaults as documented above).
struct ResolverOptions {
  double wordnet_threshold = 0.8;       ///< least Wu–Palmer similarity accepted in step 2
  double sense_penalty = 0.02;          ///< subtracted per sense rank (sense 1: 0, sense 2: 0.02, ...)
  double head_bonus = 0.05;             ///< added for the category a compound's last word names ("salad bowl": bowl)
  double head_wordnet_threshold = 0.9;  ///< least Wu–Palmer similarity for a one-word head (step 3) through WordNet
  double kind_of_bonus = 0.05;          ///< added for a category on the name's hypernym path (it is a kind of it)
  double head_noun_factor = 0.75;       ///< confidence of a head-noun match: this × its own confidence
  double embedding_min = 0.6;           ///< least cosine accepted in step 4
  double low_confidence = 0.5;          ///< below this a match is flagged low_confidence
  bool use_wordnet = true;              ///< steps that need WordNet (when one is given)
  bool use_embedding = true;            ///< step 4 (when an encoder is given)
};

/// Resolves names against one knowledge base (which must outlive the resolver). Immutable after
/// construction apart from a lazily built, internally synchronised index: safe to share
/// between threads.
class Resolver {
 public:
  /// `encoder` (may be null) enables step 4, `wordnet` (may be null) steps 2 and 3's WordNet
  /// part; both must outlive the resolver.
  explicit Resolver(const KnowledgeBase& kb, const SentenceEncoder* encoder = nullptr,
      std::shared_ptr<const WordNet> wordnet = nullptr, ResolverOptions options = {});
  ~Resolver();
  Resolver(const Resolver&) = delete;
  Resolver& operator=(const Resolver&) = delete;

  /// Resolves `name` (any spelling: "CoffeeMug", "pressure_cooker"). Throws Error(invalid)
  /// naming the knowledge base when a category's `wordnet` field names a sense that the
  /// WordNet database does not have (checked on the first use of WordNet).
  Resolution resolve(std::string_view name, ResolveRole role = ResolveRole::movable) const;

  /// The WordNet senses a category stands for (its `wordnet` field, else the automatic choice),
  /// as sense names; empty without WordNet.
  std::vector<std::string> category_senses(const CategoryKnowledge& c) const;

  const KnowledgeBase& knowledge_base() const noexcept { return *kb_; }
  const SentenceEncoder* encoder() const noexcept { return encoder_; }
  const WordNet* wordnet() const noexcept { return wordnet_.get(); }
  const ResolverOptions& options() const noexcept { return opts_; }

 private:
  struct Index;
  struct Match;
  const Index& index() const;
  std::optional<Match> exact(const std::string& name) const;
  std::optional<Match> by_wordnet(const std::string& phrase, ResolveRole role) const;
  std::optional<Match> by_head(const std::vector<std::string>& words, ResolveRole role) const;
  std::optional<Match> by_embedding(const std::string& phrase, ResolveRole role) const;
  void finish(Resolution& r) const;

  const KnowledgeBase* kb_;
  const SentenceEncoder* encoder_;
  std::shared_ptr<const WordNet> wordnet_;
  ResolverOptions opts_;
  mutable std::once_flag once_;
  mutable std::unique_ptr<Index> index_;
};

}  // namespace csg::text
