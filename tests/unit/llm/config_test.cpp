#include <gtest/gtest.h>
#include <stdlib.h>

#include "csg/llm/client.hpp"
#include "csg/llm/prompts.hpp"
#include "csg_test.hpp"

namespace {

using csg::Error;
using csg::ErrorCode;
using csg::llm::FieldKind;
using csg::llm::json;
using csg::llm::LlmConfig;

using csg::test::catch_error;

TEST(LlmConfig, ParsesAllKeysAndKeepsDefaults) {
  const json j = json::parse(R"({"base_url": "http://127.0.0.1:11434", "model": "llama3.1", "timeout_s": 5,
                                 "max_attempts": 2, "cache_dir": "/tmp/x", "jitter": 0.5, "jitter_seed": 7})");
  const LlmConfig c = csg::llm::parse_llm_config(j, "llm.json");
  EXPECT_EQ(c.base_url, "http://127.0.0.1:11434");
  EXPECT_EQ(c.model, "llama3.1");
  EXPECT_DOUBLE_EQ(c.timeout_s, 5.0);
  EXPECT_EQ(c.max_attempts, 2);
  EXPECT_EQ(c.cache_dir, "/tmp/x");
  EXPECT_DOUBLE_EQ(c.jitter, 0.5);
  EXPECT_EQ(c.jitter_seed, 7u);
  EXPECT_EQ(c.api_key_env, "CSG_LLM_API_KEY");  // untouched default
  EXPECT_TRUE(c.json_mode);
}

TEST(LlmConfig, RejectsUnknownKeysAndBadValuesNamingTheField) {
  auto e = catch_error([] { csg::llm::parse_llm_config(json::parse(R"({"modle": "x"})"), "llm.json"); });
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_EQ(e.file(), "llm.json");
  EXPECT_EQ(e.field(), "modle");

  e = catch_error([] { csg::llm::parse_llm_config(json::parse(R"({"timeout_s": -1})"), "llm.json"); });
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_EQ(e.field(), "timeout_s");

  e = catch_error([] { csg::llm::parse_llm_config(json::parse(R"({"base_url": "ftp://h"})"), "llm.json"); });
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_EQ(e.field(), "base_url");

  e = catch_error([] { csg::llm::parse_llm_config(json::parse(R"({"max_attempts": 0})"), "llm.json"); });
  EXPECT_EQ(e.field(), "max_attempts");

  e = catch_error([] { csg::llm::parse_llm_config(json::parse(R"({"timeout_s": "5"})"), "llm.json"); });
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_EQ(e.field(), "timeout_s");

  e = catch_error([] { csg::llm::parse_llm_config(json::parse(R"({"offline": true})"), "llm.json"); });
  EXPECT_EQ(e.field(), "offline");  // offline without a cache cannot answer anything
}

TEST(LlmConfig, LoadsFromFile) {
  csg::test::TempDir dir;
  csg::test::write_text(dir / "llm.json", R"({"model": "m1", "offline": true, "cache_dir": "c"})");
  const LlmConfig c = csg::llm::load_llm_config((dir / "llm.json").string());
  EXPECT_EQ(c.model, "m1");
  EXPECT_TRUE(c.offline);
  EXPECT_EQ(c.cache_dir, "c");
  EXPECT_EQ(catch_error([&] { csg::llm::load_llm_config((dir / "none.json").string()); }).code(), ErrorCode::io);
}

TEST(LlmConfig, EnvironmentOverrides) {
  ::setenv("CSG_LLM_MODEL", "env-model", 1);
  ::setenv("CSG_LLM_TIMEOUT_S", "2.5", 1);
  LlmConfig c;
  csg::llm::apply_llm_env(c);
  EXPECT_EQ(c.model, "env-model");
  EXPECT_DOUBLE_EQ(c.timeout_s, 2.5);
  ::setenv("CSG_LLM_TIMEOUT_S", "soon", 1);
  const auto e = catch_error([&] { csg::llm::apply_llm_env(c); });
  EXPECT_EQ(e.field(), "CSG_LLM_TIMEOUT_S");
  ::unsetenv("CSG_LLM_TIMEOUT_S");
  ::setenv("CSG_LLM_OFFLINE", "perhaps", 1);
  EXPECT_EQ(catch_error([&] { csg::llm::apply_llm_env(c); }).field(), "CSG_LLM_OFFLINE");
  ::unsetenv("CSG_LLM_OFFLINE");
  ::unsetenv("CSG_LLM_MODEL");
}

TEST(LlmConfig, ChatCompletionsUrl) {
  LlmConfig c;
  c.base_url = "https://api.openai.com";
  EXPECT_EQ(csg::llm::chat_completions_url(c), "https://api.openai.com/v1/chat/completions");
  c.base_url = "http://127.0.0.1:11434/v1/";
  EXPECT_EQ(csg::llm::chat_completions_url(c), "http://127.0.0.1:11434/v1/chat/completions");
  c.base_url = "http://host:8000/";
  EXPECT_EQ(csg::llm::chat_completions_url(c), "http://host:8000/v1/chat/completions");
}

// --- reply content validation ------------------------------------------------------------------

const csg::llm::ReplySchema kNode = {{"location", FieldKind::text, true}, {"usage", FieldKind::text, true}};

Error content_error(const std::string& content, const csg::llm::ReplySchema& schema = kNode) {
  return catch_error([&] { csg::llm::validate_reply_content(content, schema, "http://u", "c"); });
}

TEST(ReplyContent, AcceptsTheSchemaAndDropsExtras) {
  const json r = csg::llm::validate_reply_content(
      R"({"location": "  Kitchen counters. ", "usage": "Drinking.", "extra": 1})", kNode, "http://u", "c");
  EXPECT_EQ(r, json::parse(R"({"location": "Kitchen counters.", "usage": "Drinking."})"));
}

TEST(ReplyContent, AcceptsOneMarkdownFence) {
  const json r =
      csg::llm::validate_reply_content("```json\n{\"location\": \"a\", \"usage\": \"b\"}\n```", kNode, "http://u", "c");
  EXPECT_EQ(r.at("usage"), "b");
}

TEST(ReplyContent, RejectsEverythingElse) {
  auto e = content_error("The mug is in the kitchen.");
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_EQ(e.file(), "http://u");
  EXPECT_EQ(e.field(), "c");
  EXPECT_NE(e.problem().find("not JSON"), std::string::npos);

  e = content_error(R"(["kitchen", "drinking"])");
  EXPECT_EQ(e.field(), "c");

  e = content_error(R"({"location": "kitchen"})");
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_EQ(e.field(), "c.usage");
  EXPECT_NE(e.problem().find("missing"), std::string::npos);

  e = content_error(R"({"location": "kitchen", "usage": "   "})");
  EXPECT_EQ(e.field(), "c.usage");
  EXPECT_NE(e.problem().find("empty"), std::string::npos);

  e = content_error(R"({"location": 3, "usage": "x"})");
  EXPECT_EQ(e.field(), "c.location");

  const csg::llm::ReplySchema list = {{"room_hints", FieldKind::text_list, true}};
  e = content_error(R"({"room_hints": ["kitchen", 4]})", list);
  EXPECT_EQ(e.field(), "c.room_hints[1]");
  e = content_error(R"({"room_hints": "kitchen"})", list);
  EXPECT_EQ(e.field(), "c.room_hints");
  EXPECT_EQ(csg::llm::validate_reply_content(R"({"room_hints": []})", list, "u", "c").at("room_hints").size(), 0u);
}

// --- prompts -----------------------------------------------------------------------------------

TEST(Prompts, AskForJsonAndQuoteTheirInput) {
  const auto node = csg::llm::node_prompt("coffee machine");
  ASSERT_EQ(node.messages.size(), 2u);
  EXPECT_EQ(node.messages[0].role, "system");
  EXPECT_NE(node.messages[0].content.find("JSON"), std::string::npos);
  EXPECT_NE(node.messages[1].content.find("\"coffee machine\""), std::string::npos);
  EXPECT_NE(node.messages[1].content.find("\"location\""), std::string::npos);
  ASSERT_EQ(node.schema.size(), 2u);

  // A quote in a user's request stays inside the JSON string literal.
  const auto target = csg::llm::target_prompt("my \"lucky\" mug\nplease");
  EXPECT_NE(target.messages[1].content.find(R"("my \"lucky\" mug\nplease")"), std::string::npos);
  EXPECT_EQ(target.schema.size(), 4u);
  const auto with_list = csg::llm::target_prompt("the cup", {"cup", "mug"});
  EXPECT_NE(with_list.messages[1].content.find("cup, mug"), std::string::npos);
}

TEST(Prompts, RejectEmptyAndHugeInput) {
  EXPECT_EQ(catch_error([] { csg::llm::node_prompt("  "); }).code(), ErrorCode::invalid);
  EXPECT_EQ(catch_error([] { csg::llm::pair_prompt("cup", ""); }).field(), "b");
  EXPECT_EQ(catch_error([] { csg::llm::target_prompt(std::string(5000, 'x')); }).code(), ErrorCode::limit);
}

}  // namespace
