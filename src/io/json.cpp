#include "csg/io/json.hpp"

#ifndef CSG_WITH_SIMDJSON
#define CSG_WITH_SIMDJSON 0
#endif
#if CSG_WITH_SIMDJSON
#include <simdjson.h>
#endif
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

#include "inflate.hpp"

namespace csg::io {

namespace {

bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

// Strict UTF-8 (RFC 3629), as nlohmann's dump and Python's decoder read it: no overlong forms,
// no surrogates, nothing beyond U+10FFFF.
bool valid_utf8(std::string_view s, std::size_t& bad_at) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = p[i];
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t len = 0;
    unsigned char lo = 0x80, hi = 0xBF;  // the range of the second byte
    if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      bad_at = i;
      return false;
    }
    if (i + len > n || p[i + 1] < lo || p[i + 1] > hi) {
      bad_at = i;
      return false;
    }
    for (std::size_t k = 2; k < len; ++k)
      if ((p[i + k] >> 6) != 0x2) {
        bad_at = i;
        return false;
      }
    i += len;
  }
  return true;
}

}  // namespace

std::string read_file(const std::string& path, const Limits& limits) {
  // A folder, FIFO or device is Error(io) before anything is opened; .gz content is inflated
  // member by member with the ratio cap (src/io/inflate.hpp).
  detail::FileBytes in(path, ends_with(path, ".gz"), limits, limits.max_file_bytes);
  std::string out;
  if (!in.compressed()) {
    if (in.file_size() > limits.max_file_bytes)
      throw Error(ErrorCode::limit, path, "",
          "file size " + std::to_string(in.file_size()) + " exceeds the limit of " +
              std::to_string(limits.max_file_bytes) + " bytes");
    out.resize(static_cast<std::size_t>(in.file_size()));
    std::size_t have = 0;
    for (;;) {
      if (have == out.size()) {
        // The file grew while it was read: read on, within the limit.
        char more[4096];
        const std::size_t n = in.read(more, sizeof more);
        if (n == 0) break;
        if (out.size() + n > limits.max_file_bytes)
          throw Error(ErrorCode::limit, path, "",
              "file grew beyond the limit of " + std::to_string(limits.max_file_bytes) + " bytes while it was read");
        out.append(more, n);
        have += n;
        continue;
      }
      const std::size_t n = in.read(out.data() + have, out.size() - have);
      if (n == 0) break;
      have += n;
    }
    out.resize(have);
    return out;
  }
  char buf[1 << 16];
  for (;;) {
    const std::size_t n = in.read(buf, sizeof buf);
    if (n == 0) break;
    out.append(buf, n);
  }
  return out;
}

namespace {

// Depth check and node count in one pass; the count feeds the memory estimate of the tree.
std::size_t scan_json(std::string_view text, const std::string& file, std::size_t max_depth) {
  std::size_t depth = 0, nodes = 1;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      ++nodes;
      if (++depth > max_depth)
        throw Error(ErrorCode::limit, file, "",
            "JSON nested more than " + std::to_string(max_depth) + " levels deep (at byte " + std::to_string(i) + ")");
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    } else if (c == ',' || c == ':') {
      ++nodes;
    }
  }
  return nodes;
}

// Bytes this process may still allocate: what is left of its address-space limit (ulimit -v)
// and the system's available memory, whichever is smaller; 0 when unknown.
double available_memory() {
  double avail = 0;
  struct rlimit rl {};
  if (::getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY) {
    long pages = 0;
    if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
      if (std::fscanf(f, "%ld", &pages) != 1) pages = 0;
      std::fclose(f);
    }
    const double used = static_cast<double>(pages) * static_cast<double>(::sysconf(_SC_PAGESIZE));
    avail = std::max(0.0, static_cast<double>(rl.rlim_cur) - used);
  }
  if (std::FILE* f = std::fopen("/proc/meminfo", "r")) {
    char line[256];
    while (std::fgets(line, sizeof line, f)) {
      unsigned long long kb = 0;
      if (std::sscanf(line, "MemAvailable: %llu kB", &kb) == 1) {
        const double m = static_cast<double>(kb) * 1024.0;
        avail = avail > 0 ? std::min(avail, m) : m;
        break;
      }
    }
    std::fclose(f);
  }
  return avail;
}

}  // namespace

namespace {

// nlohmann's messages start with "[json.exception.parse_error.101] parse error at line 1, column 5: ...".
Error malformed_error(std::string_view text, const std::string& file, int id, const std::string& what) {
  const auto pos = what.find("] ");
  const std::string message = pos == std::string::npos ? what : what.substr(pos + 2);
  // Out-of-range literals such as 1e400 (nlohmann's out_of_range.406): well-formed, but no
  // finite number, which is what every numeric field requires.
  if (id == 406) return Error(ErrorCode::invalid, file, "", "number out of range (" + message + ")");
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos)
    return Error(ErrorCode::parse, file, "", "malformed JSON (the file is empty)");
  return Error(ErrorCode::parse, file, "", "malformed JSON (" + message + ")");
}

[[noreturn]] void malformed(std::string_view text, const std::string& file, int id, const std::string& what) {
  throw malformed_error(text, file, id, what);
}

/// nlohmann's tree built from its SAX events, with what its own builder lacks: an object key
/// seen twice is recorded with its path (the DOM would keep the last silently). Same tree as
/// json::parse() otherwise.
class TreeBuilder final : public nlohmann::json_sax<json> {
 public:
  explicit TreeBuilder(json& root, SubtreeReader* reader = nullptr) : root_(root), reader_(reader) {}

  // Inside a subtree the reader took (depth_ > 0) every event goes to the reader.
  bool null() override { return depth_ ? forward(reader_->null()) : put(nullptr); }
  bool boolean(bool v) override { return depth_ ? forward(reader_->boolean(v)) : put(v); }
  bool number_integer(number_integer_t v) override { return depth_ ? forward(reader_->number_integer(v)) : put(v); }
  bool number_unsigned(number_unsigned_t v) override { return depth_ ? forward(reader_->number_unsigned(v)) : put(v); }
  bool number_float(number_float_t v, const string_t& s) override {
    return depth_ ? forward(reader_->number_float(v, s)) : put(v);
  }
  bool string(string_t& v) override { return depth_ ? forward(reader_->string(v)) : put(std::move(v)); }
  bool binary(binary_t& v) override { return depth_ ? forward(reader_->binary(v)) : put(json::binary(std::move(v))); }
  bool start_object(std::size_t n) override { return start(json::object(), n); }
  bool start_array(std::size_t n) override { return start(json::array(), n); }
  bool end_object() override { return end(true); }
  bool end_array() override { return end(false); }
  bool key(string_t& k) override {
    if (depth_) return forward(reader_->key(k));
    auto& obj = stack_.back().value->get_ref<json::object_t&>();
    const auto [it, inserted] = obj.try_emplace(std::move(k));  // k stays whole when present
    if (!inserted && duplicate_.empty()) duplicate_ = path_to(it->first);
    slot_ = &it->second;
    slot_key_ = &it->first;
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) override {
    error_id_ = e.id;
    error_ = e.what();
    return false;
  }

  /// The reader returned false for one of its events.
  bool reader_gave_up() const noexcept { return gave_up_; }
  const std::string& duplicate() const noexcept { return duplicate_; }
  int error_id() const noexcept { return error_id_; }
  const std::string& error() const noexcept { return error_; }

 private:
  struct Frame {
    json* value;
    const std::string* key;  ///< its key in the enclosing object, or null (array element / root)
    std::size_t index;       ///< its index in the enclosing array
  };

  template <class V>
  json* place(V&& v) {
    if (stack_.empty()) {
      root_ = json(std::forward<V>(v));
      return &root_;
    }
    json& top = *stack_.back().value;
    if (top.is_array()) {
      auto& arr = top.get_ref<json::array_t&>();
      arr.emplace_back(std::forward<V>(v));
      return &arr.back();
    }
    *slot_ = json(std::forward<V>(v));
    return slot_;
  }
  template <class V>
  bool put(V&& v) {
    (void)place(std::forward<V>(v));
    return true;
  }
  bool open(json v) {
    const bool in_array = !stack_.empty() && stack_.back().value->is_array();
    const std::string* key = stack_.empty() || in_array ? nullptr : slot_key_;
    const std::size_t index = in_array ? stack_.back().value->size() : 0;
    stack_.push_back({place(std::move(v)), key, index});
    return true;
  }
  bool close() {
    stack_.pop_back();
    return true;
  }
  bool start(json empty, std::size_t n) {
    const bool object = empty.is_object();
    if (depth_ == 0 && reader_ && reader_->take(path_of_next())) {
      (void)place(std::move(empty));  // what the tree keeps of the subtree
      depth_ = 1;
      return forward(object ? reader_->start_object(n) : reader_->start_array(n));
    }
    if (depth_ == 0) return open(std::move(empty));
    ++depth_;
    return forward(object ? reader_->start_object(n) : reader_->start_array(n));
  }
  bool end(bool object) {
    if (depth_ == 0) return close();
    --depth_;
    return forward(object ? reader_->end_object() : reader_->end_array());
  }
  bool forward(bool ok) {
    if (!ok) gave_up_ = true;
    return ok;
  }
  // The path of the value about to be placed.
  std::string path_of_next() const {
    if (stack_.empty()) return "";
    if (!stack_.back().value->is_array()) return path_to(*slot_key_);
    return frames_path() + "[" + std::to_string(stack_.back().value->size()) + "]";
  }
  // The path of `key` in the innermost object, as JsonField spells paths ("pairs[3].a").
  std::string path_to(const std::string& key) const {
    const std::string p = frames_path();
    return p + (p.empty() ? "" : ".") + key;
  }
  // The path of the innermost open object or array.
  std::string frames_path() const {
    std::string p;
    for (std::size_t i = 1; i < stack_.size(); ++i) {
      if (stack_[i].key) {
        if (!p.empty()) p += '.';
        p += *stack_[i].key;
      } else {
        p += '[';
        p += std::to_string(stack_[i].index);
        p += ']';
      }
    }
    return p;
  }

  json& root_;
  SubtreeReader* reader_ = nullptr;
  std::size_t depth_ = 0;  // nesting inside the subtree the reader took
  bool gave_up_ = false;
  std::vector<Frame> stack_;
  json* slot_ = nullptr;
  const std::string* slot_key_ = nullptr;
  std::string duplicate_;
  std::string error_;
  int error_id_ = 0;
};

}  // namespace

namespace {

/// The first syntax error of a document, from nlohmann's SAX events (no tree, no exception).
struct ErrorCollector final : nlohmann::json_sax<json> {
  int id = 0;
  std::string what;
  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return true; }
  bool key(string_t&) override { return true; }
  bool end_object() override { return true; }
  bool start_array(std::size_t) override { return true; }
  bool end_array() override { return true; }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) override {
    id = e.id;
    what = e.what();
    return false;
  }
};

// parse_json()'s checks before anything is built: size, depth, the tree's memory, UTF-8.
void check_before_parse(std::string_view text, const std::string& file, const Limits& limits) {
  if (text.size() > limits.max_file_bytes)
    throw Error(ErrorCode::limit, file, "",
        "JSON text of " + std::to_string(text.size()) + " bytes exceeds the limit of " +
            std::to_string(limits.max_file_bytes) + " bytes");
  // The tree costs about 48 bytes per value (nodes, vector slack, and the stack nlohmann's
  // destructor needs: allocating that inside a noexcept destructor is std::terminate, so the
  // tree must never be built where it cannot be freed).
  const std::size_t nodes = scan_json(text, file, limits.max_json_depth);
  const double need = 48.0 * static_cast<double>(nodes) + static_cast<double>(text.size());
  if (need > 64.0 * (1 << 20)) {
    const double avail = available_memory();
    const double budget = avail > 0 ? std::min(avail, static_cast<double>(limits.max_work_bytes))
                                    : static_cast<double>(limits.max_work_bytes);
    if (need > budget)
      throw Error(ErrorCode::limit, file, "",
          "parsing this JSON (" + std::to_string(nodes) + " values) needs about " +
              std::to_string(static_cast<long long>(need / (1 << 20))) + " MiB, more than the " +
              std::to_string(static_cast<long long>(budget / (1 << 20))) +
              " MiB available (memory left to this process, max_work_bytes)");
  }
  std::size_t bad = 0;
  if (!valid_utf8(text, bad)) throw Error(ErrorCode::parse, file, "", "not valid UTF-8 at byte " + std::to_string(bad));
}

thread_local JsonLexer t_lexer = JsonLexer::automatic;

// Texts above this are parsed by nlohmann's lexer: simdjson's DOM reserves about 14 bytes per
// byte of text (tape, structural index, string buffer), too much to hold for a huge document.
constexpr std::size_t kFastJsonMaxBytes = std::size_t{64} << 20;

#if CSG_WITH_SIMDJSON
// nlohmann reads "-0" as a signed integer, simdjson as the 0 any other integer 0 is: a text
// with it (or with "-0" inside a string, which costs only the speed) takes nlohmann's path.
bool has_minus_zero_integer(std::string_view t) {
  for (std::size_t at = t.find("-0"); at != std::string_view::npos; at = t.find("-0", at + 2)) {
    const char next = at + 2 < t.size() ? t[at + 2] : ' ';
    if (next != '.' && next != 'e' && next != 'E') return true;
  }
  return false;
}

// The events nlohmann's parser would send for `e` (check_before_parse() has bounded the depth).
// False when the handler stopped, as sax_parse() returns.
bool replay(simdjson::dom::element e, nlohmann::json_sax<json>& sax) {
  using Type = simdjson::dom::element_type;
  static const std::string no_lexeme;                          // no handler here reads a number's spelling
  constexpr auto unknown_size = static_cast<std::size_t>(-1);  // what nlohmann's parser passes
  switch (e.type()) {
    case Type::OBJECT: {
      if (!sax.start_object(unknown_size)) return false;
      for (const simdjson::dom::key_value_pair kv : simdjson::dom::object(e)) {
        std::string key(kv.key);
        if (!sax.key(key) || !replay(kv.value, sax)) return false;
      }
      return sax.end_object();
    }
    case Type::ARRAY: {
      if (!sax.start_array(unknown_size)) return false;
      for (const simdjson::dom::element v : simdjson::dom::array(e))
        if (!replay(v, sax)) return false;
      return sax.end_array();
    }
    case Type::STRING: {
      std::string v{std::string_view(e)};
      return sax.string(v);
    }
    case Type::INT64: {
      // nlohmann's parser: a non-negative integer is unsigned, a negative one signed.
      const auto v = static_cast<std::int64_t>(e);
      return v >= 0 ? sax.number_unsigned(static_cast<std::uint64_t>(v)) : sax.number_integer(v);
    }
    case Type::UINT64: return sax.number_unsigned(static_cast<std::uint64_t>(e));
    case Type::DOUBLE: return sax.number_float(static_cast<double>(e), no_lexeme);
    case Type::BOOL: return sax.boolean(static_cast<bool>(e));
    case Type::NULL_VALUE: return sax.null();
  }
  return false;
}

#endif

// sax_parse() of `text` by simdjson: nullopt when simdjson does not take the text (a syntax
// error among others: nlohmann's parser then reads it and reports the error), else whether the
// handler took every event.
std::optional<bool> fast_sax_parse(std::string_view text, nlohmann::json_sax<json>& sax) {
#if !CSG_WITH_SIMDJSON
  (void)text, (void)sax, (void)kFastJsonMaxBytes;
  return std::nullopt;
#else
  if (t_lexer != JsonLexer::automatic || text.size() > kFastJsonMaxBytes || has_minus_zero_integer(text))
    return std::nullopt;
  // One parser per thread for the many small documents of a JSON Lines file; a large document
  // gets its own, freed after it.
  constexpr std::size_t kKeptCapacity = std::size_t{1} << 20;
  thread_local simdjson::dom::parser kept(kKeptCapacity);
  simdjson::dom::parser own;
  simdjson::dom::parser& parser = text.size() <= kKeptCapacity ? kept : own;
  const simdjson::padded_string padded(text);
  simdjson::dom::element root;
  if (parser.parse(padded).get(root) != simdjson::SUCCESS) return std::nullopt;
  return replay(root, sax);
#endif
}

}  // namespace

JsonLexer set_json_lexer(JsonLexer lexer) noexcept { return std::exchange(t_lexer, lexer); }

bool has_fast_json() noexcept { return CSG_WITH_SIMDJSON != 0; }

std::optional<json> parse_json_with(
    std::string_view text, const std::string& file, const Limits& limits, SubtreeReader& reader) {
  check_before_parse(text, file, limits);
  json root;
  TreeBuilder builder(root, &reader);
  if (const std::optional<bool> took = fast_sax_parse(text, builder)) {
    if (!*took) return std::nullopt;  // only the reader stops a text simdjson accepted
    return root;
  }
  if (!json::sax_parse(text.begin(), text.end(), &builder)) {
    if (builder.reader_gave_up()) return std::nullopt;
    malformed(text, file, builder.error_id(), builder.error());
  }
  return root;
}

json parse_json(std::string_view text, const std::string& file, const Limits& limits, DuplicateKeys duplicates) {
  if (duplicates == DuplicateKeys::reject) {
    check_before_parse(text, file, limits);
    json root;
    TreeBuilder builder(root);
    if (!fast_sax_parse(text, builder) && !json::sax_parse(text.begin(), text.end(), &builder))
      malformed(text, file, builder.error_id(), builder.error());
    if (!builder.duplicate().empty()) throw Error(ErrorCode::invalid, file, builder.duplicate(), "duplicate key");
    return root;
  }
  json j;
  if (auto e = try_parse_json(text, file, limits, j)) throw *e;
  return j;
}

std::optional<Error> try_parse_json(std::string_view text, const std::string& file, const Limits& limits, json& out) {
  out = json();
  try {
    check_before_parse(text, file, limits);
  } catch (const Error& e) {
    return e;
  }
  {
    // The tree nlohmann's parser builds (the last of a repeated key wins, as in TreeBuilder).
    json root;
    TreeBuilder builder(root);
    if (fast_sax_parse(text, builder)) {
      out = std::move(root);
      return std::nullopt;
    }
  }
  // Without exceptions: a file of millions of bad lines would otherwise spend most of its time
  // unwinding nlohmann's exception, then ours.
  out = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (!out.is_discarded()) return std::nullopt;
  ErrorCollector why;
  (void)json::sax_parse(text.begin(), text.end(), &why);
  out = json();
  return malformed_error(text, file, why.id, why.what.empty() ? std::string("] invalid JSON") : why.what);
}

json read_json_file(const std::string& path, const Limits& limits) {
  return parse_json(read_file(path, limits), path, limits);
}

bool is_valid_utf8(std::string_view text, std::size_t* bad_at) noexcept {
  std::size_t bad = 0;
  const bool ok = valid_utf8(text, bad);
  if (!ok && bad_at) *bad_at = bad;
  return ok;
}

std::string to_valid_utf8(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  while (!text.empty()) {
    std::size_t bad = 0;
    if (valid_utf8(text, bad)) {
      out.append(text);
      break;
    }
    out.append(text.substr(0, bad));
    out += "\xEF\xBF\xBD";
    text.remove_prefix(bad + 1);
  }
  return out;
}

void check_utf8(std::string_view text, const std::string& file) {
  std::size_t bad = 0;
  if (!valid_utf8(text, bad)) throw Error(ErrorCode::parse, file, "", "not valid UTF-8 at byte " + std::to_string(bad));
}

const char* type_name(const json& j) noexcept {
  switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::object: return "an object";
    case json::value_t::array: return "an array";
    case json::value_t::string: return "a string";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float: return "a number";
    case json::value_t::binary: return "binary data";
    case json::value_t::discarded: break;
  }
  return "an invalid value";
}

void JsonField::fail(ErrorCode code, const std::string& problem) const { throw Error(code, file_, path_, problem); }

void JsonField::expected(const char* what) const {
  fail(ErrorCode::parse, std::string("expected ") + what + ", got " + type_name(*j_));
}

bool JsonField::has(std::string_view key) const {
  if (!j_->is_object()) return false;
  const auto it = j_->find(key);
  return it != j_->end() && !it->is_null();
}

JsonField JsonField::operator[](std::string_view key) const {
  if (!j_->is_object()) expected("an object");
  const auto it = j_->find(key);
  const std::string child = path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  if (it == j_->end()) throw Error(ErrorCode::parse, file_, child, "required field is missing");
  return JsonField(*it, file_, child, limits_);
}

std::optional<JsonField> JsonField::find(std::string_view key) const {
  if (!j_->is_object()) expected("an object");
  const auto it = j_->find(key);
  if (it == j_->end() || it->is_null()) return std::nullopt;
  return JsonField(*it, file_, path_.empty() ? std::string(key) : path_ + "." + std::string(key), limits_);
}

JsonField JsonField::at(std::size_t i) const {
  if (!j_->is_array()) expected("an array");
  if (i >= j_->size()) fail(ErrorCode::parse, "index " + std::to_string(i) + " out of range");
  return JsonField((*j_)[i], file_, path_ + "[" + std::to_string(i) + "]", limits_);
}

std::size_t JsonField::array_size(std::size_t max) const {
  if (!j_->is_array()) expected("an array");
  if (j_->size() > max)
    fail(ErrorCode::limit,
        "array of " + std::to_string(j_->size()) + " elements exceeds the limit of " + std::to_string(max));
  return j_->size();
}

double JsonField::number() const {
  if (!j_->is_number()) expected("a number");
  const double v = j_->get<double>();
  if (!std::isfinite(v)) fail(ErrorCode::invalid, "number is not finite");
  return v;
}

long long JsonField::integer() const {
  if (!j_->is_number()) expected("an integer");
  if (j_->is_number_integer()) return j_->get<long long>();
  if (j_->is_number_unsigned()) {
    const auto u = j_->get<unsigned long long>();
    if (u > static_cast<unsigned long long>(std::numeric_limits<long long>::max()))
      fail(ErrorCode::invalid, "integer too large");
    return static_cast<long long>(u);
  }
  const double v = j_->get<double>();
  if (!std::isfinite(v) || v != std::floor(v) || std::abs(v) > 9e15) expected("an integer");
  return static_cast<long long>(v);
}

bool JsonField::boolean() const {
  if (!j_->is_boolean()) expected("a boolean");
  return j_->get<bool>();
}

std::string JsonField::string() const {
  if (!j_->is_string()) expected("a string");
  const auto& s = j_->get_ref<const std::string&>();
  const std::size_t max = limits_ ? limits_->max_text_bytes : Limits{}.max_text_bytes;
  if (s.size() > max)
    fail(ErrorCode::limit,
        "string of " + std::to_string(s.size()) + " bytes exceeds the limit of " + std::to_string(max));
  return s;
}

Vec3 JsonField::vec3() const {
  if (!j_->is_array() || j_->size() != 3) expected("an array of 3 numbers");
  return Vec3(at(0).number(), at(1).number(), at(2).number());
}

Vec2 JsonField::vec2() const {
  if (!j_->is_array() || j_->size() != 2) expected("an array of 2 numbers");
  return Vec2(at(0).number(), at(1).number());
}

Vec3 JsonField::xyz() const {
  if (!j_->is_object()) expected("an object {\"x\", \"y\", \"z\"}");
  return Vec3((*this)["x"].number(), (*this)["y"].number(), (*this)["z"].number());
}

}  // namespace csg::io
