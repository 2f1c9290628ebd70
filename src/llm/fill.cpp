#include "csg/llm/fill.hpp"

#include <algorithm>
#include <map>
#include <sstream>
#include <utility>

#include "csg/llm/knowledge.hpp"

namespace csg::llm {

std::string FillPlan::to_text() const {
  std::ostringstream out;
  for (const auto& c : categories) out << "category\t" << c << "\n";
  for (const auto& [a, b] : pairs) out << "pair\t" << a << "\t" << b << "\n";
  out << "# would ask " << categories.size() << " categories and " << pairs.size() << " pairs\n";
  return out.str();
}

FillPlan plan_fill(const text::KnowledgeBase& kb, const std::vector<text::PairCount>& counted, std::size_t top) {
  FillPlan plan;
  // The categories of the scenes (every pair endpoint is one) that the knowledge base lacks.
  std::map<std::string, bool> seen;
  for (const text::PairCount& p : counted)
    for (const std::string* n : {&p.a, &p.b})
      if (!kb.has_category(*n) && seen.emplace(*n, true).second) plan.categories.push_back(*n);
  const std::size_t n = std::min(top, counted.size());
  for (std::size_t i = 0; i < n; ++i) {
    const std::string a = kb.resolve(counted[i].a).value_or(counted[i].a);
    const std::string b = kb.resolve(counted[i].b).value_or(counted[i].b);
    if (kb.find_pair(a, b) == nullptr) plan.pairs.emplace_back(a, b);
  }
  return plan;
}

FillResult fill(text::KnowledgeBase& kb, ChatClient& client, const FillPlan& plan) {
  FillResult r;
  for (const std::string& c : plan.categories) {
    const NodeKnowledge k = ask_node(client, c);
    text::CategoryKnowledge entry;
    entry.key = c;
    entry.location = k.location;
    entry.usage = k.usage;
    kb.add_category(std::move(entry), text::MergePolicy::keep);
    ++(client.last_call().from_cache ? r.cached : r.asked);
  }
  for (const auto& [a, b] : plan.pairs) {
    const PairKnowledge k = ask_pair(client, a, b);
    kb.add_pair({a, b, k.geometric, k.functional}, text::MergePolicy::keep);
    ++(client.last_call().from_cache ? r.cached : r.asked);
  }
  kb.validate();
  return r;
}

}  // namespace csg::llm
