#pragma once
/// @file text/match_kind.hpp
/// How a name was matched to a knowledge-base category, and how the category relates to the
/// thing the name means (text/resolver.hpp, docs/knowledge-format.md "Resolution").

#include <cstdint>
#include <string_view>

namespace csg::text {

/// How a name was matched to a category.
enum class MatchKind : std::uint8_t {
  category,   ///< the name (or its singular) is a category key
  alias,      ///< ... an alias of a category
  wordnet,    ///< the whole name is a WordNet noun; nearest category by Wu–Palmer similarity
  head_noun,  ///< a head of the phrase matched by name or through WordNet
  embedding,  ///< nearest category name by word-vector cosine
  llm,        ///< an LLM named the category (llm/target.hpp)
  unknown,    ///< nothing matched
};
/// "category", "alias", "wordnet", "head_noun", "embedding", "llm", "unknown".
const char* to_string(MatchKind k) noexcept;
/// Inverse of to_string().
bool parse_match_kind(std::string_view s, MatchKind& out) noexcept;

/// What the matched category is to the thing the name means. Only `same` and `kind_of` let the
/// category stand in for the thing (its pair texts, pair priors and statistics); a `near`
/// category only lends its texts and lists to the thing's own (docs/knowledge-format.md,
/// "The target's own commonsense").
enum class CategoryRelation : std::uint8_t {
  same,     ///< the name is the category: its key, an alias, a plural, a synonym sense
  kind_of,  ///< the thing is a kind of the category (WordNet hypernym chain, a compound's head)
  near,     ///< the nearest category, another thing (WordNet similarity, word vectors)
  none,     ///< no category
};
/// "same", "kind_of", "near", "none".
const char* to_string(CategoryRelation r) noexcept;
/// Inverse of to_string().
bool parse_relation(std::string_view s, CategoryRelation& out) noexcept;

}  // namespace csg::text
