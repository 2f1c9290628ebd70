// Spark-DSG label spaces: the label-name files (YAML, CSV) that name an object layer's semantic labels.
#include "csg/io/spark_dsg.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "csg/io/atomic_file.hpp"
#include "csg/support.hpp"
#include "csg/words.hpp"

#include "spark_dsg_detail.hpp"

namespace csg::io {

using namespace spark_dsg_detail;

namespace {

/// The lines of a text one at a time ("\r\n" or "\n"), without a vector of them: a file of 100 M
/// empty lines must not cost 1.6 GB of line views.
class LineCursor {
 public:
  explicit LineCursor(std::string_view text) : text_(text) {}
  /// The next line and its 1-based number; false after the last.
  bool next(std::string_view& line) {
    if (done_) return false;
    const std::size_t end = text_.find('\n', pos_);
    line = text_.substr(pos_, end == std::string_view::npos ? std::string_view::npos : end - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++number_;
    if (end == std::string_view::npos)
      done_ = true;
    else
      pos_ = end + 1;
    return true;
  }
  std::size_t number() const noexcept { return number_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0, number_ = 0;
  bool done_ = false;
};

/// The line without a `#` comment (one at the start or after white space, outside quotes).
std::string_view strip_comment(std::string_view line) {
  char quote = 0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '#' && (i == 0 || line[i - 1] == ' ' || line[i - 1] == '\t')) {
      return line.substr(0, i);
    }
  }
  return line;
}

std::size_t indent_of(std::string_view line) {
  std::size_t i = 0;
  while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
  return i;
}

/// A YAML scalar as text: quotes removed ('' inside single quotes is one quote).
std::string unquote(std::string_view v) {
  v = trim_space(v);
  if (v.size() >= 2 && (v.front() == '"' || v.front() == '\'') && v.back() == v.front()) {
    const char q = v.front();
    std::string out;
    for (std::size_t i = 1; i + 1 < v.size(); ++i) {
      if (q == '\'' && v[i] == '\'' && i + 2 < v.size() && v[i + 1] == '\'')
        ++i;
      else if (q == '"' && v[i] == '\\' && i + 2 < v.size())
        ++i;
      out += v[i];
    }
    return out;
  }
  return std::string(v);
}

/// Calls `f(piece)` for the pieces of "a: 1, b: 'x, y'" between the commas outside quotes, in
/// order, until `f` returns false; nothing is stored, so a line of 100 M commas costs no memory.
template <class F>
void for_each_flow(std::string_view s, F&& f) {
  char quote = 0;
  std::size_t start = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == ',') {
      if (!f(s.substr(start, i - start))) return;
      start = i + 1;
    }
  }
  (void)f(s.substr(start));
}

class LabelParser {
 public:
  LabelParser(const std::string& file, const Limits& limits) : file_(file), limits_(limits) {}

  void add(std::size_t line, std::string_view label_text, const std::string& name) {
    const std::string where = "line " + std::to_string(line);
    const std::string_view lt = trim_space(label_text);
    std::int64_t label = 0;
    const auto [p, ec] = std::from_chars(lt.data(), lt.data() + lt.size(), label);
    if (lt.empty() || ec != std::errc() || p != lt.data() + lt.size())
      throw Error(ErrorCode::parse, file_, where + ".label", "'" + excerpt(lt) + "' is not an integer label");
    if (name.empty())
      throw Error(
          ErrorCode::invalid, file_, where + ".name", "the name of label " + std::to_string(label) + " is empty");
    if (name.size() > limits_.max_text_bytes)
      throw Error(ErrorCode::limit, file_, where + ".name", "name exceeds the text limit");
    const auto [it, fresh] = names_.emplace(label, name);
    if (!fresh && it->second != name)
      throw Error(ErrorCode::invalid, file_, where + ".label",
          "label " + std::to_string(label) + " is named twice: '" + excerpt(it->second) + "' and '" + excerpt(name) +
              "'");
    if (names_.size() > limits_.max_objects)
      throw Error(
          ErrorCode::limit, file_, where, "more labels than the limit of " + std::to_string(limits_.max_objects));
  }

  LabelNames take() { return std::move(names_); }

 private:
  const std::string& file_;
  const Limits& limits_;
  LabelNames names_;
};

/// One `key: value` pair of a YAML mapping entry.
bool key_value(std::string_view s, std::string_view& key, std::string_view& value) {
  const auto colon = s.find(':');
  if (colon == std::string_view::npos) return false;
  key = trim_space(s.substr(0, colon));
  value = trim_space(s.substr(colon + 1));
  return !key.empty();
}

bool is_label_names_key(std::string_view line) {
  const std::string_view l = strip_comment(line);
  return indent_of(l) == 0 && trim_space(l).starts_with("label_names") &&
         trim_space(trim_space(l).substr(11)).starts_with(":");
}

LabelNames parse_label_yaml(std::string_view text, const std::string& file, const Limits& limits) {
  LineCursor lines(text);
  std::string_view raw;
  bool found = false;
  while (!found && lines.next(raw)) found = is_label_names_key(raw);
  if (!found)
    throw Error(ErrorCode::parse, file, "label_names",
        "no top-level 'label_names:' list (a Hydra label space lists {label, name} entries)");
  const std::size_t key_line = lines.number();
  if (!trim_space(trim_space(strip_comment(raw)).substr(12)).empty())
    throw Error(ErrorCode::parse, file, "line " + std::to_string(key_line),
        "expected the entries of label_names on the following lines ('- {label: N, name: S}')");
  LabelParser out(file, limits);
  // An entry: "- {label: N, name: S}" on one line, or "- label: N" with "name: S" indented below.
  std::size_t entry_line = 0, entry_indent = 0;
  std::string label, name;
  bool have_label = false, have_name = false, open = false;
  auto finish = [&] {
    if (!open) return;
    if (!have_label || !have_name)
      throw Error(ErrorCode::parse, file, "line " + std::to_string(entry_line),
          std::string("a label_names entry needs both 'label' and 'name' (") + (have_label ? "name" : "label") +
              " is missing)");
    out.add(entry_line, label, name);
    open = have_label = have_name = false;
  };
  auto take = [&](std::string_view pair, std::size_t line) {
    std::string_view key, value;
    if (!key_value(pair, key, value))
      throw Error(ErrorCode::parse, file, "line " + std::to_string(line),
          "expected 'key: value', got '" + excerpt(trim_space(pair)) + "'");
    if (key == "label") {
      label = unquote(value);
      have_label = true;
    } else if (key == "name") {
      name = unquote(value);
      have_name = true;
    }
  };
  bool ended = false;  // the list ended at the next top-level key
  while (lines.next(raw)) {
    const std::size_t n = lines.number();
    if (ended) {
      // The rest of the file is ignored, but a second list would be ignored silently too.
      if (is_label_names_key(raw))
        throw Error(ErrorCode::invalid, file, "line " + std::to_string(n),
            "a second top-level 'label_names:' list (the first is at line " + std::to_string(key_line) +
                "); a label space has one");
      continue;
    }
    const std::string_view l = strip_comment(raw);
    if (trim_space(l).empty()) continue;
    const std::size_t ind = indent_of(l);
    const std::string_view body = trim_space(l);
    const bool item = body == "-" || body.starts_with("- ");
    if (ind == 0 && !item) {  // the next top-level key
      ended = true;
      if (is_label_names_key(raw))
        throw Error(ErrorCode::invalid, file, "line " + std::to_string(n),
            "a second top-level 'label_names:' list (the first is at line " + std::to_string(key_line) +
                "); a label space has one");
      continue;
    }
    if (item) {
      finish();
      open = true;
      entry_line = n;
      entry_indent = ind;
      std::string_view rest = trim_space(body.substr(1));
      if (rest.starts_with("{")) {
        if (!rest.ends_with("}"))
          throw Error(ErrorCode::parse, file, "line " + std::to_string(n), "unterminated '{' in a label_names entry");
        for_each_flow(rest.substr(1, rest.size() - 2), [&](std::string_view pair) {
          if (!trim_space(pair).empty()) take(pair, n);
          return true;
        });
        finish();
      } else if (!rest.empty()) {
        take(rest, n);
      }
    } else {
      if (!open || ind <= entry_indent)
        throw Error(ErrorCode::parse, file, "line " + std::to_string(n),
            "expected a label_names entry ('- {label: N, name: S}'), got '" + excerpt(body) + "'");
      take(body, n);
    }
  }
  finish();
  LabelNames names = out.take();
  if (names.empty())
    throw Error(ErrorCode::invalid, file, "label_names",
        "the list has no entries; without labels every object would be 'label_N' (give a label space that names them)");
  return names;
}

LabelNames parse_label_csv(std::string_view text, const std::string& file, const Limits& limits) {
  LineCursor lines(text);
  LabelParser out(file, limits);
  bool first = true;
  std::string_view raw;
  while (lines.next(raw)) {
    const std::string_view l = trim_space(raw);
    if (l.empty() || l.front() == '#') continue;
    const std::string where = "line " + std::to_string(lines.number());
    std::string_view fields[2];
    std::size_t count = 0;
    for_each_flow(l, [&](std::string_view piece) {
      if (count < 2) fields[count] = piece;
      return ++count <= 2;  // a third field is enough to refuse the line
    });
    if (count != 2)
      throw Error(ErrorCode::parse, file, where,
          "expected two comma-separated fields 'label,name', got " + (count > 2 ? std::string("more") : "1"));
    const std::string_view lt = trim_space(fields[0]);
    std::int64_t probe = 0;
    const auto [p, ec] = std::from_chars(lt.data(), lt.data() + lt.size(), probe);
    const bool numeric = !lt.empty() && ec == std::errc() && p == lt.data() + lt.size();
    if (first && !numeric) {  // a header row such as "label,name"
      first = false;
      continue;
    }
    first = false;
    out.add(lines.number(), lt, unquote(fields[1]));
  }
  LabelNames names = out.take();
  if (names.empty())
    throw Error(ErrorCode::invalid, file, "",
        "no 'label,name' rows (an empty file or only a header); without labels every object would be 'label_N'");
  return names;
}

}  // namespace

LabelNames parse_label_names(std::string_view text, const std::string& file, const Limits& limits) {
  check_utf8(text, file);
  std::string lower = std::filesystem::path(file).extension().string();
  std::transform(
      lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  bool yaml = lower == ".yaml" || lower == ".yml";
  if (lower != ".csv" && !yaml) {
    LineCursor lines(text);
    std::string_view l;
    while (!yaml && lines.next(l)) yaml = indent_of(l) == 0 && trim_space(l).starts_with("label_names");
  }
  return yaml ? parse_label_yaml(text, file, limits) : parse_label_csv(text, file, limits);
}

LabelNames load_label_names(const std::string& path, const Limits& limits) {
  return parse_label_names(read_file(path, limits), path, limits);
}

}  // namespace csg::io
