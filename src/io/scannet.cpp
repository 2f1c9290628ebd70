#include "csg/io/scannet.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <unordered_set>

#include "csg/error.hpp"
#include "csg/io/json.hpp"
#include "csg/io/ply.hpp"
#include "csg/support.hpp"
#include "csg/words.hpp"

namespace csg::io {

namespace {

namespace fs = std::filesystem;

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool parse_int(std::string_view s, int& out) {
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && p == s.data() + s.size() && !s.empty();
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  std::size_t b = 0;
  for (;;) {
    const auto e = s.find(sep, b);
    out.push_back(s.substr(b, e == std::string_view::npos ? std::string_view::npos : e - b));
    if (e == std::string_view::npos) break;
    b = e + 1;
  }
  return out;
}

/// Checks what every ScanNet alignment is: finite, a rotation and a translation (last row 0 0 0
/// 1). An all-zero matrix passed before and collapsed every object to one point; the 1,513
/// matrices of referit3d are orthonormal to 1.4e-6, so 1e-3 only refuses what is no rotation.
void check_alignment(const Eigen::Matrix4d& m, const std::string& file, const std::string& field) {
  if (!m.allFinite()) throw Error(ErrorCode::invalid, file, field, "the axis alignment has a non-finite entry");
  const Eigen::RowVector4d last(0.0, 0.0, 0.0, 1.0);
  if ((m.row(3) - last).cwiseAbs().maxCoeff() > 1e-9)
    throw Error(ErrorCode::invalid, file, field, "the axis alignment's last row must be 0 0 0 1 (a rigid transform)");
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  if ((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-3 || r.determinant() < 0.0)
    throw Error(ErrorCode::invalid, file, field,
        "the axis alignment's upper 3 x 3 block is not a rotation (determinant " + std::to_string(r.determinant()) +
            "): it would collapse or mirror the scan (an all-zero matrix?)");
}

/// 16 numbers, row-major, separated by whitespace.
Eigen::Matrix4d parse_matrix16(std::string_view text, const std::string& file, const std::string& field) {
  Eigen::Matrix4d m;
  std::size_t n = 0;
  std::size_t i = 0;
  while (true) {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    if (i >= text.size()) break;
    std::size_t e = i;
    while (e < text.size() && !std::isspace(static_cast<unsigned char>(text[e]))) ++e;
    const std::string_view tok = text.substr(i, e - i);
    double v = 0.0;
    const auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
    if (ec != std::errc() || p != tok.data() + tok.size())
      throw Error(ErrorCode::parse, file, field, "'" + std::string(tok) + "' is not a number");
    if (n >= 16) throw Error(ErrorCode::parse, file, field, "expected 16 numbers (a row-major 4x4 matrix), got more");
    m(static_cast<Eigen::Index>(n / 4), static_cast<Eigen::Index>(n % 4)) = v;
    ++n;
    i = e;
  }
  if (n != 16)
    throw Error(
        ErrorCode::parse, file, field, "expected 16 numbers (a row-major 4x4 matrix), got " + std::to_string(n));
  check_alignment(m, file, field);
  return m;
}

struct InfoTxt {
  std::optional<Eigen::Matrix4d> alignment;
  std::string scene_type;
};

/// `<scan>.txt`: `key = value` lines; only axisAlignment and sceneType matter here.
InfoTxt read_info_txt(const std::string& path, const Limits& limits) {
  const std::string text = read_file(path, limits);
  InfoTxt info;
  for (std::string_view line : split(text, '\n')) {
    const auto eq = line.find('=');
    if (eq == std::string_view::npos) continue;
    const std::string_view key = trim_space(line.substr(0, eq));
    const std::string_view value = trim_space(line.substr(eq + 1));
    if (key == "axisAlignment") {
      info.alignment = parse_matrix16(value, path, "axisAlignment");
    } else if (key == "sceneType") {
      if (value.size() > limits.max_text_bytes)
        throw Error(ErrorCode::limit, path, "sceneType", "value exceeds the text limit");
      info.scene_type = std::string(value);
    }
  }
  return info;
}

/// "Living room / Lounge" -> "living_room", "Bedroom / Hotel" -> "bedroom", "Misc." -> "misc":
/// ScanNet names a room type and then its synonyms after '/'; the first name is the type.
std::string room_type_from_scene_type(std::string_view scene_type) {
  std::string_view first = scene_type.substr(0, scene_type.find('/'));
  std::string cleaned;
  for (char c : first)
    if (std::isalnum(static_cast<unsigned char>(c)) || c == ' ' || c == '_' || c == '-') cleaned += c;
  std::string t = canonical_room_type(trim_space(cleaned));
  return t.empty() ? "unknown" : t;
}

/// A roles file: {"format": "csg-scannet-roles", "version": 1, "movable": [names]}.
std::unordered_set<std::string> load_roles(const std::string& path, const Limits& limits) {
  const json j = read_json_file(path, limits);
  const JsonField root(j, path, "", &limits);
  const auto fmt = root.find("format");
  if (!fmt || fmt->string() != "csg-scannet-roles")
    throw Error(ErrorCode::version, path, "format", "not a roles file: expected \"format\": \"csg-scannet-roles\"");
  if (root["version"].integer() != 1)
    throw Error(ErrorCode::version, path, "version", "unsupported roles file version (this build reads version 1)");
  const JsonField list = root["movable"];
  std::unordered_set<std::string> out;
  const std::size_t n = list.array_size(limits.max_objects);
  for (std::size_t i = 0; i < n; ++i) out.insert(lower(trim_space(list.at(i).string())));
  return out;
}

std::string strip_suffix(std::string s, std::string_view suffix) {
  if (s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0)
    s.resize(s.size() - suffix.size());
  return s;
}

}  // namespace

const std::vector<std::string>& scannet_default_movable_categories() {
  // Kept equal to data/scannet/roles.json by a unit test; the rationale lives in that file.
  static const std::vector<std::string> list = {"alarm clock", "backpack", "bag", "bag of coffee beans", "ball",
      "banana", "baseball cap", "bath product", "bathrobe", "beachball", "beer bottle", "bike lock", "bike pump",
      "binder", "blackboard eraser", "blanket", "book", "boot", "bottle", "bowl", "box", "boxes of paper", "briefcase",
      "broom", "bucket", "camera", "can", "candle", "cap", "card", "carton", "case of water bottles", "cd case", "clip",
      "cloth", "clothes", "clothes hanger", "coat", "coffee bean bag", "coffee box", "coffee kettle", "coffee mug",
      "conditioner bottle", "contact lens solution bottle", "container", "controller", "cooking pan", "cooking pot",
      "cosmetic bag", "cup", "cushion", "cutting board", "dishwashing soap bottle", "doll", "dryer sheets",
      "duffel bag", "dumbbell", "dumbbell plates", "dumbell", "dustpan", "envelope", "flip flops", "folder", "food bag",
      "food container", "frying pan", "glass", "golf bag", "grocery bag", "guitar", "guitar case", "hair brush",
      "hair dryer", "hand towel", "hat", "headphones", "helmet", "ikea bag", "instrument case", "ipad", "iron",
      "jacket", "jar", "jewelry box", "kettle", "keyboard", "kitchen apron", "laptop", "laundry bag",
      "laundry detergent", "loofa", "lotion", "lotion bottle", "luggage", "lunch box", "magazine", "mail",
      "messenger bag", "mop", "mouse", "mouthwash bottle", "mug", "music book", "notepad", "oven mitt", "pants",
      "paper", "paper bag", "paper towel roll", "pen holder", "pillow", "pitcher", "pizza box", "plastic container",
      "plate", "plunger", "postcard", "pot", "purse", "remote", "salt", "shampoo", "shampoo bottle", "shaving cream",
      "shirt", "shoe", "shopping bag", "shorts", "sleeping bag", "slipper", "soap", "soap bar", "soap bottle", "sock",
      "soda can", "sponge", "spray bottle", "stapler", "starbucks cup", "storage box", "stuffed animal", "suitcase",
      "sweater", "tape", "tea kettle", "teapot", "teddy bear", "telephone", "tennis racket", "thermos", "tissue box",
      "toilet brush", "toilet paper", "toilet paper package", "toiletry", "toothbrush", "toothpaste", "towel",
      "toy dinosaur", "tray", "tupperware", "umbrella", "vase", "washcloth", "water bottle", "water pitcher",
      "xbox controller", "yoga mat"};
  return list;
}

namespace {

/// The NYU40 class names of the structure ids (1 wall, 2 floor, 22 ceiling), for a v1 label map
/// without a nyu40class column; other ids give "" (not structure).
std::string nyu40_structure_class(int nyu40id) {
  switch (nyu40id) {
    case 1: return "wall";
    case 2: return "floor";
    case 22: return "ceiling";
    default: return {};
  }
}

/// `category` or, failing that, its singular (a final "s" / "es" dropped) is in `movable`: a v1
/// label map gives the annotators' plurals ("books"); v2 categories are already singular.
bool listed_movable(const std::unordered_set<std::string>& movable, const std::string& category) {
  if (movable.count(category)) return true;
  if (category.size() > 1 && category.back() == 's') {
    if (movable.count(category.substr(0, category.size() - 1))) return true;
    if (category.size() > 2 && category[category.size() - 2] == 'e' &&
        movable.count(category.substr(0, category.size() - 2)))
      return true;
  }
  return false;
}

}  // namespace

// --- label map --------------------------------------------------------------------------------

ScanNetLabelMap ScanNetLabelMap::load(const std::string& tsv_path, const Limits& limits) {
  return parse(read_file(tsv_path, limits), tsv_path, limits);
}

ScanNetLabelMap ScanNetLabelMap::parse(std::string_view text, const std::string& file, const Limits& limits) {
  check_utf8(text, file);
  const auto lines = split(text, '\n');
  std::size_t first = 0;
  while (first < lines.size() && trim_space(lines[first]).empty()) ++first;
  if (first == lines.size()) throw Error(ErrorCode::parse, file, "line 1", "the label map is empty (no header row)");
  const auto header = split(lines[first], '\t');
  auto column = [&](const char* name) -> std::ptrdiff_t {
    const auto it =
        std::find_if(header.begin(), header.end(), [&](std::string_view h) { return trim_space(h) == name; });
    return it == header.end() ? -1 : it - header.begin();
  };
  // v2 (scannetv2-labels.combined.tsv) maps the annotators' raw_category to a normalised category;
  // v1 (scannet-labels.combined.tsv: id, category, count, nyuId, nyu40id, ...) has only the label
  // the annotators typed, which is then both.
  ScanNetLabelMap map;
  map.version_ = column("raw_category") >= 0 ? 2 : 1;
  enum { kId, kRaw, kCategory, kNyu40id, kNyu40class, kColumns };
  const char* names[kColumns] = {"id", "raw_category", "category", "nyu40id", "nyu40class"};
  // v1 as released (2017) may lack the id column: a row is then numbered by its line.
  const bool required[kColumns] = {map.version_ == 2, map.version_ == 2, true, true, map.version_ == 2};
  std::array<std::ptrdiff_t, kColumns> col{};
  for (int r = 0; r < kColumns; ++r) {
    col[r] = column(names[r]);
    if (col[r] < 0 && required[r])
      throw Error(ErrorCode::parse, file, "line " + std::to_string(first + 1) + "." + names[r],
          std::string("the header row has no '") + names[r] +
              "' column (is this scannetv2-labels.combined.tsv or the v1 scannet-labels.combined.tsv, tab separated?)");
  }
  if (map.version_ == 1) col[kRaw] = col[kCategory];
  const std::string raw_name = map.version_ == 2 ? "raw_category" : "category";
  // A v2 row has every column it names; a v1 row needs its id and label columns, later ones may
  // be missing (empty), as in rows of the v1 map whose NYU columns are empty.
  const std::size_t need =
      static_cast<std::size_t>(map.version_ == 2 ? *std::max_element(col.begin(), col.end())
                                                 : std::max({col[kId], col[kRaw], col[kCategory]})) +
      1;

  for (std::size_t li = first + 1; li < lines.size(); ++li) {
    if (trim_space(lines[li]).empty()) continue;
    const std::string where = "line " + std::to_string(li + 1);
    const auto f = split(lines[li], '\t');
    if (f.size() < need)
      throw Error(ErrorCode::parse, file, where,
          "expected at least " + std::to_string(need) + " tab-separated fields, got " + std::to_string(f.size()));
    auto field = [&](int r) -> std::string_view {
      if (col[r] < 0 || static_cast<std::size_t>(col[r]) >= f.size()) return {};
      const std::string_view v = trim_space(f[static_cast<std::size_t>(col[r])]);
      if (v.size() > limits.max_text_bytes)
        throw Error(ErrorCode::limit, file, where + "." + names[r], "field exceeds the text limit");
      return v;
    };
    ScanNetLabel row;
    const std::string_view id = field(kId);
    const std::string_view nyu = field(kNyu40id);
    if (col[kId] < 0)
      row.id = static_cast<int>(li + 1);
    else if (!parse_int(id, row.id))
      throw Error(ErrorCode::parse, file, where + ".id", "'" + std::string(id) + "' is not an integer");
    // An empty nyu40id is a label without an NYU40 class (the v1 map has hundreds of them): the
    // row is kept with its other columns and nyu40id 0. Anything else must be an integer.
    if (!nyu.empty() && !parse_int(nyu, row.nyu40id))
      throw Error(ErrorCode::parse, file, where + ".nyu40id", "'" + std::string(nyu) + "' is not an integer");
    row.raw_category = std::string(field(kRaw));
    row.category = std::string(field(kCategory));
    row.nyu40class = std::string(field(kNyu40class));
    if (row.nyu40class.empty()) row.nyu40class = nyu40_structure_class(row.nyu40id);
    if (row.raw_category.empty()) throw Error(ErrorCode::parse, file, where + "." + raw_name, raw_name + " is empty");
    if (row.category.empty()) row.category = row.raw_category;
    if (map.rows_.size() >= limits.max_objects)
      throw Error(ErrorCode::limit, file, where, "more rows than the limit of " + std::to_string(limits.max_objects));
    const std::string key = row.raw_category;
    if (!map.rows_.emplace(key, std::move(row)).second)
      throw Error(ErrorCode::invalid, file, where + "." + raw_name, "duplicate " + raw_name + " '" + key + "'");
  }
  // A header alone maps nothing: every instance would keep its raw label without a word.
  if (map.rows_.empty())
    throw Error(ErrorCode::invalid, file, "line " + std::to_string(first + 2),
        "the label map has a header row but no label rows");
  return map;
}

const ScanNetLabel* ScanNetLabelMap::find(std::string_view raw) const {
  const auto it = rows_.find(std::string(trim_space(raw)));
  return it == rows_.end() ? nullptr : &it->second;
}

// --- inputs -----------------------------------------------------------------------------------

ScanNetInputs scannet_inputs_from_folder(const std::string& folder, const std::string& label_map) {
  fs::path dir(folder);
  if (!dir.has_filename()) dir = dir.parent_path();  // "scene0000_00/" -> "scene0000_00"
  if (!fs::is_directory(dir)) throw Error(ErrorCode::io, folder, "", "not a folder (expected a ScanNet scan folder)");
  const std::string scan = dir.filename().string();
  ScanNetInputs in;
  in.aggregation = (dir / (scan + ".aggregation.json")).string();
  in.segs = (dir / (scan + "_vh_clean_2.0.010000.segs.json")).string();
  in.ply = (dir / (scan + "_vh_clean_2.ply")).string();
  in.label_map = label_map;
  for (const std::string* p : {&in.aggregation, &in.segs, &in.ply})
    if (!fs::is_regular_file(*p))
      throw Error(ErrorCode::io, *p, "", "missing: a ScanNet scan folder '" + scan + "' must hold this file");
  const fs::path info = dir / (scan + ".txt");
  if (fs::is_regular_file(info)) in.info_txt = info.string();
  return in;
}

Eigen::Matrix4d load_scannet_axis_alignment(
    const std::string& json_path, const std::string& scene_id, const Limits& limits) {
  const json j = read_json_file(json_path, limits);
  const JsonField root(j, json_path, "", &limits);
  if (!root.is_object()) root.expected("an object {scan id: [16 numbers]}");
  const auto entry = root.find(scene_id);
  if (!entry) throw Error(ErrorCode::invalid, json_path, scene_id, "no axis alignment for scan '" + scene_id + "'");
  if (!entry->is_array() || entry->raw().size() != 16) entry->expected("an array of 16 numbers");
  Eigen::Matrix4d m;
  for (std::size_t i = 0; i < 16; ++i)
    m(static_cast<Eigen::Index>(i / 4), static_cast<Eigen::Index>(i % 4)) = entry->at(i).number();
  check_alignment(m, json_path, scene_id);
  return m;
}

// --- import -----------------------------------------------------------------------------------

Scene import_scannet(const ScanNetInputs& in, const ScanNetOptions& opts) {
  const Limits& limits = opts.limits;
  if (in.aggregation.empty() || in.segs.empty() || in.ply.empty() || in.label_map.empty())
    throw Error(
        ErrorCode::usage, in.aggregation, "", "a ScanNet import needs the aggregation, segs, PLY and label-map files");

  const ScanNetLabelMap labels = ScanNetLabelMap::load(in.label_map, limits);
  std::unordered_set<std::string> movable;
  if (opts.roles_path.empty()) {
    for (const std::string& c : scannet_default_movable_categories()) movable.insert(c);
  } else {
    movable = load_roles(opts.roles_path, limits);
  }

  // Alignment: the explicit matrix wins over <scan>.txt; identity if neither (ScanNet's test scans).
  Eigen::Matrix4d align = Eigen::Matrix4d::Identity();
  std::string scene_type;
  if (!in.info_txt.empty()) {
    InfoTxt info = read_info_txt(in.info_txt, limits);
    scene_type = info.scene_type;
    if (info.alignment) align = *info.alignment;
  }
  if (in.axis_alignment) {
    check_alignment(*in.axis_alignment, in.aggregation, "axis_alignment");
    align = *in.axis_alignment;
  }
  if (!opts.align) align.setIdentity();

  const PlyMesh mesh = read_ply(in.ply, limits);
  std::vector<Vec3> verts(mesh.vertices.size());
  {
    const Eigen::Matrix3d R = align.topLeftCorner<3, 3>();
    const Vec3 t = align.topRightCorner<3, 1>();
    for (std::size_t i = 0; i < verts.size(); ++i) verts[i] = R * mesh.vertices[i].cast<double>() + t;
  }

  // segs: segment id of every vertex.
  const json segs_json = read_json_file(in.segs, limits);
  const JsonField segs_root(segs_json, in.segs, "", &limits);
  const JsonField seg_indices = segs_root["segIndices"];
  const std::size_t n_seg = seg_indices.array_size(limits.max_ply_vertices);
  if (n_seg != verts.size())
    throw Error(ErrorCode::invalid, in.segs, "segIndices",
        "has " + std::to_string(n_seg) + " entries but " + in.ply + " has " + std::to_string(verts.size()) +
            " vertices; the segs file must belong to this mesh (_vh_clean_2)");
  // Each segment's vertices summed once (count, box, sum): an instance is the union of its
  // segments, so its box and centroid come from theirs. The work is vertices + listed segments,
  // not instances x vertices (2,000 instances sharing the segments of a 1 M vertex scan).
  struct SegmentStats {
    std::size_t count = 0;
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    Vec3 hi = -Vec3::Constant(std::numeric_limits<double>::infinity());
    Vec3 sum = Vec3::Zero();
  };
  std::unordered_map<long long, SegmentStats> segments_of;
  {
    const json& arr = seg_indices.raw();
    for (std::size_t i = 0; i < n_seg; ++i) {
      const json& v = arr[i];
      // The fast path covers real files; anything else goes through JsonField for its message.
      const long long seg = v.is_number_integer() ? v.get<long long>() : seg_indices.at(i).integer();
      SegmentStats& st = segments_of[seg];
      ++st.count;
      st.lo = st.lo.cwiseMin(verts[i]);
      st.hi = st.hi.cwiseMax(verts[i]);
      st.sum += verts[i];
    }
  }

  // aggregation: instances.
  const json agg_json = read_json_file(in.aggregation, limits);
  const JsonField agg(agg_json, in.aggregation, "", &limits);
  Scene scene;
  scene.source = "scannet";
  scene.id = opts.scene_id;
  if (scene.id.empty()) {
    if (const auto sid = agg.find("sceneId")) {
      scene.id = sid->string();
      if (scene.id.rfind("scannet.", 0) == 0) scene.id = scene.id.substr(8);
    }
  }
  if (scene.id.empty()) scene.id = strip_suffix(fs::path(in.aggregation).filename().string(), ".aggregation.json");

  const JsonField groups = agg["segGroups"];
  const std::size_t n_groups = groups.array_size(limits.max_objects);
  std::unordered_set<long long> object_ids;
  for (std::size_t gi = 0; gi < n_groups; ++gi) {
    const JsonField g = groups.at(gi);
    if (!g.is_object()) g.expected("an object {\"id\", \"objectId\", \"segments\", \"label\"}");
    const JsonField oid_field = g["objectId"];
    const long long oid = oid_field.integer();
    if (oid < 0) oid_field.fail(ErrorCode::invalid, "objectId must be >= 0");
    if (!object_ids.insert(oid).second) oid_field.fail(ErrorCode::invalid, "duplicate objectId " + std::to_string(oid));
    if (const auto gid = g.find("id")) (void)gid->integer();  // type check only
    const JsonField label_field = g["label"];
    const std::string raw = std::string(trim_space(label_field.string()));
    if (raw.empty()) label_field.fail(ErrorCode::invalid, "the instance label is empty");
    const JsonField segments = g["segments"];
    const std::size_t n_s = segments.array_size(n_seg);

    // The instance's segments, each once (a segment may be listed twice).
    std::size_t members = 0;
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    Vec3 hi = -lo;
    Vec3 sum = Vec3::Zero();
    std::unordered_set<long long> used;
    for (std::size_t k = 0; k < n_s; ++k) {
      const JsonField sf = segments.at(k);
      const long long seg = sf.integer();
      if (!used.insert(seg).second) continue;
      const auto it = segments_of.find(seg);
      if (it == segments_of.end())
        sf.fail(ErrorCode::invalid, "segment " + std::to_string(seg) + " does not occur in segIndices of " + in.segs);
      members += it->second.count;
      lo = lo.cwiseMin(it->second.lo);
      hi = hi.cwiseMax(it->second.hi);
      sum += it->second.sum;
    }
    if (members == 0) continue;  // an instance without geometry cannot be placed

    const ScanNetLabel* row = labels.find(raw);
    const std::string category = row ? row->category : raw;
    const std::string structural = lower(row ? row->nyu40class : raw);
    if (!opts.keep_structure && (structural == "wall" || structural == "floor" || structural == "ceiling")) continue;

    Object o;
    o.id = std::to_string(oid);
    o.category = category;
    o.position = sum / static_cast<double>(members);
    o.box = Box{0.5 * (lo + hi), hi - lo};
    o.role = listed_movable(movable, lower(category)) ? Role::movable : Role::stationary;
    o.room = "room";
    scene.objects.push_back(std::move(o));
  }

  Room room;
  room.id = "room";
  room.type = scene_type.empty() ? "unknown" : room_type_from_scene_type(scene_type);
  {
    std::vector<Vec2> pts;
    pts.reserve(verts.size());
    for (const Vec3& v : verts) pts.emplace_back(v.x(), v.y());
    room.polygon = convex_hull(std::move(pts));
  }
  scene.rooms.push_back(std::move(room));

  scene.reindex();
  if (opts.infer_support) infer_support(scene, opts.support);
  validate(scene, in.aggregation);
  return scene;
}

}  // namespace csg::io
