#pragma once
/// @file llm/target.hpp
/// Free-form target requests resolved by an LLM (paper Sec. IV-B): the model names the category
/// and writes the refined location / usage texts. The offline counterpart is text/target.hpp;
/// only this component links libcurl, and it is built only with CSG_WITH_LLM.

#include <string_view>

#include "csg/llm/client.hpp"
#include "csg/text/encoder.hpp"
#include "csg/text/knowledge.hpp"
#include "csg/text/query.hpp"
#include "csg/text/resolver.hpp"

namespace csg::llm {

/// The request through csg::llm::ask_target; a category it names that the knowledge base does not
/// know is resolved by `resolver` (matched_by stays `llm`; known says whether a category was
/// found). The request is checked as text::resolve_target checks it (Error(invalid / limit)).
TargetQuery resolve_target(std::string_view request, ChatClient& client, const text::Resolver& resolver);
/// resolve_target() with a resolver of `kb` and `encoder` (no WordNet).
TargetQuery resolve_target(
    std::string_view request, ChatClient& client, const text::KnowledgeBase& kb, const text::SentenceEncoder& encoder);

}  // namespace csg::llm
