// Every prompt libcsg sends lives in this file. The wording follows what the paper's Table
// "Commonsense knowledge for various inputs" shows an LLM answering: rooms and surfaces for a
// location, a purpose for a usage, one or two specific sentences each. Inputs are inserted as
// JSON string literals so that quotes or newlines in a user's request cannot break the prompt.

#include "csg/llm/prompts.hpp"

#include <cctype>

namespace csg::llm {

namespace {

constexpr const char* kSystem =
    "You supply household commonsense knowledge to a home robot that searches for objects. "
    "Answer with exactly one JSON object and nothing else: no Markdown, no comments. "
    "Write plain English, specific and factual, one or two sentences per text. "
    "Describe typical homes, not one particular home.";

std::string checked(std::string_view s, const char* what) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  if (b == e) throw Error(ErrorCode::invalid, "llm prompt", what, "is empty");
  if (e - b > kMaxPromptInputBytes)
    throw Error(ErrorCode::limit, "llm prompt", what,
        "is " + std::to_string(e - b) + " bytes long; at most " + std::to_string(kMaxPromptInputBytes) + " are sent");
  return std::string(s.substr(b, e - b));
}

std::string quoted(const std::string& s) { return json(s).dump(); }

Prompt make(std::string id, std::string user, ReplySchema schema) {
  return Prompt{std::move(id), {{"system", kSystem}, {"user", std::move(user)}}, std::move(schema)};
}

}  // namespace

Prompt node_prompt(std::string_view category) {
  const std::string cat = checked(category, "category");
  std::string user = "Object category: " + quoted(cat) +
                     ".\n"
                     "1. Where is an object of this category usually found in a home? Name the rooms and the "
                     "furniture or surfaces it is on or in.\n"
                     "2. What is it used for?\n"
                     "Reply with this JSON object:\n"
                     "{\"location\": \"<rooms and surfaces where it is usually found>\", "
                     "\"usage\": \"<what it is used for>\"}";
  return make("node", std::move(user), {{"location", FieldKind::text, true}, {"usage", FieldKind::text, true}});
}

Prompt pair_prompt(std::string_view a, std::string_view b) {
  const std::string ca = checked(a, "a");
  const std::string cb = checked(b, "b");
  std::string user = "Two object categories found in homes: " + quoted(ca) + " and " + quoted(cb) +
                     ".\n"
                     "1. How are they usually placed relative to each other (on, in, under, next to, facing, "
                     "in the same room, in different rooms)?\n"
                     "2. How do they relate in use? If they are usually unrelated, say so plainly.\n"
                     "Reply with this JSON object:\n"
                     "{\"geometric\": \"<their usual relative placement>\", "
                     "\"functional\": \"<how they relate in use>\"}";
  return make("pair", std::move(user), {{"geometric", FieldKind::text, true}, {"functional", FieldKind::text, true}});
}

Prompt target_prompt(std::string_view request, const std::vector<std::string>& known_categories) {
  const std::string text = checked(request, "request");
  std::string user = "A user asks the robot to find an object: " + quoted(text) +
                     ".\n"
                     "1. Which object category is wanted? Give a short singular lower-case noun phrase without "
                     "colour, size or owner words";
  if (!known_categories.empty()) {
    std::string list;
    for (const auto& c : known_categories) {
      if (!list.empty()) list += ", ";
      list += c;
      if (list.size() > 4 * kMaxPromptInputBytes)
        throw Error(ErrorCode::limit, "llm prompt", "known_categories",
            "the list is longer than " + std::to_string(4 * kMaxPromptInputBytes) + " bytes");
    }
    user += "; use one of these known categories if one fits: " + list;
  }
  user +=
      ".\n"
      "2. Which rooms does the request mention or imply? List none if it names no place.\n"
      "3. Where is the object most likely to be found, given the request? Name rooms and surfaces; put the "
      "rooms from the request first.\n"
      "4. What is the object used for, in the situation the request suggests?\n"
      "Reply with this JSON object:\n"
      "{\"category\": \"<category>\", \"room_hints\": [\"<room>\", ...], "
      "\"location\": \"<likely rooms and surfaces>\", \"usage\": \"<what it is used for>\"}";
  return make("target", std::move(user),
      {{"category", FieldKind::text, true}, {"room_hints", FieldKind::text_list, true},
          {"location", FieldKind::text, true}, {"usage", FieldKind::text, true}});
}

}  // namespace csg::llm
