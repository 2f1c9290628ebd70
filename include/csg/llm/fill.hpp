#pragma once
/// @file llm/fill.hpp
/// Filling the knowledge base with an LLM (`csg-knowledge fill`, docs/knowledge-format.md): the
/// categories the scenes have and the knowledge base lacks, and the most frequent Eq. 1 pairs
/// without pair texts, asked one by one (through the reply cache) and merged in.

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "csg/llm/client.hpp"
#include "csg/text/coverage.hpp"
#include "csg/text/knowledge.hpp"

namespace csg::llm {

/// What a fill would ask for.
struct FillPlan {
  std::vector<std::string> categories;                     ///< pair endpoints `kb` lacks, in count order
  std::vector<std::pair<std::string, std::string>> pairs;  ///< of the `top` most frequent, those without texts
  /// "category\tNAME" and "pair\tA\tB" lines and "# would ask N categories and M pairs" (--dry-run).
  std::string to_text() const;
};

/// The plan for the pairs `counted` (most frequent first, text::PairCounter::result()).
FillPlan plan_fill(const text::KnowledgeBase& kb, const std::vector<text::PairCount>& counted, std::size_t top);

/// How a fill went.
struct FillResult {
  std::size_t asked = 0, cached = 0;  ///< requests sent to the server / answered by the cache
};

/// Asks `client` for every entry of `plan` (ask_node / ask_pair) and adds the answers to `kb`
/// (entries it has are kept), then validates it. Errors of the client as they are.
FillResult fill(text::KnowledgeBase& kb, ChatClient& client, const FillPlan& plan);

}  // namespace csg::llm
