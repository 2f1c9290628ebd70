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

namespace csg::io {

namespace {

// ---- label files --------------------------------------------------------------------------------

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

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

/// At most the first 60 bytes of input text quoted in a message: a message never copies a
/// 100 MB line.
std::string excerpt(std::string_view s) {
  constexpr std::size_t kMax = 60;
  if (s.size() <= kMax) return std::string(s);
  return std::string(s.substr(0, kMax)) + "... (" + std::to_string(s.size()) + " bytes)";
}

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
  v = trim(v);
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
    const std::string_view lt = trim(label_text);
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
  key = trim(s.substr(0, colon));
  value = trim(s.substr(colon + 1));
  return !key.empty();
}

bool is_label_names_key(std::string_view line) {
  const std::string_view l = strip_comment(line);
  return indent_of(l) == 0 && trim(l).starts_with("label_names") && trim(trim(l).substr(11)).starts_with(":");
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
  if (!trim(trim(strip_comment(raw)).substr(12)).empty())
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
          "expected 'key: value', got '" + excerpt(trim(pair)) + "'");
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
    if (trim(l).empty()) continue;
    const std::size_t ind = indent_of(l);
    const std::string_view body = trim(l);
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
      std::string_view rest = trim(body.substr(1));
      if (rest.starts_with("{")) {
        if (!rest.ends_with("}"))
          throw Error(ErrorCode::parse, file, "line " + std::to_string(n), "unterminated '{' in a label_names entry");
        for_each_flow(rest.substr(1, rest.size() - 2), [&](std::string_view pair) {
          if (!trim(pair).empty()) take(pair, n);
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
    const std::string_view l = trim(raw);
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
    const std::string_view lt = trim(fields[0]);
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

// ---- reading a graph ----------------------------------------------------------------------------

constexpr std::int64_t kObjectsLayer = 2, kPlacesLayer = 3, kRoomsLayer = 4;
constexpr double kMaxCoordinate = 1e5;  // 100 km, as core validate(): beyond is a unit or parse error

std::string symbol_label(std::uint64_t id) {
  const auto c = static_cast<unsigned char>(id >> 56);
  const std::uint64_t index = id & ((std::uint64_t{1} << 56) - 1);
  if (c > 0x20 && c < 0x7f) return std::string(1, static_cast<char>(c)) + "(" + std::to_string(index) + ")";
  return std::to_string(id);
}

/// The inverse of symbol_label for "O(12)"; false for anything else.
bool parse_symbol(std::string_view s, std::uint64_t& id) {
  if (s.size() < 4 || s[1] != '(' || s.back() != ')') return false;
  const auto c = static_cast<unsigned char>(s[0]);
  if (c <= 0x20 || c >= 0x7f) return false;
  std::uint64_t index = 0;
  const std::string_view digits = s.substr(2, s.size() - 3);
  const auto [p, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
  if (ec != std::errc() || p != digits.data() + digits.size() || index >= (std::uint64_t{1} << 56)) return false;
  if (digits.size() > 1 && digits.front() == '0') return false;  // "O(07)" would not read back as written
  id = (std::uint64_t{c} << 56) | index;
  return true;
}

std::uint64_t read_node_id(const JsonField& f) {
  const json& j = f.raw();
  if (j.is_number_unsigned()) return j.get<std::uint64_t>();
  if (j.is_number_integer()) {
    const auto v = j.get<std::int64_t>();
    if (v < 0) f.fail(ErrorCode::invalid, "a node id must not be negative");
    return static_cast<std::uint64_t>(v);
  }
  f.expected("a node id (an unsigned integer)");
}

/// A label as Spark-DSG writes it: an integer; none when absent, null, or the uint32 maximum that
/// Spark-DSG stores for "no label".
std::optional<std::int64_t> read_label(const JsonField& a) {
  const auto l = a.find("semantic_label");
  if (!l) return std::nullopt;
  const json& j = l->raw();
  std::int64_t label = 0;
  if (j.is_number_unsigned()) {
    const auto u = j.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
      l->fail(ErrorCode::invalid, "label too large");
    label = static_cast<std::int64_t>(u);
  } else {
    label = l->integer();
  }
  if (label == std::numeric_limits<std::uint32_t>::max()) return std::nullopt;
  return label;
}

/// Adds label -> name to a graph's label space; a label named twice differently is
/// Error(invalid), as in label files (the last name silently won).
void put_label(LabelNames& out, std::int64_t label, std::string name, const JsonField& at) {
  const auto [it, fresh] = out.emplace(label, name);
  if (!fresh && it->second != name)
    at.fail(ErrorCode::invalid, "label " + std::to_string(label) + " is named twice: '" + excerpt(it->second) +
                                    "' and '" + excerpt(name) + "'");
}

/// A label space: {"<label>": "name"} or Spark-DSG's own [[label, "name"], ...].
LabelNames read_labelspace(const JsonField& f) {
  LabelNames out;
  if (f.is_object()) {
    for (auto it = f.raw().begin(); it != f.raw().end(); ++it) {
      const JsonField name = f[it.key()];
      std::int64_t label = 0;
      const std::string& key = it.key();
      const auto [p, ec] = std::from_chars(key.data(), key.data() + key.size(), label);
      if (key.empty() || ec != std::errc() || p != key.data() + key.size())
        name.fail(ErrorCode::parse, "label space key '" + excerpt(key) + "' is not an integer label");
      put_label(out, label, name.string(), name);
    }
    return out;
  }
  const std::size_t n = f.array_size(1'000'000);
  for (std::size_t i = 0; i < n; ++i) {
    const JsonField e = f.at(i);
    if (!e.is_array() || e.raw().size() != 2) e.expected("a [label, name] pair");
    put_label(out, e.at(0).integer(), e.at(1).string(), e);
  }
  return out;
}

Vec3 read_quaternion_rotated_half_extents(const JsonField& q, const Vec3& half) {
  double w = q["w"].number(), x = q["x"].number(), y = q["y"].number(), z = q["z"].number();
  // Scaled by the largest component first: the squares of components of 1e200 overflow to
  // infinity, which left the box unrotated.
  const double m = std::max({std::abs(w), std::abs(x), std::abs(y), std::abs(z)});
  if (!(m > 0.0)) q.fail(ErrorCode::invalid, "the rotation quaternion is zero");
  w /= m, x /= m, y /= m, z /= m;
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  if (!(m * n > 1e-9)) q.fail(ErrorCode::invalid, "the rotation quaternion is zero");
  const double a = w / n, b = x / n, c = y / n, d = z / n;
  Eigen::Matrix3d r;
  r << 1 - 2 * (c * c + d * d), 2 * (b * c - a * d), 2 * (b * d + a * c),  //
      2 * (b * c + a * d), 1 - 2 * (b * b + d * d), 2 * (c * d - a * b),   //
      2 * (b * d - a * c), 2 * (c * d + a * b), 1 - 2 * (b * b + c * c);
  return r.cwiseAbs() * half;
}

/// A Spark-DSG bounding box as an axis-aligned Box; `position` is the node's position (the box
/// of an INVALID bounding box is empty there).
Box read_box(const JsonField& bb, const Vec3& position) {
  if (!bb.is_object()) bb.expected("an object {type, dimensions, world_P_center, world_R_center}");
  std::string type = "INVALID";
  if (auto t = bb.find("type")) {
    if (t->raw().is_number()) {
      static const char* kTypes[] = {"INVALID", "AABB", "OBB", "RAABB"};
      const long long k = t->integer();
      if (k < 0 || k > 3) t->fail(ErrorCode::invalid, "unknown bounding box type " + std::to_string(k));
      type = kTypes[k];
    } else {
      type = t->string();
    }
  }
  if (type == "INVALID") return Box{position, Vec3::Zero()};
  if (type != "AABB" && type != "OBB" && type != "RAABB")
    bb["type"].fail(ErrorCode::invalid, "unknown bounding box type '" + type + "' (INVALID, AABB, OBB or RAABB)");
  Vec3 dims = Vec3::Zero();
  std::optional<Vec3> lo, hi;
  if (bb.has("min") && bb.has("max")) {
    lo = bb["min"].vec3();
    hi = bb["max"].vec3();
  }
  if (bb.has("dimensions")) {
    dims = bb["dimensions"].vec3();
    if ((dims.array() < 0).any()) bb["dimensions"].fail(ErrorCode::invalid, "box dimensions must be >= 0");
  } else if (lo) {
    dims = *hi - *lo;
    if ((dims.array() < 0).any()) bb["max"].fail(ErrorCode::invalid, "box max is below its min");
  } else {
    (void)bb["dimensions"].vec3();  // throws: missing, or not 3 numbers (Spark-DSG writes null for NaN)
  }
  Vec3 center = position;
  if (bb.has("world_P_center"))
    center = bb["world_P_center"].vec3();
  else if (lo)
    center = 0.5 * (*lo + *hi);
  else
    (void)bb["world_P_center"].vec3();  // throws: missing or malformed
  Vec3 size = dims;
  if (type != "AABB") {
    if (auto q = bb.find("world_R_center")) size = 2.0 * read_quaternion_rotated_half_extents(*q, 0.5 * dims);
  }
  return Box{center, size};
}

struct Node {
  std::uint64_t id = 0;
  std::int64_t layer = 0, partition = 0;
  std::size_t index = 0;  // position in "nodes"
};

/// Ids for a set of nodes: their names when all are set and distinct, else their symbols.
std::vector<std::string> node_ids(const std::vector<std::pair<std::uint64_t, std::string>>& nodes) {
  std::unordered_set<std::string> seen;
  bool names_ok = true;
  for (const auto& [id, name] : nodes) names_ok = names_ok && !name.empty() && seen.insert(name).second;
  std::vector<std::string> out;
  out.reserve(nodes.size());
  for (const auto& [id, name] : nodes) out.push_back(names_ok ? name : symbol_label(id));
  return out;
}

std::string scene_id_from_path(const std::string& file) {
  std::string stem = std::filesystem::path(file).filename().string();
  for (const char* ext : {".gz", ".json"})
    if (stem.ends_with(ext)) stem.resize(stem.size() - std::char_traits<char>::length(ext));
  return stem;
}

std::string label_name(const LabelNames& names, std::optional<std::int64_t> label) {
  if (!label) return "unknown";
  const auto it = names.find(*label);
  return it != names.end() ? it->second : "label_" + std::to_string(*label);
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
    while (!yaml && lines.next(l)) yaml = indent_of(l) == 0 && trim(l).starts_with("label_names");
  }
  return yaml ? parse_label_yaml(text, file, limits) : parse_label_csv(text, file, limits);
}

LabelNames load_label_names(const std::string& path, const Limits& limits) {
  return parse_label_names(read_file(path, limits), path, limits);
}

bool is_spark_dsg_document(const json& doc) noexcept {
  if (!doc.is_object()) return false;
  if (doc.contains("SPARK_DSG_header")) return true;
  const auto nodes = doc.find("nodes"), edges = doc.find("edges");
  return nodes != doc.end() && nodes->is_array() && edges != doc.end() && edges->is_array() &&
         (doc.contains("layer_ids") || doc.contains("layer_keys"));
}

Scene import_spark_dsg(const std::string& path, const SparkDsgOptions& opts) {
  return import_spark_dsg_json(read_json_file(path, opts.limits), path, opts);
}

Scene import_spark_dsg_json(const json& doc, const std::string& file, const SparkDsgOptions& opts) {
  const Limits& lim = opts.limits;
  const JsonField top(doc, file, "", &lim);
  if (!top.is_object()) top.expected("an object (a Spark-DSG scene graph)");

  if (auto h = top.find("SPARK_DSG_header")) {
    const JsonField v = (*h)["version"];
    const long long major = v["major"].integer(), minor = v["minor"].integer(), patch = v["patch"].integer();
    if (major > 1)
      v.fail(ErrorCode::version, "Spark-DSG format " + std::to_string(major) + "." + std::to_string(minor) + "." +
                                     std::to_string(patch) +
                                     " is newer than this importer reads (1.x); upgrade libcsg");
  }

  // The declared layers (partitions are not checked: agents and mesh places live in partitions
  // of declared layers).
  std::set<std::int64_t> layers;
  std::string layers_field;
  if (auto lk = top.find("layer_keys")) {
    layers_field = "layer_keys";
    const std::size_t n = lk->array_size(1000);
    for (std::size_t i = 0; i < n; ++i) {
      const JsonField k = lk->at(i);
      layers.insert(k.raw().is_number() ? k.integer() : k["layer"].integer());
    }
  } else if (auto li = top.find("layer_ids")) {
    layers_field = "layer_ids";
    const std::size_t n = li->array_size(1000);
    for (std::size_t i = 0; i < n; ++i) layers.insert(li->at(i).integer());
    if (auto mesh = top.find("mesh_layer_id")) layers.insert(mesh->integer());
  } else {
    throw Error(ErrorCode::parse, file, "layer_keys",
        "required field is missing (a Spark-DSG graph declares its layers in layer_keys, or layer_ids in legacy "
        "files)");
  }
  if (!layers.count(kObjectsLayer))
    throw Error(
        ErrorCode::invalid, file, layers_field, "the graph has no objects layer (2): there is nothing to import");

  const JsonField nodes = top["nodes"];
  const std::size_t nn = nodes.array_size(lim.max_edges);
  std::vector<Node> objects, places, rooms;
  std::unordered_map<std::uint64_t, std::size_t> by_id;  // node id -> index into "nodes"
  std::vector<Node> all(nn);
  for (std::size_t i = 0; i < nn; ++i) {
    const JsonField n = nodes.at(i);
    if (!n.is_object()) n.expected("an object {id, layer, attributes}");
    Node node;
    node.index = i;
    node.id = read_node_id(n["id"]);
    node.layer = n["layer"].integer();
    if (auto p = n.find("partition")) node.partition = p->integer();
    if (!layers.count(node.layer))
      n["layer"].fail(ErrorCode::invalid,
          "layer " + std::to_string(node.layer) + " is not one of the graph's layers (" + layers_field + ")");
    const JsonField attrs = n["attributes"];
    if (!attrs.is_object()) attrs.expected("an object");
    if (!by_id.emplace(node.id, i).second)
      n["id"].fail(
          ErrorCode::invalid, "duplicate node id " + std::to_string(node.id) + " (" + symbol_label(node.id) + ")");
    all[i] = node;
    std::string type;
    if (auto t = attrs.find("type")) type = t->string();
    if (node.layer == kObjectsLayer && node.partition == 0 && type != "AgentNodeAttributes")
      objects.push_back(node);
    else if (node.layer == kPlacesLayer)
      places.push_back(node);
    else if (node.layer == kRoomsLayer && node.partition == 0)
      rooms.push_back(node);
  }
  if (objects.size() > lim.max_objects)
    nodes.fail(ErrorCode::limit, "more than " + std::to_string(lim.max_objects) + " objects");
  if (rooms.size() > lim.max_rooms)
    nodes.fail(ErrorCode::limit, "more than " + std::to_string(lim.max_rooms) + " rooms");

  // Undirected adjacency between the nodes we read; an edge to a node the file does not have
  // (Hydra leaves some after pruning) links nothing and is dropped.
  std::unordered_map<std::uint64_t, std::vector<std::uint64_t>> adj;
  const JsonField edges = top["edges"];
  const std::size_t ne = edges.array_size(lim.max_edges);
  for (std::size_t i = 0; i < ne; ++i) {
    const JsonField e = edges.at(i);
    if (!e.is_object()) e.expected("an object {source, target, info}");
    const std::uint64_t s = read_node_id(e["source"]), t = read_node_id(e["target"]);
    if (!by_id.count(s) || !by_id.count(t) || s == t) continue;
    adj[s].push_back(t);
    adj[t].push_back(s);
  }

  LabelNames object_labels = opts.object_labels, room_labels;
  if (auto meta = top.find("metadata"); meta && meta->is_object()) {
    if (auto ls = meta->find("labelspaces"); ls && ls->is_object()) {
      if (object_labels.empty())
        if (auto l = ls->find("_l2p0")) object_labels = read_labelspace(*l);
      if (auto l = ls->find("_l4p0")) room_labels = read_labelspace(*l);
    }
  }

  Scene scene;
  scene.id = opts.scene_id.empty() ? scene_id_from_path(file) : opts.scene_id;
  scene.source = "spark-dsg";

  auto attrs_of = [&](const Node& n) { return nodes.at(n.index)["attributes"]; };
  auto name_of = [&](const Node& n) {
    const JsonField a = attrs_of(n);
    if (auto nm = a.find("name")) return nm->string();
    return std::string();
  };

  // Rooms.
  std::vector<std::pair<std::uint64_t, std::string>> room_names;
  for (const Node& r : rooms) room_names.emplace_back(r.id, name_of(r));
  const std::vector<std::string> room_ids = node_ids(room_names);
  std::unordered_map<std::uint64_t, std::size_t> room_index;
  for (std::size_t k = 0; k < rooms.size(); ++k) {
    const JsonField a = attrs_of(rooms[k]);
    Room room;
    room.id = room_ids[k];
    room.type = opts.room_type.empty() ? "unknown" : canonical_room_type(opts.room_type);
    if (opts.room_type.empty()) {
      if (const auto label = read_label(a); label && room_labels.count(*label)) {
        room.type = canonical_room_type(room_labels.at(*label));
        if (room.type.empty()) room.type = "unknown";
      }
    }
    room_index.emplace(rooms[k].id, k);
    scene.rooms.push_back(std::move(room));
  }

  // Places and their rooms.
  std::unordered_map<std::uint64_t, Vec3> place_pos;
  std::unordered_map<std::uint64_t, std::ptrdiff_t> place_room;
  std::vector<std::vector<Vec2>> hull_points(rooms.size());
  for (const Node& p : places) {
    const JsonField pf = attrs_of(p)["position"];
    const Vec3 pos = pf.vec3();
    // Places shape the room polygons: one at 1e300 emptied its room's hull, one at 1e7 m made a
    // floor no grid can hold. The same bound as for objects (core validate()).
    if ((pos.cwiseAbs().array() > kMaxCoordinate).any())
      pf.fail(ErrorCode::invalid, "coordinate beyond 1e5 m; Spark-DSG positions are in metres");
    place_pos.emplace(p.id, pos);
    std::ptrdiff_t room = -1;
    // A place has one parent room in Spark-DSG; should a file give several, the first edge wins.
    if (const auto it = adj.find(p.id); it != adj.end())
      for (std::uint64_t nb : it->second)
        if (const auto r = room_index.find(nb); r != room_index.end()) {
          room = static_cast<std::ptrdiff_t>(r->second);
          break;
        }
    place_room.emplace(p.id, room);
    if (room >= 0) hull_points[static_cast<std::size_t>(room)].emplace_back(pos.x(), pos.y());
  }

  // Objects.
  std::vector<std::pair<std::uint64_t, std::string>> object_names;
  for (const Node& o : objects) object_names.emplace_back(o.id, name_of(o));
  const std::vector<std::string> object_ids = node_ids(object_names);
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const JsonField a = attrs_of(objects[k]);
    Object o;
    o.id = object_ids[k];
    if (object_names[k].second != o.id) o.name = object_names[k].second;
    o.position = a["position"].vec3();
    o.box = read_box(a["bounding_box"], o.position);
    o.category = label_name(object_labels, read_label(a));
    o.role = category_role(opts.category_role, o.category).value_or(Role::stationary);

    // The room: breadth-first from the object's places to the nearest level holding places
    // with a room, then the place nearest the object decides.
    std::vector<std::uint64_t> frontier;
    std::unordered_set<std::uint64_t> seen;
    if (const auto it = adj.find(objects[k].id); it != adj.end())
      for (std::uint64_t nb : it->second)
        if (place_pos.count(nb) && seen.insert(nb).second) frontier.push_back(nb);
    std::ptrdiff_t room = -1;
    while (!frontier.empty() && room < 0) {
      double best = std::numeric_limits<double>::infinity();
      std::size_t best_index = std::numeric_limits<std::size_t>::max();
      for (std::uint64_t p : frontier) {
        const std::ptrdiff_t r = place_room.at(p);
        if (r < 0) continue;
        const double d = (place_pos.at(p) - o.position).norm();
        const std::size_t idx = by_id.at(p);
        if (d < best || (d == best && idx < best_index)) {
          best = d;
          best_index = idx;
          room = r;
        }
      }
      if (room >= 0) break;
      std::vector<std::uint64_t> next;
      for (std::uint64_t p : frontier)
        if (const auto it = adj.find(p); it != adj.end())
          for (std::uint64_t nb : it->second)
            if (place_pos.count(nb) && seen.insert(nb).second) next.push_back(nb);
      frontier = std::move(next);
    }
    if (room >= 0) {
      o.room = scene.rooms[static_cast<std::size_t>(room)].id;
      const Vec3 lo = o.box.min(), hi = o.box.max();
      auto& pts = hull_points[static_cast<std::size_t>(room)];
      pts.insert(pts.end(), {Vec2(lo.x(), lo.y()), Vec2(hi.x(), lo.y()), Vec2(hi.x(), hi.y()), Vec2(lo.x(), hi.y())});
    }
    scene.objects.push_back(std::move(o));
  }
  for (std::size_t k = 0; k < scene.rooms.size(); ++k) {
    scene.rooms[k].polygon = convex_hull(std::move(hull_points[k]));
    if (scene.rooms[k].polygon.size() > lim.max_polygon_vertices)
      throw Error(ErrorCode::limit, file, "nodes",
          "room " + scene.rooms[k].id + " has more than " + std::to_string(lim.max_polygon_vertices) +
              " polygon vertices");
  }

  try {
    scene.reindex();
  } catch (const Error& e) {
    throw e.with_file(file);
  }
  // Perception boxes are noisy like scans: a book's box may reach into the shelf it stands on.
  SupportOptions support;
  support.scan_noise = true;
  infer_support(scene, support);
  validate(scene, file);
  return scene;
}

// ---- writing a graph ----------------------------------------------------------------------------

namespace {

ordered_json xyz(const Vec3& v) { return ordered_json::array({v.x(), v.y(), v.z()}); }

ordered_json identity_quaternion() { return {{"w", 1.0}, {"x", 0.0}, {"y", 0.0}, {"z", 0.0}}; }

ordered_json pairs(const std::vector<std::string>& names) {
  ordered_json out = ordered_json::array();
  for (std::size_t k = 0; k < names.size(); ++k) out.push_back(ordered_json::array({k, names[k]}));
  return out;
}

/// Node ids for `ids`: an id in symbol form ("O(12)") keeps that symbol when it is unused, the
/// others take the next free index of `prefix`.
std::vector<std::uint64_t> assign_symbols(
    const std::vector<std::string>& ids, char prefix, std::unordered_set<std::uint64_t>& used) {
  std::vector<std::uint64_t> out(ids.size(), 0);
  std::vector<bool> done(ids.size(), false);
  for (std::size_t k = 0; k < ids.size(); ++k) {
    std::uint64_t s = 0;
    if (parse_symbol(ids[k], s) && used.insert(s).second) {
      out[k] = s;
      done[k] = true;
    }
  }
  std::uint64_t next = 0;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    if (done[k]) continue;
    std::uint64_t s = 0;
    do s = (std::uint64_t{static_cast<unsigned char>(prefix)} << 56) | next++;
    while (!used.insert(s).second);
    out[k] = s;
  }
  return out;
}

ordered_json node_json(std::uint64_t id, std::int64_t layer, ordered_json attributes) {
  return {{"id", id}, {"layer", layer}, {"partition", 0}, {"attributes", std::move(attributes)}};
}

ordered_json edge_json(std::uint64_t a, std::uint64_t b) {
  return {{"source", a}, {"target", b}, {"info", {{"type", "EdgeAttributes"}, {"weighted", false}, {"weight", 1.0}}}};
}

ordered_json semantic_attributes(
    const char* type, const std::string& name, const Vec3& position, const Box* box, std::size_t label) {
  ordered_json a;
  a["type"] = type;
  a["position"] = xyz(position);
  a["last_update_time_ns"] = 0;
  a["is_active"] = false;
  a["is_predicted"] = false;
  a["name"] = name;
  a["color"] = {{"r", 0}, {"g", 0}, {"b", 0}, {"a", 255}};
  if (box)
    a["bounding_box"] = {{"type", "AABB"}, {"dimensions", xyz(box->size)}, {"world_P_center", xyz(box->center)},
        {"world_R_center", identity_quaternion()}};
  else
    a["bounding_box"] = {{"type", "INVALID"}, {"dimensions", xyz(Vec3::Zero())}, {"world_P_center", xyz(Vec3::Zero())},
        {"world_R_center", identity_quaternion()}};
  a["semantic_label"] = label;
  a["semantic_feature"] = {{"rows", 0}, {"cols", 0}, {"data", ordered_json::array()}};
  return a;
}

}  // namespace

ordered_json spark_dsg_to_json(const Scene& scene) {
  std::vector<std::string> categories, room_types;
  std::unordered_map<std::string, std::size_t> category_label, room_label;
  for (const Object& o : scene.objects)
    if (category_label.emplace(o.category, categories.size()).second) categories.push_back(o.category);
  for (const Room& r : scene.rooms)
    if (room_label.emplace(r.type, room_types.size()).second) room_types.push_back(r.type);

  std::unordered_set<std::uint64_t> used;
  std::vector<std::string> object_ids, room_ids;
  for (const Object& o : scene.objects) object_ids.push_back(o.id);
  for (const Room& r : scene.rooms) room_ids.push_back(r.id);
  const std::vector<std::uint64_t> object_nodes = assign_symbols(object_ids, 'O', used);
  const std::vector<std::uint64_t> room_nodes = assign_symbols(room_ids, 'R', used);

  ordered_json nodes = ordered_json::array(), edges = ordered_json::array();
  // One place per polygon vertex, linked to its room and to its neighbours along the boundary:
  // the importer's hull of a room's places gives the polygon back.
  std::uint64_t next_place = 0;
  std::vector<std::vector<std::uint64_t>> room_places(scene.rooms.size());
  for (std::size_t k = 0; k < scene.rooms.size(); ++k) {
    for (const Vec2& v : scene.rooms[k].polygon) {
      std::uint64_t id = 0;
      do id = (std::uint64_t{'p'} << 56) | next_place++;
      while (!used.insert(id).second);
      ordered_json a;
      a["type"] = "PlaceNodeAttributes";
      a["position"] = xyz(Vec3(v.x(), v.y(), 0.0));
      a["last_update_time_ns"] = 0;
      a["is_active"] = false;
      a["is_predicted"] = false;
      a["name"] = "";
      a["semantic_label"] = 0;
      a["distance"] = 0.0;
      a["num_basis_points"] = 0;
      nodes.push_back(node_json(id, kPlacesLayer, std::move(a)));
      room_places[k].push_back(id);
    }
  }
  for (std::size_t k = 0; k < scene.rooms.size(); ++k) {
    const Room& r = scene.rooms[k];
    Vec3 centre = Vec3::Zero();
    for (const Vec2& v : r.polygon) centre.head<2>() += v;
    if (!r.polygon.empty()) centre /= static_cast<double>(r.polygon.size());
    nodes.push_back(node_json(room_nodes[k], kRoomsLayer,
        semantic_attributes("RoomNodeAttributes", r.id, centre, nullptr, room_label.at(r.type))));
    const auto& ps = room_places[k];
    for (std::size_t v = 0; v < ps.size(); ++v) {
      edges.push_back(edge_json(room_nodes[k], ps[v]));
      if (ps.size() > 1 && (v + 1 < ps.size() || ps.size() > 2))
        edges.push_back(edge_json(ps[v], ps[(v + 1) % ps.size()]));
    }
  }
  std::unordered_map<std::string, std::size_t> room_of;
  for (std::size_t k = 0; k < scene.rooms.size(); ++k) room_of.emplace(scene.rooms[k].id, k);
  // Names are what the importer reads ids from (when all are set and distinct; else the node
  // symbols). Ids that are all symbols come from a graph whose names did not qualify: its names
  // are written as they are ("" included), so that the importer falls back to the same symbols
  // again (writing an id for the one empty name changed 7 of 8 ids). Any other ids are written
  // as the names.
  std::vector<std::string> names;
  {
    std::uint64_t symbol = 0;
    bool symbols = !scene.objects.empty();
    for (const Object& o : scene.objects) symbols = symbols && parse_symbol(o.id, symbol);
    std::unordered_set<std::string> seen;
    bool names_qualify = true;
    for (const Object& o : scene.objects)
      names_qualify = names_qualify && !o.name.empty() && seen.insert(o.name).second;
    for (const Object& o : scene.objects) names.push_back(symbols && !names_qualify ? o.name : o.id);
  }
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    const std::string& name = names[i];
    ordered_json a =
        semantic_attributes("ObjectNodeAttributes", name, o.position, &o.box, category_label.at(o.category));
    a["registered"] = false;
    a["world_R_object"] = identity_quaternion();
    a["mesh_connections"] = ordered_json::array();
    nodes.push_back(node_json(object_nodes[i], kObjectsLayer, std::move(a)));
    if (const auto it = room_of.find(o.room); it != room_of.end() && !room_places[it->second].empty()) {
      const Polygon& poly = scene.rooms[it->second].polygon;
      std::size_t best = 0;
      for (std::size_t v = 1; v < poly.size(); ++v)
        if ((poly[v] - o.position.head<2>()).norm() < (poly[best] - o.position.head<2>()).norm()) best = v;
      edges.push_back(edge_json(object_nodes[i], room_places[it->second][best]));
    }
  }

  ordered_json doc;
  doc["SPARK_DSG_header"] = {{"project_name", "main"}, {"version", {{"major", 1}, {"minor", 1}, {"patch", 3}}}};
  doc["directed"] = false;
  doc["multigraph"] = false;
  doc["layer_keys"] = ordered_json::array({{{"layer", kObjectsLayer}, {"partition", 0}},
      {{"layer", kPlacesLayer}, {"partition", 0}}, {{"layer", kRoomsLayer}, {"partition", 0}}});
  doc["layer_names"] = {{"OBJECTS", {{"layer", kObjectsLayer}, {"partition", 0}}},
      {"PLACES", {{"layer", kPlacesLayer}, {"partition", 0}}}, {"ROOMS", {{"layer", kRoomsLayer}, {"partition", 0}}}};
  doc["metadata"] = {{"labelspaces", {{"_l2p0", pairs(categories)}, {"_l4p0", pairs(room_types)}}}};
  doc["nodes"] = std::move(nodes);
  doc["edges"] = std::move(edges);
  return doc;
}

void save_spark_dsg(const Scene& scene, const std::string& path) {
  write_file_atomic(path, spark_dsg_to_json(scene).dump(1) + "\n");
}

}  // namespace csg::io
