#include "csg/io/category_names.hpp"

#include <algorithm>
#include <filesystem>
#include <set>
#include <sstream>

#include "csg/error.hpp"
#include "csg/io/json.hpp"

namespace csg::io {

namespace fs = std::filesystem;

namespace {

bool ends_with(const std::string& s, const char* suffix) { return s.ends_with(suffix); }

class Collector {
 public:
  void add(std::string n) {
    if (n.empty() || !seen_.insert(n).second) return;
    names_.push_back(std::move(n));
  }
  std::vector<std::string> take() { return std::move(names_); }

 private:
  std::set<std::string> seen_;
  std::vector<std::string> names_;
};

void house_objects(const io::JsonField& obj, Collector& out) {
  if (!obj.is_object()) obj.expected("an object");
  if (auto t = obj.find("objectType")) out.add(strip_objaverse_prefix(t->string()));
  if (auto ch = obj.find("children")) {
    const std::size_t n = ch->array_size();
    for (std::size_t i = 0; i < n; ++i) house_objects(ch->at(i), out);
  }
}

void house_list(const std::string& path, const Limits& limits, Collector& out) {
  std::istringstream in(io::read_file(path, limits));
  std::string line;
  for (std::size_t n = 1; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const io::json house = io::parse_json(line, path);
    const io::JsonField root(house, path, "line " + std::to_string(n), &limits);
    if (!root.is_object()) root.expected("a house object");
    for (const char* section : {"objects", "doors", "windows"})
      if (auto s = root.find(section)) {
        const std::size_t k = s->array_size(limits.max_objects);
        for (std::size_t i = 0; i < k; ++i) house_objects(s->at(i), out);
      }
  }
}

std::vector<std::string> split_tab(const std::string& line) {
  std::vector<std::string> f;
  std::size_t b = 0;
  for (;;) {
    const std::size_t e = line.find('\t', b);
    f.push_back(line.substr(b, e == std::string::npos ? std::string::npos : e - b));
    if (e == std::string::npos) break;
    b = e + 1;
  }
  if (!f.empty() && !f.back().empty() && f.back().back() == '\r') f.back().pop_back();
  return f;
}

void scannet_labels(const std::string& path, std::size_t top, const Limits& limits, Collector& out) {
  std::istringstream in(io::read_file(path, limits));
  std::string line;
  if (!std::getline(in, line)) throw Error(ErrorCode::parse, path, "header", "empty label map");
  const std::vector<std::string> head = split_tab(line);
  const auto col = [&](const char* name) {
    const auto it = std::find(head.begin(), head.end(), name);
    if (it == head.end()) throw Error(ErrorCode::parse, path, "header", std::string("no column '") + name + "'");
    return static_cast<std::size_t>(it - head.begin());
  };
  const std::size_t raw = col("raw_category"), count = col("count");
  struct Row {
    long long count;
    std::size_t order;
    std::string name;
  };
  std::vector<Row> rows;
  for (std::size_t n = 2; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> f = split_tab(line);
    const std::string field = "row " + std::to_string(n);
    if (f.size() <= std::max(raw, count)) throw Error(ErrorCode::parse, path, field, "too few columns");
    long long c = 0;
    try {
      std::size_t used = 0;
      c = std::stoll(f[count], &used);
      if (used != f[count].size()) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw Error(
          ErrorCode::parse, path, field + ".count", "expected an integer, got '" + f[count].substr(0, 40) + "'");
    }
    rows.push_back({c, n, f[raw]});
  }
  std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.count > b.count; });
  for (std::size_t i = 0; i < rows.size() && i < top; ++i) out.add(rows[i].name);
}

void label_space(const std::string& path, const Limits& limits, Collector& out) {
  // The label spaces are flow-style lists `- {label: 3, name: floor}`; a YAML library would be a
  // dependency for one field.
  std::istringstream in(io::read_file(path, limits));
  std::string line;
  for (std::size_t n = 1; std::getline(in, line); ++n) {
    const std::size_t k = line.find("name:");
    if (k == std::string::npos || line.find("label:") == std::string::npos) continue;
    std::string v = line.substr(k + 5);
    const std::size_t e = v.find_first_of("},#");
    if (e != std::string::npos) v.resize(e);
    v.erase(0, v.find_first_not_of(" \t\"'"));
    while (
        !v.empty() && (v.back() == ' ' || v.back() == '\t' || v.back() == '"' || v.back() == '\'' || v.back() == '\r'))
      v.pop_back();
    if (v.empty()) throw Error(ErrorCode::parse, path, "line " + std::to_string(n) + ".name", "empty label name");
    if (v != "unknown") out.add(v);
  }
}

void asset_database(const std::string& path, const Limits& limits, Collector& out) {
  const io::json db = io::read_json_file(path, limits);
  const io::JsonField root(db, path, "", &limits);
  if (!root.is_object()) root.expected("an object keyed by object type (a ProcTHOR asset database)");
  for (const auto& [key, assets] : db.items()) {
    out.add(key);
    const io::JsonField a = root[key];
    const std::size_t n = a.array_size();
    for (std::size_t i = 0; i < n; ++i) out.add(a.at(i)["objectType"].string());
  }
}

void plain_list(const std::string& path, const Limits& limits, Collector& out) {
  std::istringstream in(io::read_file(path, limits));
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::size_t b = line.find_first_not_of(" \t");
    if (b == std::string::npos || line[b] == '#') continue;
    out.add(line.substr(b, line.find_last_not_of(" \t") - b + 1));
  }
}

}  // namespace

std::string strip_objaverse_prefix(const std::string& type) {
  if (type.size() > 4 && type.starts_with("Obja") && type[4] >= 'A' && type[4] <= 'Z') return type.substr(4);
  return type;
}

std::vector<std::string> dataset_names(const std::string& path, std::size_t scannet_top, const Limits& limits) {
  Collector out;
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    std::vector<std::string> files;
    for (const auto& e : fs::recursive_directory_iterator(path, ec)) {
      const std::string p = e.path().string();
      if (e.is_regular_file() && (ends_with(p, ".jsonl") || ends_with(p, ".jsonl.gz"))) files.push_back(p);
    }
    if (ec) throw Error(ErrorCode::io, path, "", "cannot list the folder: " + ec.message());
    if (files.empty())
      throw Error(ErrorCode::usage, path, "--names", "no house lists (*.jsonl, *.jsonl.gz) in this folder");
    std::sort(files.begin(), files.end());
    for (const auto& f : files) house_list(f, limits, out);
  } else if (ends_with(path, ".jsonl") || ends_with(path, ".jsonl.gz")) {
    house_list(path, limits, out);
  } else if (ends_with(path, ".tsv")) {
    scannet_labels(path, scannet_top, limits, out);
  } else if (ends_with(path, ".yaml") || ends_with(path, ".yml")) {
    label_space(path, limits, out);
  } else if (ends_with(path, ".json")) {
    asset_database(path, limits, out);
  } else {
    plain_list(path, limits, out);
  }
  return out.take();
}

}  // namespace csg::io
