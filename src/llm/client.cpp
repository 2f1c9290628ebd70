#include "csg/llm/client.hpp"

#include <curl/curl.h>
#include <dlfcn.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <optional>
#include <random>
#include <thread>
#include <type_traits>
#include <utility>

#include "csg/io/atomic_file.hpp"
#include "csg/sha256.hpp"
#include "csg/words.hpp"

namespace csg::llm {

namespace fs = std::filesystem;

namespace {

constexpr const char* kCacheFormat = "csg-llm-cache";
constexpr int kCacheVersion = 1;
constexpr std::size_t kMaxListItems = 64;

std::string trim(std::string_view s) { return std::string(trim_space(s)); }

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool starts_with(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }
bool ends_with(std::string_view s, std::string_view p) {
  return s.size() >= p.size() && s.substr(s.size() - p.size()) == p;
}

// Replies are quoted in messages so that a user sees what the server said, but never whole.
std::string excerpt(std::string_view s, std::size_t n = 200) {
  std::string out;
  for (const char c : s.substr(0, n)) out.push_back((c == '\n' || c == '\r' || c == '\t') ? ' ' : c);
  if (s.size() > n) out += "...";
  return out;
}

// libcurl is opened on the first request instead of linked: it and the TLS stack behind it
// (about 30 shared libraries) cost every run of every tool some 6 ms of start-up, and most runs
// never make a request. Only the functions below are used.
struct CurlApi {
  CURLcode (*global_init)(long) = nullptr;
  CURL* (*easy_init)() = nullptr;
  void (*easy_reset)(CURL*) = nullptr;
  void (*easy_cleanup)(CURL*) = nullptr;
  CURLcode (*easy_setopt)(CURL*, CURLoption, ...) = nullptr;
  CURLcode (*easy_perform)(CURL*) = nullptr;
  CURLcode (*easy_getinfo)(CURL*, CURLINFO, ...) = nullptr;
  const char* (*easy_strerror)(CURLcode) = nullptr;
  curl_slist* (*slist_append)(curl_slist*, const char*) = nullptr;
  void (*slist_free_all)(curl_slist*) = nullptr;
};

CurlApi open_curl() {
  // The library this build was compiled against first (its SONAME, from CMake), then the
  // names other distributions give the same ABI.
  void* lib = nullptr;
  std::string tried;
  for (const char* name : {CSG_CURL_SONAME, "libcurl.so.4", "libcurl-gnutls.so.4", "libcurl-nss.so.4"}) {
    if ((lib = ::dlopen(name, RTLD_NOW | RTLD_LOCAL)) != nullptr) break;
    tried += (tried.empty() ? "" : ", ") + std::string(name);
  }
  if (!lib)
    throw Error(ErrorCode::unsupported, "", "libcurl",
        "cannot load libcurl (tried " + tried + "): install it (Debian: apt-get install libcurl4) to use the LLM");
  CurlApi api;
  auto bind = [&](auto& fn, const char* symbol) {
    void* p = ::dlsym(lib, symbol);
    if (!p) throw Error(ErrorCode::unsupported, "", "libcurl", std::string("libcurl lacks ") + symbol);
    fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(p);
  };
  bind(api.global_init, "curl_global_init");
  bind(api.easy_init, "curl_easy_init");
  bind(api.easy_reset, "curl_easy_reset");
  bind(api.easy_cleanup, "curl_easy_cleanup");
  bind(api.easy_setopt, "curl_easy_setopt");
  bind(api.easy_perform, "curl_easy_perform");
  bind(api.easy_getinfo, "curl_easy_getinfo");
  bind(api.easy_strerror, "curl_easy_strerror");
  bind(api.slist_append, "curl_slist_append");
  bind(api.slist_free_all, "curl_slist_free_all");
  if (api.global_init(CURL_GLOBAL_DEFAULT) != CURLE_OK)
    throw Error(ErrorCode::network, "", "", "libcurl failed to initialise");
  return api;  // the library stays loaded: handles may outlive any one client
}

// Loaded and initialised once; a failure is reported to every caller (and retried).
const CurlApi& curl_api() {
  static std::mutex mu;
  static std::optional<CurlApi> api;
  const std::lock_guard<std::mutex> lock(mu);
  if (!api) api = open_curl();
  return *api;
}

struct HttpResult {
  CURLcode code = CURLE_OK;
  std::string curl_error;
  long status = 0;
  std::string body;
  std::optional<double> retry_after_s;
  bool too_big = false;
};

struct WriteState {
  std::string* body;
  std::size_t max;
  bool too_big = false;
};

std::size_t on_body(char* data, std::size_t size, std::size_t count, void* user) {
  auto* st = static_cast<WriteState*>(user);
  const std::size_t n = size * count;
  if (st->body->size() + n > st->max) {
    st->too_big = true;
    return 0;  // makes libcurl abort the transfer with CURLE_WRITE_ERROR
  }
  st->body->append(data, n);
  return n;
}

// Only the delta-seconds form of Retry-After is honoured; an HTTP-date falls back to back-off.
std::size_t on_header(char* data, std::size_t size, std::size_t count, void* user) {
  auto* retry_after = static_cast<std::optional<double>*>(user);
  const std::size_t n = size * count;
  const std::string line(data, n);
  const auto colon = line.find(':');
  if (colon != std::string::npos && lower(trim(line.substr(0, colon))) == "retry-after") {
    const std::string v = trim(line.substr(colon + 1));
    char* end = nullptr;
    const double s = std::strtod(v.c_str(), &end);
    if (!v.empty() && end == v.c_str() + v.size() && std::isfinite(s) && s >= 0) *retry_after = s;
  }
  return n;
}

// The URL as messages may show it: user:password@ in the authority becomes ***@.
std::string redact_url(const std::string& url) {
  const auto scheme = url.find("://");
  if (scheme == std::string::npos) return url;
  const std::size_t host = scheme + 3;
  const std::size_t end = std::min(url.find_first_of("/?#", host), url.size());
  const auto at = url.rfind('@', end == 0 ? 0 : end - 1);
  if (at == std::string::npos || at < host) return url;
  return url.substr(0, host) + "***" + url.substr(at);
}

bool retryable_status(long status) { return status == 408 || status == 429 || (status >= 500 && status <= 599); }

bool retryable_transport(CURLcode code) {
  switch (code) {
    case CURLE_COULDNT_CONNECT:
    case CURLE_COULDNT_RESOLVE_HOST:
    case CURLE_OPERATION_TIMEDOUT:
    case CURLE_GOT_NOTHING:
    case CURLE_SEND_ERROR:
    case CURLE_RECV_ERROR:
    case CURLE_PARTIAL_FILE: return true;
    default: return false;
  }
}

std::string format_seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

json messages_json(const std::vector<ChatMessage>& messages) {
  json arr = json::array();
  for (const auto& m : messages) arr.push_back({{"role", m.role}, {"content", m.content}});
  return arr;
}

std::string check_text(const io::JsonField& f) {
  const std::string s = trim(f.string());
  if (s.empty()) f.fail(ErrorCode::parse, "is empty; the reply must give a text");
  return s;
}

}  // namespace

// --- config ------------------------------------------------------------------------------------

LlmConfig parse_llm_config(const json& j, const std::string& file) {
  const io::JsonField root(j, file);
  if (!root.is_object()) root.expected("an object");
  LlmConfig c;
  for (const auto& [key, value] : j.items()) {
    const io::JsonField f = root[key];
    if (key == "base_url")
      c.base_url = f.string();
    else if (key == "model")
      c.model = f.string();
    else if (key == "api_key_env")
      c.api_key_env = f.string();
    else if (key == "connect_timeout_s")
      c.connect_timeout_s = f.number();
    else if (key == "timeout_s")
      c.timeout_s = f.number();
    else if (key == "max_attempts") {
      const long long v = f.integer();
      if (v < 1 || v > 20) f.fail(ErrorCode::invalid, "must be between 1 and 20");
      c.max_attempts = static_cast<int>(v);
    } else if (key == "backoff_initial_s")
      c.backoff_initial_s = f.number();
    else if (key == "backoff_max_s")
      c.backoff_max_s = f.number();
    else if (key == "retry_after_max_s")
      c.retry_after_max_s = f.number();
    else if (key == "jitter")
      c.jitter = f.number();
    else if (key == "jitter_seed") {
      const long long v = f.integer();
      if (v < 0) f.fail(ErrorCode::invalid, "must not be negative");
      c.jitter_seed = static_cast<std::uint64_t>(v);
    } else if (key == "temperature")
      c.temperature = f.number();
    else if (key == "json_mode")
      c.json_mode = f.boolean();
    else if (key == "cache_dir")
      c.cache_dir = f.string();
    else if (key == "offline")
      c.offline = f.boolean();
    else if (key == "max_reply_bytes") {
      const long long v = f.integer();
      if (v < 1) f.fail(ErrorCode::invalid, "must be positive");
      c.max_reply_bytes = static_cast<std::size_t>(v);
    } else
      f.fail(ErrorCode::parse,
          "unknown key (expected one of base_url, model, api_key_env, connect_timeout_s, "
          "timeout_s, max_attempts, backoff_initial_s, backoff_max_s, retry_after_max_s, "
          "jitter, jitter_seed, temperature, json_mode, cache_dir, offline, max_reply_bytes)");
  }
  validate(c, file);
  return c;
}

LlmConfig load_llm_config(const std::string& path) { return parse_llm_config(io::read_json_file(path), path); }

void apply_llm_env(LlmConfig& c) {
  auto env = [](const char* name) -> std::optional<std::string> {
    const char* v = std::getenv(name);
    if (!v || !*v) return std::nullopt;
    return std::string(v);
  };
  auto number = [](const char* name, const std::string& v) {
    char* end = nullptr;
    const double d = std::strtod(v.c_str(), &end);
    if (end != v.c_str() + v.size() || !std::isfinite(d))
      throw Error(ErrorCode::invalid, "environment", name, "expected a number, got '" + excerpt(v, 40) + "'");
    return d;
  };
  if (auto v = env("CSG_LLM_BASE_URL")) c.base_url = *v;
  if (auto v = env("CSG_LLM_MODEL")) c.model = *v;
  if (auto v = env("CSG_LLM_API_KEY_ENV")) c.api_key_env = *v;
  if (auto v = env("CSG_LLM_CACHE_DIR")) c.cache_dir = *v;
  if (auto v = env("CSG_LLM_TIMEOUT_S")) c.timeout_s = number("CSG_LLM_TIMEOUT_S", *v);
  if (auto v = env("CSG_LLM_MAX_ATTEMPTS")) {
    const double d = number("CSG_LLM_MAX_ATTEMPTS", *v);
    if (d != std::floor(d) || d < 1 || d > 20)
      throw Error(ErrorCode::invalid, "environment", "CSG_LLM_MAX_ATTEMPTS", "must be an integer between 1 and 20");
    c.max_attempts = static_cast<int>(d);
  }
  if (auto v = env("CSG_LLM_OFFLINE")) {
    const std::string s = lower(*v);
    if (s == "1" || s == "true" || s == "yes")
      c.offline = true;
    else if (s == "0" || s == "false" || s == "no")
      c.offline = false;
    else
      throw Error(ErrorCode::invalid, "environment", "CSG_LLM_OFFLINE", "expected 1/true/yes or 0/false/no");
  }
  validate(c, "environment");
}

void validate(const LlmConfig& c, const std::string& file) {
  auto bad = [&](const char* field, const std::string& problem) {
    throw Error(ErrorCode::invalid, file, field, problem);
  };
  if (!starts_with(c.base_url, "http://") && !starts_with(c.base_url, "https://"))
    bad("base_url", "must start with http:// or https://, got '" + excerpt(redact_url(c.base_url), 80) + "'");
  if (c.base_url.find_first_of(" \t\r\n") != std::string::npos) bad("base_url", "must not contain white space");
  if (trim(c.model).empty()) bad("model", "must not be empty");
  if (!(c.connect_timeout_s > 0 && c.connect_timeout_s <= 3600)) bad("connect_timeout_s", "must be in (0, 3600] s");
  if (!(c.timeout_s > 0 && c.timeout_s <= 3600)) bad("timeout_s", "must be in (0, 3600] s");
  if (c.max_attempts < 1 || c.max_attempts > 20) bad("max_attempts", "must be between 1 and 20");
  if (!(c.backoff_initial_s >= 0 && c.backoff_initial_s <= 600)) bad("backoff_initial_s", "must be in [0, 600] s");
  if (!(c.backoff_max_s >= 0 && c.backoff_max_s <= 600)) bad("backoff_max_s", "must be in [0, 600] s");
  if (!(c.retry_after_max_s >= 0 && c.retry_after_max_s <= 600)) bad("retry_after_max_s", "must be in [0, 600] s");
  if (!(c.jitter >= 0 && c.jitter <= 1)) bad("jitter", "must be in [0, 1]");
  if (!(c.temperature >= 0 && c.temperature <= 2)) bad("temperature", "must be in [0, 2]");
  if (c.max_reply_bytes == 0) bad("max_reply_bytes", "must be positive");
  if (c.offline && c.cache_dir.empty()) bad("offline", "offline mode needs a cache_dir");
}

std::string chat_completions_url(const LlmConfig& c) {
  std::string base = c.base_url;
  while (!base.empty() && base.back() == '/') base.pop_back();
  if (ends_with(base, "/v1")) return base + "/chat/completions";
  return base + "/v1/chat/completions";
}

// --- reply validation --------------------------------------------------------------------------

json validate_reply_content(
    std::string_view content, const ReplySchema& schema, const std::string& file, const std::string& path) {
  std::string text = trim(content);
  if (starts_with(text, "```") && ends_with(text, "```") && text.size() >= 6) {
    const auto nl = text.find('\n');
    if (nl != std::string::npos && nl < text.size() - 3) text = trim(text.substr(nl + 1, text.size() - 3 - (nl + 1)));
  }
  json parsed;
  try {
    parsed = io::parse_json(text, file);
  } catch (const Error& e) {
    // A reply nested too deep is refused as a limit (the parser never builds it).
    throw Error(e.code() == ErrorCode::limit ? ErrorCode::limit : ErrorCode::parse, file, path,
        "the reply content is not JSON (" + e.problem() + "); it starts with '" + excerpt(text, 80) + "'");
  }
  const io::JsonField root(parsed, file, path);
  if (!root.is_object()) root.expected("a JSON object");
  json out = json::object();
  for (const ReplyField& field : schema) {
    const auto f = root.find(field.name);
    if (!f) {
      if (field.required)
        throw Error(ErrorCode::parse, file, path.empty() ? field.name : path + "." + field.name,
            "is missing; the reply must be an object with this field");
      continue;
    }
    if (field.kind == FieldKind::text) {
      out[field.name] = check_text(*f);
    } else {
      const std::size_t n = f->array_size(kMaxListItems);
      json arr = json::array();
      for (std::size_t i = 0; i < n; ++i) arr.push_back(check_text(f->at(i)));
      out[field.name] = std::move(arr);
    }
  }
  return out;
}

// --- client ------------------------------------------------------------------------------------

struct ChatClient::Impl {
  LlmConfig config;
  std::string url;
  std::string shown;  // url with any credentials redacted: what messages name
  CURL* curl = nullptr;
  std::mt19937_64 rng;
  CallInfo last;

  explicit Impl(LlmConfig c)
      : config(std::move(c)), url(chat_completions_url(config)), shown(redact_url(url)), rng(config.jitter_seed) {}
  ~Impl() {
    if (curl) curl_api().easy_cleanup(curl);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  std::string request_body(const std::vector<ChatMessage>& messages) const {
    json body = {{"model", config.model}, {"messages", messages_json(messages)}, {"temperature", config.temperature}};
    if (config.json_mode) body["response_format"] = {{"type", "json_object"}};
    return body.dump();
  }

  HttpResult post_once(const std::string& body) {
    const CurlApi& api = curl_api();
    if (!curl) {
      curl = api.easy_init();
      if (!curl) throw Error(ErrorCode::network, shown, "", "libcurl could not create a handle");
    } else {
      api.easy_reset(curl);  // keeps the connection cache, drops the options
    }
    HttpResult r;
    WriteState ws{&r.body, config.max_reply_bytes};
    char errbuf[CURL_ERROR_SIZE] = {0};

    curl_slist* headers = nullptr;
    headers = api.slist_append(headers, "Content-Type: application/json");
    headers = api.slist_append(headers, "Accept: application/json");
    headers = api.slist_append(headers, "Expect:");  // no 100-continue round trip
    if (!config.api_key_env.empty()) {
      const char* key = std::getenv(config.api_key_env.c_str());
      if (key && *key) headers = api.slist_append(headers, ("Authorization: Bearer " + std::string(key)).c_str());
    }
    const auto ms = [](double s) { return static_cast<long>(std::ceil(s * 1000.0)); };
    api.easy_setopt(curl, CURLOPT_URL, url.c_str());
#if LIBCURL_VERSION_NUM >= 0x075500  // 7.85 replaced the bit mask by a string
    api.easy_setopt(curl, CURLOPT_PROTOCOLS_STR, "http,https");
#else
    api.easy_setopt(curl, CURLOPT_PROTOCOLS, static_cast<long>(CURLPROTO_HTTP | CURLPROTO_HTTPS));
#endif
    api.easy_setopt(curl, CURLOPT_NOSIGNAL, 1L);
    api.easy_setopt(curl, CURLOPT_POST, 1L);
    api.easy_setopt(curl, CURLOPT_POSTFIELDS, body.data());
    api.easy_setopt(curl, CURLOPT_POSTFIELDSIZE_LARGE, static_cast<curl_off_t>(body.size()));
    api.easy_setopt(curl, CURLOPT_HTTPHEADER, headers);
    api.easy_setopt(curl, CURLOPT_CONNECTTIMEOUT_MS, ms(std::min(config.connect_timeout_s, config.timeout_s)));
    api.easy_setopt(curl, CURLOPT_TIMEOUT_MS, ms(config.timeout_s));
    // A local model server must never be reached through a proxy meant for the internet.
    api.easy_setopt(curl, CURLOPT_NOPROXY, "localhost,127.0.0.1,::1");
    api.easy_setopt(curl, CURLOPT_FOLLOWLOCATION, 0L);
    api.easy_setopt(curl, CURLOPT_WRITEFUNCTION, on_body);
    api.easy_setopt(curl, CURLOPT_WRITEDATA, &ws);
    api.easy_setopt(curl, CURLOPT_HEADERFUNCTION, on_header);
    api.easy_setopt(curl, CURLOPT_HEADERDATA, &r.retry_after_s);
    api.easy_setopt(curl, CURLOPT_ERRORBUFFER, errbuf);
    api.easy_setopt(curl, CURLOPT_USERAGENT, "libcsg-llm/1");

    r.code = api.easy_perform(curl);
    api.easy_getinfo(curl, CURLINFO_RESPONSE_CODE, &r.status);
    api.easy_setopt(curl, CURLOPT_HTTPHEADER, nullptr);
    api.easy_setopt(curl, CURLOPT_ERRORBUFFER, nullptr);
    api.slist_free_all(headers);
    r.too_big = ws.too_big;
    r.curl_error = errbuf[0] ? errbuf : api.easy_strerror(r.code);
    return r;
  }

  // Delay before attempt `next` (2, 3, ...): the server's Retry-After if it sent one (capped),
  // else initial * 2^(next-2) capped at backoff_max_s, shortened by the seeded jitter.
  double delay_before(int next, const std::optional<double>& retry_after) {
    if (retry_after) return std::min(*retry_after, config.retry_after_max_s);
    double d = config.backoff_initial_s * std::pow(2.0, next - 2);
    d = std::min(d, config.backoff_max_s);
    if (config.jitter > 0) {
      std::uniform_real_distribution<double> u(0.0, 1.0);
      d *= 1.0 - config.jitter * u(rng);
    }
    return d;
  }

  std::string complete(const std::vector<ChatMessage>& messages) {
    last = CallInfo{};
    const std::string body = request_body(messages);
    for (int attempt = 1;; ++attempt) {
      last.attempts = attempt;
      HttpResult r = post_once(body);
      last.http_status = static_cast<int>(r.status);
      if (r.too_big)
        throw Error(ErrorCode::limit, shown, "",
            "the reply exceeds max_reply_bytes = " + std::to_string(config.max_reply_bytes) + " bytes");
      std::string failure;
      bool retry = false;
      if (r.code != CURLE_OK) {
        retry = retryable_transport(r.code);
        failure = (r.code == CURLE_OPERATION_TIMEDOUT
                          ? "no complete reply within timeout_s = " + format_seconds(config.timeout_s) + " s"
                          : std::string("request failed")) +
                  " (curl: " + r.curl_error + ")";
      } else if (r.status < 200 || r.status > 299) {
        retry = retryable_status(r.status);
        failure = "HTTP " + std::to_string(r.status) + ": " + excerpt(r.body);
        if (r.status == 401 || r.status == 403) failure += " (is the key in $" + config.api_key_env + " right?)";
      } else {
        return parse_chat_reply(r.body);
      }
      if (!retry || attempt >= config.max_attempts)
        throw Error(ErrorCode::network, shown, "",
            failure + " (after " + std::to_string(attempt) + (attempt == 1 ? " attempt)" : " attempts)"));
      const double d = delay_before(attempt + 1, r.retry_after_s);
      last.slept_s += d;
      if (d > 0) std::this_thread::sleep_for(std::chrono::duration<double>(d));
    }
  }

  std::string parse_chat_reply(const std::string& body) const {
    json j;
    try {
      j = io::parse_json(body, shown);
    } catch (const Error& e) {
      throw Error(e.code() == ErrorCode::limit ? ErrorCode::limit : ErrorCode::parse, shown, "",
          "the reply body is not JSON (" + e.problem() + "): " + excerpt(body));
    }
    const io::JsonField root(j, shown);
    if (!root.is_object()) root.expected("a chat-completions object");
    if (auto err = root.find("error"))
      root.fail(ErrorCode::network, "the server reported an error: " + excerpt(err->raw().dump()));
    const io::JsonField choices = root["choices"];
    if (choices.array_size() == 0) choices.fail(ErrorCode::parse, "is empty; the reply has no answer");
    const io::JsonField content = choices.at(0)["message"]["content"];
    if (!content.raw().is_string()) content.expected("a string");
    std::string text = content.string();
    if (trim(text).empty()) content.fail(ErrorCode::parse, "is empty; the model gave no answer");
    return text;
  }
};

ChatClient::ChatClient(LlmConfig config) {
  validate(config);
  impl_ = std::make_unique<Impl>(std::move(config));
}
ChatClient::~ChatClient() = default;
ChatClient::ChatClient(ChatClient&&) noexcept = default;
ChatClient& ChatClient::operator=(ChatClient&&) noexcept = default;

const LlmConfig& ChatClient::config() const noexcept { return impl_->config; }
const CallInfo& ChatClient::last_call() const noexcept { return impl_->last; }

std::string ChatClient::complete(const std::vector<ChatMessage>& messages) { return impl_->complete(messages); }

std::string ChatClient::cache_key(const std::vector<ChatMessage>& messages) const {
  // nlohmann::json (not ordered_json) sorts object keys, so the text is canonical.
  const json key = {{"model", impl_->config.model}, {"messages", messages_json(messages)},
      {"temperature", impl_->config.temperature}};
  return sha256_hex(key.dump());
}

std::string ChatClient::cache_path(const std::string& key) const {
  if (impl_->config.cache_dir.empty()) return {};
  return (fs::path(impl_->config.cache_dir) / key.substr(0, 2) / (key + ".json")).string();
}

json ChatClient::complete_json(const std::vector<ChatMessage>& messages, const ReplySchema& schema) {
  Impl& m = *impl_;
  const std::string key = cache_key(messages);
  const std::string path = cache_path(key);
  if (!path.empty() && fs::exists(path)) {
    m.last = CallInfo{};
    m.last.from_cache = true;
    m.last.cache_file = path;
    const json entry = io::read_json_file(path);
    const io::JsonField root(entry, path);
    if (!root.is_object()) root.expected("a cache entry object");
    if (root["format"].string() != kCacheFormat)
      root["format"].fail(ErrorCode::version, "is not a csg-llm-cache entry");
    if (root["version"].integer() != kCacheVersion)
      root["version"].fail(ErrorCode::version, "unsupported cache entry version");
    // The key is a hash; comparing the stored request guards against a hand-edited or misplaced file.
    if (root["model"].string() != m.config.model || root["messages"].raw() != messages_json(messages) ||
        root["temperature"].number() != m.config.temperature)
      root.fail(ErrorCode::verify, "the stored request does not match its key; delete the file to ask again");
    const io::JsonField reply = root["reply"];
    if (!reply.is_object()) reply.expected("an object");
    return validate_reply_content(reply.raw().dump(), schema, path, "reply");
  }
  if (m.config.offline)
    throw Error(
        ErrorCode::network, m.shown, "", "offline mode and no cached reply (key " + key + ") in " + m.config.cache_dir);
  const std::string content = m.complete(messages);
  json reply = validate_reply_content(content, schema, m.shown, "choices[0].message.content");
  if (!path.empty()) {
    const json entry = {{"format", kCacheFormat}, {"version", kCacheVersion}, {"key", key}, {"model", m.config.model},
        {"temperature", m.config.temperature}, {"messages", messages_json(messages)}, {"reply", reply}};
    const fs::path dir = fs::path(path).parent_path();
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw Error(ErrorCode::io, dir.string(), "", "cannot create the cache folder: " + ec.message());
    io::write_file_atomic(path, entry.dump(2) + "\n");
    m.last.cache_file = path;
  }
  return reply;
}

}  // namespace csg::llm
