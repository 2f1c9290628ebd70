#pragma once
/// @file llm/knowledge.hpp
/// Commonsense knowledge asked from an LLM: the entries `csg-knowledge fill` merges into a
/// knowledge base (format "csg-knowledge" v1, see docs/llm.md), and free-form target requests.

#include <string>
#include <string_view>
#include <vector>

#include "csg/llm/client.hpp"

namespace csg::llm {

/// x_loc and x_usage texts of one category (paper Sec. III, C_obj).
struct NodeKnowledge {
  std::string category;
  std::string location;
  std::string usage;
};

/// e_geo and e_fun texts of an unordered category pair (paper Sec. III, C_edge); `a` <= `b`.
struct PairKnowledge {
  std::string a;
  std::string b;
  std::string geometric;
  std::string functional;
};

/// A free-form target request resolved by the LLM (paper Sec. IV-B, Table "Commonsense knowledge
/// for various inputs"): the category (lower case, as the model named it; the caller resolves it
/// against the knowledge base), rooms the request mentions or implies (lower case, no repeats),
/// and location / usage texts refined by the request.
struct TargetRequest {
  std::string text;
  std::string category;
  std::vector<std::string> room_hints;
  std::string location;
  std::string usage;
};

/// Asks (or reads from the cache) where `category` is usually found and what it is for.
/// Error(invalid) for an empty name, Error(limit) for one above kMaxPromptInputBytes; the
/// client's errors otherwise.
NodeKnowledge ask_node(ChatClient& client, std::string_view category);

/// Asks how `a` and `b` are placed relative to each other and how they relate in use. The pair
/// is unordered: (a, b) and (b, a) send the same prompt and share one cache entry.
PairKnowledge ask_pair(ChatClient& client, std::string_view a, std::string_view b);

/// Resolves a free-form request; see target_prompt() for `known_categories`.
TargetRequest ask_target(
    ChatClient& client, std::string_view text, const std::vector<std::string>& known_categories = {});

/// The pair in knowledge-base shape: {"a", "b", "geometric", "functional"}.
json to_kb_pair(const PairKnowledge& k);

}  // namespace csg::llm
