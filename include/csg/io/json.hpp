#pragma once
/// @file io/json.hpp
/// Reading JSON input with errors that name the file and the field, and Eigen <-> JSON.
///
/// Every importer reads through JsonField so that a wrong type or a missing key always becomes
/// `csg::Error{parse, file, "objects[3].box.size", "expected an array of 3 numbers, got a string"}`.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "csg/error.hpp"
#include "csg/geometry.hpp"
#include "csg/limits.hpp"

namespace csg::io {

using json = nlohmann::json;
using ordered_json = nlohmann::ordered_json;

/// Reads a whole file into memory; `.gz` files are inflated. Throws Error(io) if it cannot be
/// read, Error(limit) if it (or its inflated content) exceeds `limits.max_file_bytes`.
std::string read_file(const std::string& path, const Limits& limits = {});

/// What parse_json() does with an object key that appears twice.
enum class DuplicateKeys : std::uint8_t {
  keep_last,  ///< the last value wins (JSON's usual reading)
  reject,     ///< Error(invalid) naming the second one's path ("categories.mug"): for files
              ///< edited by hand, where a repeated key is a mistake that would lose an entry
};

/// Which lexer parse_json(), try_parse_json() and parse_json_with() use.
enum class JsonLexer : std::uint8_t {
  /// simdjson for a text of at most 64 MiB that it accepts, its values handed on as the events
  /// of nlohmann's parser (the same tree, the same duplicate-key rule, the same readers), several
  /// times faster than nlohmann's lexer; nlohmann's parser for anything else, which names any
  /// syntax error as before.
  automatic,
  nlohmann,  ///< nlohmann's parser only (the reference the tests compare with)
};
/// Sets the lexer of this thread's JSON parsing (default automatic); returns the previous one.
JsonLexer set_json_lexer(JsonLexer lexer) noexcept;
/// Whether this build has simdjson (CMake CSG_WITH_SIMDJSON): without it `automatic` is nlohmann.
bool has_fast_json() noexcept;

/// Parses JSON text: the one entry point for every JSON document libcsg reads. Throws
/// Error(parse) naming `file` and the byte offset on a syntax error, Error(parse) for text that
/// is not valid UTF-8, and Error(limit) for text longer than `limits.max_file_bytes` or nested
/// deeper than `limits.max_json_depth` (checked before anything is built, so that a document of
/// 200,000 brackets cannot overflow the stack of code that walks it).
json parse_json(std::string_view text, const std::string& file, const Limits& limits = {},
    DuplicateKeys duplicates = DuplicateKeys::keep_last);

/// parse_json() (its checks, keep_last) that returns the error instead of throwing it: for
/// readers of many small documents (JSON Lines), where a bad line is an expected outcome and an
/// exception per line would cost more than the line. `out` is left null on error.
std::optional<Error> try_parse_json(std::string_view text, const std::string& file, const Limits& limits, json& out);

/// Reads one kind of subtree of a document straight from the parser's events, for data too
/// large to be worth a tree (the pair-count tables of a weights file: a tree of them costs more
/// to build and free than the tables themselves). See parse_json_with().
class SubtreeReader : public nlohmann::json_sax<json> {
 public:
  /// At the start of every object or array outside a taken subtree: true hands this one (from
  /// its start_object() / start_array() event to the matching end) to the reader. `path` is
  /// spelled as JsonField spells paths ("priors.tables[0].counts.targets").
  virtual bool take(const std::string& path) = 0;
  /// The other events are json_sax's; an event that returns false means the reader cannot read
  /// this subtree (a spelling it does not handle, or a value that is wrong): parse_json_with()
  /// then returns nothing, and the caller parses the text the ordinary way, whose reading
  /// reports the error with its field. parse_error() is never called on a reader. The spelling
  /// number_float() gets is empty when simdjson read the text (JsonLexer): read the value.
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override { return false; }
};

/// parse_json() (same checks and limits, an object key seen twice keeps the last value) that
/// hands the subtrees `reader` takes to it and leaves an empty object or array in their place.
/// Returns std::nullopt when the reader gave up; a syntax error throws as in parse_json().
std::optional<json> parse_json_with(
    std::string_view text, const std::string& file, const Limits& limits, SubtreeReader& reader);

/// read_file + parse_json (with the same limits).
json read_json_file(const std::string& path, const Limits& limits = {});

/// Throws Error(parse) naming `file` and the byte offset when `text` is not valid UTF-8: the
/// text formats (label maps, label spaces) end up in JSON output, which must be UTF-8.
void check_utf8(std::string_view text, const std::string& file);

/// True when `text` is valid UTF-8; otherwise false, with the offset of the first bad byte in
/// `bad_at` when given.
bool is_valid_utf8(std::string_view text, std::size_t* bad_at = nullptr) noexcept;

/// `text` with every byte that is not part of valid UTF-8 replaced by U+FFFD: for names made
/// from file names (scene ids), which end up in JSON output and must be UTF-8.
std::string to_valid_utf8(std::string_view text);

/// Name of a JSON value's type for messages ("a string", "an object", ...).
const char* type_name(const json& j) noexcept;

/// A cursor into a JSON document that knows where it is (file + path) for error messages.
class JsonField {
 public:
  JsonField(const json& j, std::string file, std::string path = {}, const Limits* limits = nullptr)
      : j_(&j), file_(std::move(file)), path_(std::move(path)), limits_(limits) {}

  const json& raw() const noexcept { return *j_; }
  const std::string& file() const noexcept { return file_; }
  const std::string& path() const noexcept { return path_; }

  bool is_object() const noexcept { return j_->is_object(); }
  bool is_array() const noexcept { return j_->is_array(); }
  bool is_null() const noexcept { return j_->is_null(); }

  /// True if this is an object with a non-null member `key`.
  bool has(std::string_view key) const;
  /// The member `key`; throws Error(parse) if this is not an object or `key` is missing.
  JsonField operator[](std::string_view key) const;
  /// The member `key` if present and not null.
  std::optional<JsonField> find(std::string_view key) const;
  /// Element i of an array.
  JsonField at(std::size_t i) const;
  /// Array length; throws Error(parse) if this is not an array. Checks `max` (Error(limit)).
  std::size_t array_size(std::size_t max = static_cast<std::size_t>(-1)) const;

  /// A finite number. Error(parse) for a non-number, Error(invalid) for NaN / Inf.
  double number() const;
  /// An integer (a number with no fractional part that fits in int64).
  long long integer() const;
  bool boolean() const;
  /// A string, at most Limits::max_text_bytes long.
  std::string string() const;
  /// `[x, y, z]`.
  Vec3 vec3() const;
  /// `[x, y]`.
  Vec2 vec2() const;
  /// `{"x": .., "y": .., "z": ..}` (AI2-THOR style).
  Vec3 xyz() const;

  /// Throws Error(code, file, path, problem).
  [[noreturn]] void fail(ErrorCode code, const std::string& problem) const;
  /// Throws Error(parse) "expected <what>, got <type>".
  [[noreturn]] void expected(const char* what) const;

 private:
  const json* j_;
  std::string file_;
  std::string path_;
  const Limits* limits_;
};

/// Eigen -> JSON array.
inline ordered_json to_json_array(const Vec3& v) { return ordered_json::array({v.x(), v.y(), v.z()}); }
inline ordered_json to_json_array(const Vec2& v) { return ordered_json::array({v.x(), v.y()}); }

}  // namespace csg::io
