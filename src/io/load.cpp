#include "csg/io/load.hpp"

#include <algorithm>
#include <filesystem>
#include <optional>

#include "csg/io/files.hpp"
#include "csg/io/json.hpp"
#include "csg/io/lines.hpp"

namespace csg::io {

namespace fs = std::filesystem;

namespace {

// The loader's rows: a program's own first, then the built-in table.
template <class F>
const Importer* first_row(std::span<const Importer> extra, F&& pred) {
  for (const Importer& i : extra)
    if (pred(i)) return &i;
  for (const Importer& i : importers())
    if (pred(i)) return &i;
  return nullptr;
}

const Importer* folder_importer(const std::string& path, std::span<const Importer> extra) {
  return first_row(extra, [&](const Importer& i) { return i.detect_folder && i.detect_folder(path); });
}

[[noreturn]] void unknown_format(const std::string& path, std::span<const Importer> extra) {
  std::string known;
  for (const Importer& i : extra) known += (known.empty() ? "" : ", ") + std::string(i.description);
  for (const Importer& i : importers()) known += (known.empty() ? "" : ", ") + std::string(i.description);
  throw Error(ErrorCode::unsupported, path, "", "not a known scene format (" + known + "); give --format to force one");
}

/// The first non-blank line of a JSON Lines file, parsed; nullopt if the file has none.
std::optional<json> first_line(const std::string& path, const Limits& limits) {
  LineReader in(path, limits);
  std::string line;
  while (in.next(line))
    if (line.find_first_not_of(" \t") != std::string::npos)
      return parse_json(line, path + ":" + std::to_string(in.line_number()), limits);
  return std::nullopt;
}

}  // namespace

const Importer* detect_document(const json& doc, std::span<const Importer> extra) {
  return first_row(extra, [&](const Importer& i) { return i.detect && i.detect(doc); });
}

const Importer& detect_format(const std::string& path, const Limits& limits, std::span<const Importer> extra) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    if (const Importer* f = folder_importer(path, extra)) return *f;
    unknown_format(path, extra);
  }
  const Importer* f = nullptr;
  if (is_json_lines_path(path)) {
    if (const auto j = first_line(path, limits)) f = detect_document(*j, extra);
  } else {
    f = detect_document(read_json_file(path, limits), extra);
  }
  if (!f) unknown_format(path, extra);
  return *f;
}

bool is_scene_lines(const std::string& path, const Limits& limits) {
  if (!is_json_lines_path(path)) return false;
  try {
    const auto j = first_line(path, limits);
    return j && detect_document(*j) != nullptr;
  } catch (const Error&) {
    return false;  // unreadable or not JSON: not a scene list
  }
}

std::vector<std::string> expand_inputs(const std::string& path, std::vector<std::string>* skipped) {
  std::error_code ec;
  require_exists(path);  // "no such file or folder", a link loop, ... by name
  if (!fs::is_directory(path, ec) || folder_importer(path, {})) return {path};
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(path, ec)) {
    const std::string name = e.path().filename().string();
    if (name.starts_with(".")) continue;  // hidden files and our own temporary outputs
    std::error_code type_ec;
    const bool dir = e.is_directory(type_ec);
    const bool scene_name = name.ends_with(".json") || name.ends_with(".json.gz") || is_json_lines_path(name);
    if (!dir && scene_name && !e.is_regular_file(type_ec)) {
      if (skipped) skipped->push_back(e.path().string());
      continue;
    }
    if (dir ? folder_importer(e.path().string(), {}) != nullptr : scene_name) out.push_back(e.path().string());
  }
  if (ec) throw Error(ErrorCode::io, path, "", "cannot list the folder: " + ec.message());
  std::sort(out.begin(), out.end());
  return out;
}

SceneLoader::SceneLoader(LoadOptions opts) : opts_(std::move(opts)), cache_(std::make_unique<ImportCache>()) {
  check_format(opts_.format, "format", opts_.extra_importers);
}
SceneLoader::~SceneLoader() = default;
SceneLoader::SceneLoader(SceneLoader&&) noexcept = default;
SceneLoader& SceneLoader::operator=(SceneLoader&&) noexcept = default;

std::vector<Scene> SceneLoader::load(const std::string& path) {
  std::vector<Scene> out;
  for_each(path, [&](Scene&& s, const SceneInfo&) { out.push_back(std::move(s)); });
  return out;
}

void SceneLoader::for_each(const std::string& path, const std::function<void(Scene&&, const SceneInfo&)>& deliver,
    const std::function<void(const Error&)>& on_line_error) {
  // Ids made from file names (a non-UTF-8 name on disk) must still be UTF-8: they end up in JSON.
  const SceneSink on_scene = [&](Scene&& s, const SceneInfo& info) {
    if (!is_valid_utf8(s.id)) s.id = to_valid_utf8(s.id);
    deliver(std::move(s), info);
  };
  const std::span<const Importer> extra = opts_.extra_importers;
  const Importer* forced = opts_.format == "auto" ? nullptr : find_importer(opts_.format, extra);
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    const Importer* f = forced ? (forced->detect_folder ? forced : nullptr) : folder_importer(path, extra);
    if (!f)
      throw Error(ErrorCode::io, path, "",
          "is a folder, not a scene file or a ScanNet scan folder (a folder of scenes is read file by file)");
    f->import(ImportContext{opts_, path, path, *cache_}, nullptr, on_scene);
    return;
  }
  if (is_json_lines_path(path)) {
    // One scene per line; the stem names the scenes that have no id of their own.
    LineReader in(path, opts_.limits);
    const std::string stem = to_valid_utf8(json_file_stem(path));
    std::string line;
    bool any = false;
    while (in.next(line)) {
      if (line.find_first_not_of(" \t") == std::string::npos) continue;
      any = true;
      const std::string name = path + ":" + std::to_string(in.line_number());
      json doc;
      if (std::optional<Error> bad = try_parse_json(line, name, opts_.limits, doc)) {
        if (!on_line_error) throw *bad;
        on_line_error(*bad);  // no exception per bad line: a file may hold millions
        continue;
      }
      std::optional<Scene> scene;
      SceneInfo info;
      try {
        const Importer* f = forced ? forced : detect_document(doc, extra);
        if (!f) unknown_format(name, extra);
        if (!f->in_lines)
          throw Error(ErrorCode::usage, name, "",
              std::string("a ") + f->name + " input cannot be a line of a JSON Lines file (one scene per line)");
        f->import(ImportContext{opts_, path, name, *cache_}, &doc, [&](Scene&& s, const SceneInfo& i) {
          scene = std::move(s);
          info = i;
        });
        if (!scene) throw Error(ErrorCode::parse, name, "", std::string("the ") + f->name + " importer gave no scene");
        const std::string own = f->own_id ? f->own_id(doc) : std::string();
        scene->id = own.empty() ? stem + ":" + std::to_string(in.line_number()) : own;
      } catch (const Error& e) {
        // A missing asset database or label map is about the command line, not this line.
        if (!on_line_error || e.code() == ErrorCode::usage) throw;
        on_line_error(e);
        continue;
      }
      info.line = in.line_number();
      info.count = 0;  // streamed
      on_scene(std::move(*scene), info);
    }
    // A list of no scene is a mistake (a wrong or truncated file), not a run with nothing to do.
    if (!any)
      throw Error(ErrorCode::parse, path, "",
          in.line_number() == 0 ? "the JSON Lines file is empty: no scene lines"
                                : "the JSON Lines file has only blank lines: no scene");
    return;
  }

  if (forced && forced->detect_folder && !forced->detect)
    throw Error(ErrorCode::usage, path, "", std::string("a ") + forced->name + " input is a folder, not a file");
  // A forced input the importer reads itself (rearrangement episodes, large) is not parsed here.
  if (forced && forced->reads_file) return forced->import(ImportContext{opts_, path, path, *cache_}, nullptr, on_scene);
  const json doc = read_json_file(path, opts_.limits);
  const Importer* f = forced ? forced : detect_document(doc, extra);
  if (!f) unknown_format(path, extra);
  f->import(ImportContext{opts_, path, path, *cache_}, &doc, on_scene);  // parsed once, also when detected
}

std::vector<Scene> load_scenes(const std::string& path, const LoadOptions& opts) {
  return SceneLoader(opts).load(path);
}

}  // namespace csg::io
