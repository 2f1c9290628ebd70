#pragma once
/// @file llm/prompts.hpp
/// The prompts libcsg sends to an LLM, all in one place (src/llm/prompts.cpp), versioned.
///
/// They ask for the commonsense of the paper's Sec. III "Dataset" and Table "Commonsense
/// knowledge for various inputs": per category its location and usage (x_loc, x_usage), per
/// pair its geometric and functional relation (e_geo, e_fun), and for a free-form target
/// request its category, room hints, location and usage. Each prompt asks for one JSON object
/// and carries the ReplySchema its reply is checked against. Changing a prompt's text changes
/// its cache key, so old cached replies are simply no longer used.

#include <string>
#include <string_view>
#include <vector>

#include "csg/llm/client.hpp"

namespace csg::llm {

/// Version of the prompt set; bumped whenever any prompt text or schema changes.
inline constexpr int kPromptVersion = 1;

/// Longest category name or request text put into a prompt (Error(limit) above).
inline constexpr std::size_t kMaxPromptInputBytes = 2000;

/// Messages + the schema of the expected JSON reply.
struct Prompt {
  std::string id;  ///< "node", "pair" or "target"
  std::vector<ChatMessage> messages;
  ReplySchema schema;
};

/// Location and usage of one category: reply {"location": str, "usage": str}.
Prompt node_prompt(std::string_view category);
/// Geometric and functional relation of two categories: reply {"geometric": str, "functional": str}.
Prompt pair_prompt(std::string_view a, std::string_view b);
/// A free-form target request ("the cup I left in the living room"): reply
/// {"category": str, "room_hints": [str], "location": str, "usage": str}. `known_categories`,
/// if not empty, is listed so that the model picks one of them where it fits.
Prompt target_prompt(std::string_view request, const std::vector<std::string>& known_categories = {});

}  // namespace csg::llm
