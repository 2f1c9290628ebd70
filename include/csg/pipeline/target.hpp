#pragma once
/// @file pipeline/target.hpp
/// Free-form target requests ("the remote I left in the living room") become target nodes
/// (paper Sec. IV-B and its Table "Commonsense knowledge for various inputs"). Offline, a
/// rule-based reader finds the category and the hints; with an LLM, the LLM does.

#include <string_view>
#include <vector>

#include "csg/pipeline/features.hpp"
#include "csg/text/encoder.hpp"
#include "csg/text/knowledge.hpp"

namespace csg {
namespace llm {
class ChatClient;
}

/// Rule-based resolution, in order:
///  1. room hints: room words of the request ("living room", "kitchen", "bathroom", ...) become
///     canonical room types;
///  2. the category: the longest word sequence (up to 4 words, plural "s"/"es" stripped) that is
///     a knowledge-base category or alias and is not introduced by a preposition of place
///     ("on", "in", "under", "near", "next to", ...) — those name surfaces and become hints;
///  3. if nothing matches: the category whose name encoding is nearest (cosine) to the encoding
///     of the request's remaining words (matched_by = "embedding");
///  4. the location text is the category's, preceded by the hints ("in the living room, on the
///     sofa."); the usage text is the category's.
/// Throws Error(invalid) for an empty request, Error(limit) beyond 1,000 bytes.
TargetQuery resolve_target(std::string_view request, const text::KnowledgeBase& kb, const text::SentenceEncoder& encoder);

/// The same through an LLM (csg::llm::ask_target): the model names the category and writes the
/// refined texts; a category it names that the knowledge base does not know is matched as in
/// resolve_target() steps 2–3.
TargetQuery resolve_target_llm(std::string_view request, llm::ChatClient& client, const text::KnowledgeBase& kb,
                               const text::SentenceEncoder& encoder);

}  // namespace csg
