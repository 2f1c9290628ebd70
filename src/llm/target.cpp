#include "csg/llm/target.hpp"

#include <algorithm>

#include "csg/llm/knowledge.hpp"
#include "csg/scene.hpp"
#include "csg/text/target.hpp"

namespace csg::llm {

namespace {

// The categories the prompt names as examples: all of a small knowledge base; of a large one
// (the shipped base for homes has 2,743) the kMaxKnown nearest the request by word vectors, in
// knowledge-base order, so that the prompt stays within its limit. The LLM's answer is resolved
// by the resolver whatever it names.
constexpr std::size_t kMaxKnown = 200;

std::vector<std::string> known_categories(std::string_view request, const text::Resolver& resolver) {
  const text::KnowledgeBase& kb = resolver.knowledge_base();
  std::vector<std::string> known;
  if (kb.categories().size() <= kMaxKnown || !resolver.encoder()) {
    for (std::size_t i = 0; i < kb.categories().size() && known.size() < kMaxKnown; ++i)
      known.push_back(kb.categories()[i].key);
    return known;
  }
  const Eigen::VectorXf q = resolver.encoder()->encode(request);
  std::vector<std::pair<float, std::size_t>> scored;
  for (std::size_t i = 0; i < kb.categories().size(); ++i)
    scored.emplace_back(-q.dot(resolver.encoder()->encode(kb.categories()[i].key)), i);
  std::partial_sort(scored.begin(), scored.begin() + kMaxKnown, scored.end());
  std::vector<std::size_t> keep;
  for (std::size_t k = 0; k < kMaxKnown; ++k) keep.push_back(scored[k].second);
  std::sort(keep.begin(), keep.end());
  for (std::size_t i : keep) known.push_back(kb.categories()[i].key);
  return known;
}

}  // namespace

TargetQuery resolve_target(std::string_view request, ChatClient& client, const text::Resolver& resolver) {
  text::check_request(request);
  const std::vector<std::string> known = known_categories(request, resolver);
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
