#pragma once
/// @file text/target.hpp
/// Free-form target requests ("the remote I left in the living room") become target nodes
/// (paper Sec. IV-B and its Table "Commonsense knowledge for various inputs"). Offline, a
/// rule-based reader finds the hints and the object phrase and the resolver (text/resolver.hpp)
/// names its category; with an LLM, llm/target.hpp does.

#include <string_view>
#include <vector>

#include "csg/text/encoder.hpp"
#include "csg/text/knowledge.hpp"
#include "csg/text/query.hpp"
#include "csg/text/resolver.hpp"

namespace csg::text {

/// Rule-based resolution, in order:
///  1. a request that is itself a category name or alias (or its plural: "Mug", "mugs") is that
///     category, with its texts unchanged;
///  2. room hints: room words of the request ("living room", "kitchen", "bathroom", ...) become
///     canonical room types;
///  3. surfaces: a category name after a preposition of place ("on", "in", "under", "near",
///     "next to", ...) names where to look, not what: "on the sofa" becomes a hint;
///  4. the object phrase: the remaining words (without fillers such as "the", "my", "I left"),
///     each run of adjacent words resolved by `resolver` as a `role` thing; the best-matched run
///     wins (name or alias, then WordNet, then head noun, then embedding), else the whole
///     remaining text by embedding, else the category is unknown;
///  5. the location text is the resolution's, preceded by the hints ("in the living room, on the
///     sofa."); the usage text is the resolution's.
/// Throws Error(invalid) for an empty request, Error(limit) beyond 1,000 bytes.
TargetQuery resolve_target(std::string_view request, const Resolver& resolver, ResolveRole role = ResolveRole::movable);
/// resolve_target() with a resolver of `kb` and `encoder` (no WordNet).
TargetQuery resolve_target(std::string_view request, const KnowledgeBase& kb, const SentenceEncoder& encoder);

/// The query for a plain category name, resolved exactly as csg-localize resolves a request
/// (resolve_target()), so that csg-eval and csg-localize feed the model the
/// same inputs for the same (scene, target). The texts are the category's, or the documented
/// fallback (docs/knowledge-format.md, "Fallbacks").
TargetQuery category_target(std::string_view category, const Resolver& resolver);
/// The same with a resolver of `kb` alone (no word vectors, no WordNet): names, aliases, head
/// nouns, else the fallback.
TargetQuery category_target(std::string_view category, const KnowledgeBase& kb);

/// Error(invalid) for an empty request (no word), Error(limit) beyond 1,000 bytes: the checks
/// every resolution of a request makes first (llm/target.hpp too).
void check_request(std::string_view request);

}  // namespace csg::text
