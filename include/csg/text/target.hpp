#pragma once
/// @file pipeline/target.hpp
/// Free-form target requests ("the remote I left in the living room") become target nodes
/// (paper Sec. IV-B and its Table "Commonsense knowledge for various inputs"). Offline, a
/// rule-based reader finds the hints and the object phrase and the resolver (text/resolver.hpp)
/// names its category; with an LLM, the LLM does.

#include <string_view>
#include <vector>

#include "csg/pipeline/features.hpp"
#include "csg/text/encoder.hpp"
#include "csg/text/knowledge.hpp"
#include "csg/text/resolver.hpp"

namespace csg {
namespace llm {
class ChatClient;
}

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
TargetQuery resolve_target(std::string_view request, const text::Resolver& resolver,
                           text::ResolveRole role = text::ResolveRole::movable);
/// resolve_target() with a resolver of `kb` and `encoder` (no WordNet).
TargetQuery resolve_target(std::string_view request, const text::KnowledgeBase& kb, const text::SentenceEncoder& encoder);

/// The same through an LLM (csg::llm::ask_target): the model names the category and writes the
/// refined texts; a category it names that the knowledge base does not know is resolved by
/// `resolver` (matched_by stays `llm`; known says whether a category was found).
TargetQuery resolve_target_llm(std::string_view request, llm::ChatClient& client, const text::Resolver& resolver);
/// resolve_target_llm() with a resolver of `kb` and `encoder` (no WordNet).
TargetQuery resolve_target_llm(std::string_view request, llm::ChatClient& client, const text::KnowledgeBase& kb,
                               const text::SentenceEncoder& encoder);

}  // namespace csg
