#include "csg/llm/knowledge.hpp"

#include <algorithm>
#include <cctype>

#include "csg/llm/prompts.hpp"

namespace csg::llm {

namespace {

std::string trimmed(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return std::string(s.substr(b, e - b));
}

// Lower case with runs of white space collapsed, so "Living  Room" and "living room" are one hint.
std::string folded(std::string_view s) {
  std::string out;
  bool space = false;
  for (const char c : trimmed(s)) {
    if (std::isspace(static_cast<unsigned char>(c))) {
      space = true;
      continue;
    }
    if (space && !out.empty()) out.push_back(' ');
    space = false;
    out.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  }
  return out;
}

}  // namespace

NodeKnowledge ask_node(ChatClient& client, std::string_view category) {
  const Prompt p = node_prompt(category);
  const json r = client.complete_json(p.messages, p.schema);
  return NodeKnowledge{trimmed(category), r.at("location").get<std::string>(), r.at("usage").get<std::string>()};
}

PairKnowledge ask_pair(ChatClient& client, std::string_view a, std::string_view b) {
  std::string x = trimmed(a), y = trimmed(b);
  if (y < x) std::swap(x, y);
  const Prompt p = pair_prompt(x, y);
  const json r = client.complete_json(p.messages, p.schema);
  return PairKnowledge{x, y, r.at("geometric").get<std::string>(), r.at("functional").get<std::string>()};
}

TargetRequest ask_target(ChatClient& client, std::string_view text, const std::vector<std::string>& known_categories) {
  const Prompt p = target_prompt(text, known_categories);
  const json r = client.complete_json(p.messages, p.schema);
  TargetRequest t;
  t.text = trimmed(text);
  t.category = folded(r.at("category").get<std::string>());
  for (const auto& h : r.at("room_hints")) {
    std::string room = folded(h.get<std::string>());
    if (std::find(t.room_hints.begin(), t.room_hints.end(), room) == t.room_hints.end())
      t.room_hints.push_back(std::move(room));
  }
  t.location = r.at("location").get<std::string>();
  t.usage = r.at("usage").get<std::string>();
  return t;
}

json to_kb_pair(const PairKnowledge& k) {
  return {{"a", k.a}, {"b", k.b}, {"geometric", k.geometric}, {"functional", k.functional}};
}

}  // namespace csg::llm
