#include "csg/llm/target.hpp"

#include "csg/llm/knowledge.hpp"
#include "csg/scene.hpp"
#include "csg/text/target.hpp"

namespace csg::llm {

TargetQuery resolve_target(std::string_view request, ChatClient& client, const text::Resolver& resolver) {
  text::check_request(request);
  const text::KnowledgeBase& kb = resolver.knowledge_base();
  std::vector<std::string> known;
  known.reserve(kb.categories().size());
  for (const auto& c : kb.categories()) known.push_back(c.key);
  const TargetRequest r = ask_target(client, request, known);
  const text::Resolution named = resolver.resolve(r.category);
  TargetQuery q;
  q.request = std::string(request);
  for (const auto& room : r.room_hints) q.room_hints.push_back(canonical_room_type(room));
  q.category = named.category;
  if (named.relation != text::CategoryRelation::same) q.name = named.name;
  q.relation = named.relation;
  if (named.entry) q.entry = named.entry->key;
  q.rooms = named.rooms;
  q.receptacles = named.receptacles;
  q.described = true;  // the LLM wrote its texts
  q.known = named.known();
  q.matched_by = text::MatchKind::llm;
  q.confidence = named.known() ? named.confidence : 0.0;
  q.low_confidence = named.low_confidence;
  q.matched = named.matched;
  q.sense = named.sense;
  q.location = !r.location.empty() ? r.location : named.location;
  q.usage = !r.usage.empty() ? r.usage : named.usage;
  return q;
}

TargetQuery resolve_target(
    std::string_view request, ChatClient& client, const text::KnowledgeBase& kb, const text::SentenceEncoder& encoder) {
  const text::Resolver resolver(kb, &encoder);
  return resolve_target(request, client, resolver);
}

}  // namespace csg::llm
