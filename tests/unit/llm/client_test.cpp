// The chat client against a real HTTP server on 127.0.0.1 (see fake_llm_server.hpp).

#include "csg/llm/client.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <chrono>
#include <filesystem>

#include "csg/llm/knowledge.hpp"
#include "csg/llm/prompts.hpp"
#include "csg_test.hpp"
#include "fake_llm_server.hpp"

namespace {

namespace fs = std::filesystem;
using csg::Error;
using csg::ErrorCode;
using csg::llm::ChatClient;
using csg::llm::json;
using csg::llm::LlmConfig;
using csg::test::chat_body;
using csg::test::FakeLlmServer;

constexpr const char* kNodeReply = R"({"location": "Kitchen countertops and cabinets.", "usage": "Drinking coffee."})";

LlmConfig fast_config(const std::string& base_url) {
  LlmConfig c;
  c.base_url = base_url;
  c.model = "test-model";
  c.api_key_env = "CSG_TEST_LLM_KEY";
  c.connect_timeout_s = 1.0;
  c.timeout_s = 2.0;
  c.max_attempts = 3;
  c.backoff_initial_s = 0.05;
  c.backoff_max_s = 1.0;
  c.retry_after_max_s = 5.0;
  return c;
}

using csg::test::catch_error;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

FakeLlmServer::Handler always(int status, std::string body) {
  return [status, body](int, const httplib::Request&, httplib::Response& res) {
    res.status = status;
    res.set_content(body, "application/json");
  };
}

TEST(ChatClient, GoodReplySendsAWellFormedRequest) {
  FakeLlmServer server(always(200, chat_body(kNodeReply)));
  ::setenv("CSG_TEST_LLM_KEY", "sk-test-123", 1);
  ChatClient client(fast_config(server.base_url()));
  const auto k = csg::llm::ask_node(client, "mug");
  ::unsetenv("CSG_TEST_LLM_KEY");

  EXPECT_EQ(k.category, "mug");
  EXPECT_EQ(k.location, "Kitchen countertops and cabinets.");
  EXPECT_EQ(k.usage, "Drinking coffee.");
  EXPECT_EQ(client.last_call().attempts, 1);
  EXPECT_EQ(client.last_call().http_status, 200);
  EXPECT_FALSE(client.last_call().from_cache);

  const auto seen = server.seen();
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].path, "/v1/chat/completions");
  EXPECT_EQ(seen[0].authorization, "Bearer sk-test-123");
  const json body = json::parse(seen[0].body);
  EXPECT_EQ(body.at("model"), "test-model");
  EXPECT_EQ(body.at("temperature"), 0.0);
  EXPECT_EQ(body.at("response_format"), json::parse(R"({"type": "json_object"})"));
  const auto prompt = csg::llm::node_prompt("mug");
  ASSERT_EQ(body.at("messages").size(), prompt.messages.size());
  for (std::size_t i = 0; i < prompt.messages.size(); ++i) {
    EXPECT_EQ(body["messages"][i].at("role"), prompt.messages[i].role);
    EXPECT_EQ(body["messages"][i].at("content"), prompt.messages[i].content);
  }
}

TEST(ChatClient, NoKeyMeansNoAuthorizationHeader) {
  FakeLlmServer server(always(200, chat_body(kNodeReply)));
  ::unsetenv("CSG_TEST_LLM_KEY");
  LlmConfig c = fast_config(server.base_url());
  c.json_mode = false;
  ChatClient client(c);
  EXPECT_EQ(client.complete({{"user", "hi"}}), kNodeReply);
  const auto seen = server.seen();
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_FALSE(seen[0].has_authorization);
  EXPECT_FALSE(json::parse(seen[0].body).contains("response_format"));
}

TEST(ChatClient, MalformedRepliesAreParseErrorsNamingUrlAndField) {
  const std::string url_suffix = "/v1/chat/completions";
  struct Case {
    std::string body;
    ErrorCode code;
    std::string field;
  };
  const std::vector<Case> cases = {
      {chat_body("Sure! A mug is usually in the kitchen."), ErrorCode::parse, "choices[0].message.content"},
      {chat_body(R"({"location": "Kitchen."})"), ErrorCode::parse, "choices[0].message.content.usage"},
      {chat_body(R"({"location": "Kitchen.", "usage": ""})"), ErrorCode::parse, "choices[0].message.content.usage"},
      {chat_body("   "), ErrorCode::parse, "choices[0].message.content"},
      {"<html>busy</html>", ErrorCode::parse, ""},
      {R"({"choices": []})", ErrorCode::parse, "choices"},
      {R"({"choices": [{"message": {"role": "assistant", "content": null}}]})", ErrorCode::parse,
          "choices[0].message.content"},
      {R"({"choices": [{"message": {"role": "assistant", "content": 42}}]})", ErrorCode::parse,
          "choices[0].message.content"},
      {R"({"object": "chat.completion"})", ErrorCode::parse, "choices"},
      {R"({"error": {"message": "model not loaded"}})", ErrorCode::network, ""},
  };
  for (const auto& c : cases) {
    FakeLlmServer server(always(200, c.body));
    ChatClient client(fast_config(server.base_url()));
    const auto p = csg::llm::node_prompt("mug");
    const Error e = catch_error([&] { client.complete_json(p.messages, p.schema); });
    EXPECT_EQ(e.code(), c.code) << c.body << " -> " << e.what();
    EXPECT_EQ(e.file(), server.base_url() + url_suffix) << c.body;
    EXPECT_EQ(e.field(), c.field) << c.body << " -> " << e.what();
    EXPECT_EQ(server.calls(), 1) << "a malformed reply must not be retried: " << c.body;
  }
}

TEST(ChatClient, RetriesA429WithBoundedExponentialBackoff) {
  FakeLlmServer server([](int call, const httplib::Request&, httplib::Response& res) {
    if (call <= 2) {
      res.status = 429;
      res.set_content(R"({"error": {"message": "rate limited"}})", "application/json");
    } else {
      res.set_content(chat_body(kNodeReply), "application/json");
    }
  });
  ChatClient client(fast_config(server.base_url()));
  const auto t0 = std::chrono::steady_clock::now();
  const auto k = csg::llm::ask_node(client, "mug");
  const double elapsed = seconds_since(t0);
  EXPECT_EQ(k.usage, "Drinking coffee.");
  EXPECT_EQ(server.calls(), 3);
  EXPECT_EQ(client.last_call().attempts, 3);
  // Delays 0.05 s then 0.10 s (initial, doubled): 0.15 s in all, by hand.
  EXPECT_NEAR(client.last_call().slept_s, 0.15, 1e-9);
  EXPECT_GE(elapsed, 0.15);
  EXPECT_LT(elapsed, 1.5);
}

TEST(ChatClient, HonoursRetryAfterUpToItsCap) {
  auto handler = [](int call, const httplib::Request&, httplib::Response& res) {
    if (call == 1) {
      res.status = 429;
      res.set_header("Retry-After", "1");
      res.set_content("{}", "application/json");
    } else {
      res.set_content(chat_body(kNodeReply), "application/json");
    }
  };
  {
    FakeLlmServer server(handler);
    ChatClient client(fast_config(server.base_url()));
    const auto t0 = std::chrono::steady_clock::now();
    csg::llm::ask_node(client, "mug");
    EXPECT_GE(seconds_since(t0), 1.0);
    EXPECT_NEAR(client.last_call().slept_s, 1.0, 1e-9);
    EXPECT_EQ(client.last_call().attempts, 2);
  }
  {
    FakeLlmServer server(handler);
    LlmConfig c = fast_config(server.base_url());
    c.retry_after_max_s = 0.2;
    ChatClient client(c);
    const auto t0 = std::chrono::steady_clock::now();
    csg::llm::ask_node(client, "mug");
    EXPECT_LT(seconds_since(t0), 0.9);
    EXPECT_NEAR(client.last_call().slept_s, 0.2, 1e-9);
  }
}

TEST(ChatClient, A500IsRetriedThenAnError) {
  FakeLlmServer server(always(500, R"({"error": "internal"})"));
  ChatClient client(fast_config(server.base_url()));
  const Error e = catch_error([&] { client.complete({{"user", "hi"}}); });
  EXPECT_EQ(e.code(), ErrorCode::network);
  EXPECT_EQ(e.file(), server.base_url() + "/v1/chat/completions");
  EXPECT_NE(e.problem().find("HTTP 500"), std::string::npos) << e.what();
  EXPECT_NE(e.problem().find("3 attempts"), std::string::npos) << e.what();
  EXPECT_EQ(server.calls(), 3);
  EXPECT_NEAR(client.last_call().slept_s, 0.05 + 0.10, 1e-9);
}

TEST(ChatClient, JitterIsSeededAndOnlyShortensTheDelay) {
  FakeLlmServer server(always(503, "{}"));
  LlmConfig c = fast_config(server.base_url());
  c.jitter = 0.5;
  c.jitter_seed = 42;
  ChatClient a(c), b(c);
  catch_error([&] { a.complete({{"user", "hi"}}); });
  catch_error([&] { b.complete({{"user", "hi"}}); });
  EXPECT_DOUBLE_EQ(a.last_call().slept_s, b.last_call().slept_s);
  EXPECT_GE(a.last_call().slept_s, 0.5 * 0.15);
  EXPECT_LE(a.last_call().slept_s, 0.15);
}

TEST(ChatClient, ClientErrorsAreNotRetried) {
  FakeLlmServer server(always(401, R"({"error": {"message": "invalid api key"}})"));
  ChatClient client(fast_config(server.base_url()));
  const Error e = catch_error([&] { client.complete({{"user", "hi"}}); });
  EXPECT_EQ(e.code(), ErrorCode::network);
  EXPECT_NE(e.problem().find("HTTP 401"), std::string::npos);
  EXPECT_NE(e.problem().find("invalid api key"), std::string::npos);
  EXPECT_NE(e.problem().find("CSG_TEST_LLM_KEY"), std::string::npos);
  EXPECT_EQ(server.calls(), 1);
}

TEST(ChatClient, ASilentServerTimesOut) {
  csg::test::SilentSocket silent;
  LlmConfig c = fast_config(silent.base_url());
  c.timeout_s = 0.3;
  c.max_attempts = 2;
  ChatClient client(c);
  const auto t0 = std::chrono::steady_clock::now();
  const Error e = catch_error([&] { client.complete({{"user", "hi"}}); });
  const double elapsed = seconds_since(t0);
  EXPECT_EQ(e.code(), ErrorCode::network);
  EXPECT_NE(e.problem().find("timeout_s = 0.3"), std::string::npos) << e.what();
  EXPECT_EQ(client.last_call().attempts, 2);
  // Two attempts of 0.3 s plus one 0.05 s back-off; generous slack above for a loaded machine.
  EXPECT_GE(elapsed, 0.6);
  EXPECT_LT(elapsed, 1.6);
}

TEST(ChatClient, ARefusedConnectionIsRetriedThenAnError) {
  LlmConfig c = fast_config(csg::test::refused_base_url());
  c.backoff_initial_s = 0.01;
  ChatClient client(c);
  const Error e = catch_error([&] { client.complete({{"user", "hi"}}); });
  EXPECT_EQ(e.code(), ErrorCode::network);
  EXPECT_EQ(client.last_call().attempts, 3);
}

TEST(ChatClient, AnOversizedReplyIsALimitError) {
  FakeLlmServer server(always(200, chat_body(std::string(5000, 'x'))));
  LlmConfig c = fast_config(server.base_url());
  c.max_reply_bytes = 1000;
  ChatClient client(c);
  EXPECT_EQ(catch_error([&] { client.complete({{"user", "hi"}}); }).code(), ErrorCode::limit);
}

// --- cache -------------------------------------------------------------------------------------

std::vector<fs::path> files_under(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out.push_back(e.path());
  return out;
}

TEST(ChatClientCache, ASecondRunIsOfflineWithTheServerStopped) {
  csg::test::TempDir cache;
  LlmConfig c;
  {
    FakeLlmServer server(always(200, chat_body(kNodeReply)));
    c = fast_config(server.base_url());
    c.cache_dir = (cache / "llm").string();
    ChatClient client(c);
    const auto k = csg::llm::ask_node(client, "mug");
    EXPECT_EQ(k.usage, "Drinking coffee.");
    EXPECT_FALSE(client.last_call().from_cache);
    EXPECT_EQ(server.calls(), 1);
    // Exactly one entry, no temporary file left behind, at the content address.
    const auto files = files_under(cache / "llm");
    ASSERT_EQ(files.size(), 1u);
    const auto p = csg::llm::node_prompt("mug");
    const std::string key = client.cache_key(p.messages);
    EXPECT_EQ(key.size(), 64u);
    EXPECT_EQ(files[0], fs::path(client.cache_path(key)));
    EXPECT_EQ(files[0].filename().string(), key + ".json");
    EXPECT_EQ(json::parse(csg::test::read_text(files[0])).at("reply"), json::parse(kNodeReply));
  }                     // the client closes its keep-alive connection first, then the server stops
  ChatClient again(c);  // the server is gone: only the cache can answer
  const auto k = csg::llm::ask_node(again, "mug");
  EXPECT_EQ(k.location, "Kitchen countertops and cabinets.");
  EXPECT_TRUE(again.last_call().from_cache);
  EXPECT_EQ(again.last_call().attempts, 0);

  // The key covers the temperature and the model: another one misses and needs the (dead) server.
  LlmConfig hot = c;
  hot.temperature = 0.7;
  hot.max_attempts = 1;
  ChatClient hot_client(hot);
  EXPECT_EQ(catch_error([&] { csg::llm::ask_node(hot_client, "mug"); }).code(), ErrorCode::network);
  LlmConfig other = c;
  other.model = "other-model";
  EXPECT_NE(ChatClient(other).cache_key(csg::llm::node_prompt("mug").messages),
      again.cache_key(csg::llm::node_prompt("mug").messages));

  // Offline mode: a hit still answers, a miss says so without touching the network.
  LlmConfig off = c;
  off.offline = true;
  ChatClient offline(off);
  EXPECT_EQ(csg::llm::ask_node(offline, "mug").usage, "Drinking coffee.");
  const Error e = catch_error([&] { csg::llm::ask_node(offline, "cup"); });
  EXPECT_EQ(e.code(), ErrorCode::network);
  EXPECT_NE(e.problem().find("offline"), std::string::npos);
}

TEST(ChatClientCache, ACorruptEntryIsAnErrorNamingTheFile) {
  csg::test::TempDir cache;
  FakeLlmServer server(always(200, chat_body(kNodeReply)));
  LlmConfig c = fast_config(server.base_url());
  c.cache_dir = cache.path().string();
  ChatClient client(c);
  csg::llm::ask_node(client, "mug");
  const std::string path = client.last_call().cache_file;
  ASSERT_FALSE(path.empty());

  json entry = json::parse(csg::test::read_text(path));
  entry["reply"].erase("usage");
  csg::test::write_text(path, entry.dump());
  Error e = catch_error([&] { csg::llm::ask_node(client, "mug"); });
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_EQ(e.file(), path);
  EXPECT_EQ(e.field(), "reply.usage");

  entry = json::parse(csg::test::read_text(path));
  entry["reply"]["usage"] = "x";
  entry["model"] = "someone-else";
  csg::test::write_text(path, entry.dump());
  e = catch_error([&] { csg::llm::ask_node(client, "mug"); });
  EXPECT_EQ(e.code(), ErrorCode::verify);
  EXPECT_EQ(e.file(), path);

  csg::test::write_text(path, "{\"format\": \"csg-llm-cache\", ");
  EXPECT_EQ(catch_error([&] { csg::llm::ask_node(client, "mug"); }).code(), ErrorCode::parse);
  EXPECT_EQ(server.calls(), 1);
}

// --- knowledge functions -----------------------------------------------------------------------

TEST(LlmKnowledge, PairsAreUnorderedAndShareACacheEntry) {
  csg::test::TempDir cache;
  FakeLlmServer server(always(200, chat_body(R"({"geometric": "Chairs stand around the table.",
                                                  "functional": "People sit on the chairs to eat at the table."})")));
  LlmConfig c = fast_config(server.base_url());
  c.cache_dir = cache.path().string();
  ChatClient client(c);
  const auto p1 = csg::llm::ask_pair(client, "table", "chair");
  EXPECT_EQ(p1.a, "chair");
  EXPECT_EQ(p1.b, "table");
  EXPECT_EQ(p1.geometric, "Chairs stand around the table.");
  const auto p2 = csg::llm::ask_pair(client, "chair", "table");
  EXPECT_TRUE(client.last_call().from_cache);
  EXPECT_EQ(p2.functional, p1.functional);
  EXPECT_EQ(server.calls(), 1);
  EXPECT_EQ(csg::llm::to_kb_pair(p1),
      json::parse(R"({"a": "chair", "b": "table", "geometric": "Chairs stand around the table.",
                            "functional": "People sit on the chairs to eat at the table."})"));
}

TEST(LlmKnowledge, TargetRequestIsNormalised) {
  FakeLlmServer server(always(200, chat_body(R"({"category": " Cup ", "room_hints": ["Living  Room", "living room"],
      "location": "Living room, on tables near the sofa.", "usage": "Holding drinks while relaxing."})")));
  ChatClient client(fast_config(server.base_url()));
  const auto t = csg::llm::ask_target(client, "the cup I left in the living room");
  EXPECT_EQ(t.text, "the cup I left in the living room");
  EXPECT_EQ(t.category, "cup");
  EXPECT_EQ(t.room_hints, std::vector<std::string>{"living room"});
  EXPECT_EQ(t.location, "Living room, on tables near the sofa.");
  const json body = json::parse(server.seen().at(0).body);
  EXPECT_NE(
      body["messages"][1]["content"].get<std::string>().find("the cup I left in the living room"), std::string::npos);
}

}  // namespace

namespace {

// Hostile replies and cache entries: deep nesting is a limit (never a stack overflow), and a
// base URL's credentials never appear in a message.
TEST(ChatClientHostile, DeeplyNestedRepliesAreRefusedAsALimit) {
  const std::string deep = std::string(200'000, '[') + std::string(200'000, ']');
  // The content is one string field (at most 64 KiB): as deep as fits in it.
  const std::string deep_content = std::string(30'000, '[') + std::string(30'000, ']');
  FakeLlmServer server(always(200, chat_body(deep_content)));
  LlmConfig c = fast_config(server.base_url());
  c.max_attempts = 1;
  ChatClient client(c);
  const Error e = catch_error([&] { (void)csg::llm::ask_node(client, "mug"); });
  EXPECT_EQ(e.code(), ErrorCode::limit) << e.what();
  EXPECT_NE(e.problem().find("nested more than"), std::string::npos) << e.what();
  // The body itself nested too deep.
  FakeLlmServer body(always(200, "{\"choices\": " + deep + "}"));
  ChatClient client2([&] {
    LlmConfig c2 = fast_config(body.base_url());
    c2.max_attempts = 1;
    return c2;
  }());
  EXPECT_EQ(catch_error([&] { (void)csg::llm::ask_node(client2, "mug"); }).code(), ErrorCode::limit);
}

TEST(ChatClientHostile, DeeplyNestedCacheEntriesAreRefusedAsALimit) {
  csg::test::TempDir tmp;
  LlmConfig c = fast_config("http://127.0.0.1:1");
  c.cache_dir = (tmp / "cache").string();
  c.offline = true;
  ChatClient client(c);
  const auto p = csg::llm::node_prompt("mug");
  const std::string path = client.cache_path(client.cache_key(p.messages));
  fs::create_directories(fs::path(path).parent_path());
  csg::test::write_text(path, std::string(200'000, '{') + std::string(200'000, '}'));
  const Error e = catch_error([&] { (void)client.complete_json(p.messages, p.schema); });
  EXPECT_EQ(e.code(), ErrorCode::limit) << e.what();
  EXPECT_EQ(e.file(), path);
}

TEST(ChatClientHostile, CredentialsInTheBaseUrlAreRedacted) {
  LlmConfig c = fast_config("http://alice:s3cret@127.0.0.1:1/v1");
  c.max_attempts = 1;
  ChatClient client(c);
  const Error e = catch_error([&] { (void)csg::llm::ask_node(client, "mug"); });
  EXPECT_EQ(e.code(), ErrorCode::network);
  const std::string all = e.what();
  EXPECT_EQ(all.find("s3cret"), std::string::npos) << all;
  EXPECT_EQ(all.find("alice"), std::string::npos) << all;
  EXPECT_NE(all.find("http://***@127.0.0.1:1/v1/chat/completions"), std::string::npos) << all;
  LlmConfig bad = c;
  bad.base_url = "ftp://bob:hunter2@example.org";
  const Error v = catch_error([&] { csg::llm::validate(bad); });
  EXPECT_EQ(std::string(v.what()).find("hunter2"), std::string::npos) << v.what();
}

}  // namespace
