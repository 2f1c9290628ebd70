#pragma once
/// @file llm/client.hpp
/// An OpenAI-compatible chat-completions client (OpenAI, llama.cpp server, Ollama, vLLM) over
/// libcurl, with bounded retries, strict reply validation and a content-addressed reply cache.
///
/// The paper obtains its object-level commonsense (Sec. III, "Dataset"; Table "Commonsense
/// knowledge for various inputs") from GPT-4. This client is the optional path that regenerates
/// such texts; the shipped knowledge base makes it unnecessary for the library's default use.
/// Every failure is a csg::Error naming the URL (or cache file) and the reply field, never an
/// empty text.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "csg/io/json.hpp"

namespace csg::llm {

using json = nlohmann::json;

/// Where and how to ask. Loadable from a small JSON file (load_llm_config) and from the
/// environment (apply_llm_env); every field has a usable default for a local llama.cpp server.
struct LlmConfig {
  /// Server root, e.g. "https://api.openai.com", "http://127.0.0.1:8080" (llama.cpp),
  /// "http://127.0.0.1:11434" (Ollama). A trailing "/v1" is accepted and not doubled.
  std::string base_url = "http://127.0.0.1:8080";
  std::string model = "gpt-4o-mini";
  /// Name of the environment variable holding the bearer key; unset or empty variable ->
  /// no Authorization header (local servers).
  std::string api_key_env = "CSG_LLM_API_KEY";
  double connect_timeout_s = 10.0;  ///< TCP/TLS connect limit per attempt
  double timeout_s = 120.0;         ///< whole-request limit per attempt
  int max_attempts = 4;             ///< total tries (1 = no retry); retried: 408, 429, 5xx, connect/timeout failures
  double backoff_initial_s = 1.0;   ///< delay before the 2nd attempt; doubles each retry
  double backoff_max_s = 30.0;      ///< cap on one computed delay
  double retry_after_max_s = 60.0;  ///< cap on a server's Retry-After that is honoured
  /// Jitter fraction in [0, 1]: each computed delay is scaled by (1 - jitter * u), u uniform in
  /// [0, 1) from a std::mt19937_64 seeded with jitter_seed (so runs are reproducible). 0 = none.
  double jitter = 0.0;
  std::uint64_t jitter_seed = 1;
  double temperature = 0.0;                            ///< sent to the server; part of the cache key
  bool json_mode = true;                               ///< send response_format {"type": "json_object"}
  std::string cache_dir;                               ///< reply cache folder; empty = no cache
  bool offline = false;                                ///< answer only from the cache; a miss is Error(network)
  std::size_t max_reply_bytes = std::size_t{8} << 20;  ///< larger HTTP bodies are Error(limit)
};

/// Reads a config from JSON (keys as the LlmConfig members). Unknown keys are Error(parse) so
/// a typo does not go unnoticed; values are checked by validate().
LlmConfig parse_llm_config(const json& j, const std::string& file);
/// read_json_file + parse_llm_config.
LlmConfig load_llm_config(const std::string& path);
/// Overrides fields from CSG_LLM_BASE_URL, CSG_LLM_MODEL, CSG_LLM_API_KEY_ENV, CSG_LLM_CACHE_DIR,
/// CSG_LLM_TIMEOUT_S, CSG_LLM_MAX_ATTEMPTS and CSG_LLM_OFFLINE (1/true/yes or 0/false/no) when set;
/// a malformed value is Error(invalid) naming the variable.
void apply_llm_env(LlmConfig& config);
/// Throws Error(invalid) naming `file` and the field for an unusable value (non-http(s) URL,
/// non-positive timeout, max_attempts outside 1..20, ...).
void validate(const LlmConfig& config, const std::string& file = "llm config");
/// `{base_url}/v1/chat/completions`.
std::string chat_completions_url(const LlmConfig& config);

/// One chat message: role is "system", "user" or "assistant".
struct ChatMessage {
  std::string role;
  std::string content;
  bool operator==(const ChatMessage&) const = default;
};

/// Kind of a field the prompt asks for in its JSON reply.
enum class FieldKind {
  text,       ///< a non-empty string (trimmed)
  text_list,  ///< an array of non-empty strings (may be empty)
};

/// One field of the JSON object a prompt asks for.
struct ReplyField {
  std::string name;
  FieldKind kind = FieldKind::text;
  bool required = true;
};
using ReplySchema = std::vector<ReplyField>;

/// Checks a reply's content against `schema` and returns an object with exactly the schema's
/// fields (strings trimmed; absent optional fields omitted). A single Markdown code fence around
/// the JSON (as some local models add) is removed first. Anything else -- not JSON, not an
/// object, a missing, empty or mistyped field -- is Error(parse) with `file` and a field path
/// below `path` (e.g. "choices[0].message.content.usage").
json validate_reply_content(
    std::string_view content, const ReplySchema& schema, const std::string& file, const std::string& path);

/// What the last call did, for logs and tests.
struct CallInfo {
  int attempts = 0;         ///< HTTP requests sent (0 for a cache hit)
  bool from_cache = false;  ///< answered from the cache
  int http_status = 0;      ///< status of the last response (0: none)
  double slept_s = 0.0;     ///< total back-off waited between attempts
  std::string cache_file;   ///< the entry read or written (empty without a cache)
};

/// A chat-completions client. Not thread-safe: use one per thread (each keeps its own
/// connection alive between calls).
class ChatClient {
 public:
  /// Validates `config` (Error(invalid)).
  explicit ChatClient(LlmConfig config);
  ~ChatClient();
  ChatClient(ChatClient&&) noexcept;
  ChatClient& operator=(ChatClient&&) noexcept;
  ChatClient(const ChatClient&) = delete;
  ChatClient& operator=(const ChatClient&) = delete;

  /// Sends `messages` (with retries) and returns choices[0].message.content, a non-empty
  /// string. Not cached. Error(network) for transport failures and non-2xx statuses (after the
  /// allowed retries), Error(parse) for a body that is not a chat-completions reply,
  /// Error(limit) for a body above max_reply_bytes.
  std::string complete(const std::vector<ChatMessage>& messages);

  /// complete() + validate_reply_content(), through the cache: a hit needs no server, a
  /// validated reply is stored atomically. A corrupt or mismatching entry is Error(parse) /
  /// Error(verify) naming the cache file (delete it to ask again).
  json complete_json(const std::vector<ChatMessage>& messages, const ReplySchema& schema);

  /// Cache key: SHA-256 (hex) of the canonical JSON of (model, messages, temperature).
  std::string cache_key(const std::vector<ChatMessage>& messages) const;
  /// Path of the cache entry for `key` (`cache_dir/ab/abcdef....json`); empty without a cache.
  std::string cache_path(const std::string& key) const;

  const LlmConfig& config() const noexcept;
  const CallInfo& last_call() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace csg::llm
