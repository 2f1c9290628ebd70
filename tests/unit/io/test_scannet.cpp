// ScanNet importer on the fixture of tests/data/scannet (made by make_fixture.py: a floor, a
// table with a cup on it, an office chair, a nightstand with books on it, stored in the raw scan
// frame under a non-identity axis alignment). The expected centroids and boxes are computed
// here from the authored box corners (the PARTS table of make_fixture.py, repeated below),
// never from the importer's output.

#include <gtest/gtest.h>

#include <sstream>

#include <Eigen/Core>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "csg/error.hpp"
#include "csg/io/json.hpp"
#include "csg/io/scannet.hpp"
#include "csg/scene.hpp"
#include "csg_test.hpp"

namespace {

namespace fs = std::filesystem;
using csg::Error;
using csg::ErrorCode;
using csg::Relation;
using csg::Role;
using csg::Vec3;
using csg::io::json;
using csg::io::ScanNetInputs;
using csg::io::ScanNetLabelMap;
using csg::io::ScanNetOptions;

const std::string kScan = "scene0999_00";

fs::path fixture_root() { return csg::test::source_dir() / "tests/data/scannet"; }
fs::path fixture_scan() { return fixture_root() / kScan; }
std::string fixture_tsv() { return (fixture_root() / "scannetv2-labels.fixture.tsv").string(); }

// make_fixture.py's PARTS: objectId (-1 = unannotated), aligned-frame box corners.
struct Part {
  int object;
  Vec3 lo, hi;
};
const std::vector<Part> kParts = {
    {1, {1.50, 1.30, 0.00}, {1.70, 1.50, 0.70}},
    {0, {0.00, 0.00, -0.05}, {2.00, 3.00, 0.00}},
    {2, {1.40, 1.20, 0.75}, {1.48, 1.28, 0.85}},
    {0, {2.00, 0.00, -0.05}, {4.00, 3.00, 0.00}},
    {1, {1.00, 1.00, 0.70}, {2.20, 1.80, 0.75}},
    {3, {2.50, 1.00, 0.00}, {3.00, 1.50, 0.45}},
    {-1, {0.20, 2.50, 0.00}, {0.40, 2.70, 0.30}},
    {3, {2.95, 1.00, 0.45}, {3.00, 1.50, 0.95}},
    {4, {3.30, 2.20, 0.00}, {3.80, 2.70, 0.55}},
    {5, {3.40, 2.30, 0.55}, {3.60, 2.55, 0.60}},
};

// make_fixture.py's A (aligned = A * raw).
Eigen::Matrix4d fixture_alignment() {
  Eigen::Matrix4d a;
  a << 0.8, -0.6, 0.0, -2.5, 0.6, 0.8, 0.0, 1.25, 0.0, 0.0, 1.0, 0.1, 0.0, 0.0, 0.0, 1.0;
  return a;
}

struct Expected {
  Vec3 centroid, lo, hi;
};

// Mean of every corner of the object's parts (each part is 8 mesh vertices) and their AABB.
Expected expected_for(int object) {
  Expected e{Vec3::Zero(), Vec3::Constant(1e9), Vec3::Constant(-1e9)};
  int n = 0;
  for (const Part& p : kParts) {
    if (p.object != object) continue;
    for (int c = 0; c < 8; ++c) {
      const Vec3 v((c & 1) ? p.hi.x() : p.lo.x(), (c & 2) ? p.hi.y() : p.lo.y(), (c & 4) ? p.hi.z() : p.lo.z());
      e.centroid += v;
      ++n;
    }
    e.lo = e.lo.cwiseMin(p.lo);
    e.hi = e.hi.cwiseMax(p.hi);
  }
  e.centroid /= n;
  return e;
}

ScanNetInputs fixture_inputs(const fs::path& scan = fixture_scan(), const std::string& tsv = fixture_tsv()) {
  return csg::io::scannet_inputs_from_folder(scan.string(), tsv);
}

// Float32 storage of the raw vertices and the rotation: a few micrometres at most.
constexpr double kTol = 1e-5;

void expect_vec(const Vec3& got, const Vec3& want, const std::string& what) {
  EXPECT_LT((got - want).cwiseAbs().maxCoeff(), kTol)
      << what << ": got " << got.transpose() << ", want " << want.transpose();
}

template <class F>
void expect_error(F&& f, ErrorCode code, const std::string& file, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "no error; expected " << csg::to_string(code) << " in " << file << " at " << field;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), code) << e.what();
    EXPECT_EQ(fs::path(e.file()).filename(), fs::path(file).filename()) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

// A writable copy of the fixture scan; tests corrupt one file of it.
class ScanCopy {
 public:
  ScanCopy() {
    fs::create_directories(dir());
    for (const auto& f : fs::directory_iterator(fixture_scan())) fs::copy_file(f.path(), dir() / f.path().filename());
  }
  fs::path dir() const { return tmp_.path() / kScan; }
  fs::path file(const std::string& suffix) const { return dir() / (kScan + suffix); }
  json load(const std::string& suffix) const { return json::parse(csg::test::read_text(file(suffix))); }
  void save(const std::string& suffix, const json& j) const { csg::test::write_text(file(suffix), j.dump()); }
  ScanNetInputs inputs(const std::string& tsv = fixture_tsv()) const { return fixture_inputs(dir(), tsv); }
  const fs::path& root() const { return tmp_.path(); }

 private:
  csg::test::TempDir tmp_;
};

const std::string kAgg = ".aggregation.json";
const std::string kSegs = "_vh_clean_2.0.010000.segs.json";

TEST(ScanNet, FolderInputs) {
  const ScanNetInputs in = fixture_inputs();
  EXPECT_EQ(in.aggregation, (fixture_scan() / (kScan + kAgg)).string());
  EXPECT_EQ(in.segs, (fixture_scan() / (kScan + kSegs)).string());
  EXPECT_EQ(in.ply, (fixture_scan() / (kScan + "_vh_clean_2.ply")).string());
  EXPECT_EQ(in.info_txt, (fixture_scan() / (kScan + ".txt")).string());
  EXPECT_EQ(in.label_map, fixture_tsv());
  EXPECT_FALSE(in.axis_alignment);
  const ScanNetInputs slash = csg::io::scannet_inputs_from_folder(fixture_scan().string() + "/", fixture_tsv());
  EXPECT_EQ(slash.ply, in.ply);

  ScanCopy copy;
  fs::remove(copy.file(kSegs));
  expect_error([&] { copy.inputs(); }, ErrorCode::io, copy.file(kSegs).string(), "");
  fs::remove(copy.file(".txt"));  // optional
  fs::remove(copy.file(kAgg));
  expect_error([&] { copy.inputs(); }, ErrorCode::io, copy.file(kAgg).string(), "");
  expect_error([&] { csg::io::scannet_inputs_from_folder((copy.root() / "nope").string(), fixture_tsv()); },
      ErrorCode::io, "nope", "");
}

TEST(ScanNet, FixtureImport) {
  const csg::Scene s = csg::io::import_scannet(fixture_inputs());
  EXPECT_EQ(s.id, kScan);
  EXPECT_EQ(s.source, "scannet");
  // The floor (objectId 0) is structure and not an object; the unannotated clutter is nothing.
  const std::map<std::string, std::pair<std::string, Role>> want = {
      {"1", {"table", Role::stationary}}, {"2", {"cup", Role::movable}}, {"3", {"office chair", Role::stationary}},
      {"4", {"nightstand", Role::stationary}},
      {"5", {"book", Role::movable}},  // raw label "books" -> the map's category column
  };
  ASSERT_EQ(s.objects.size(), want.size());
  for (const auto& [id, cat_role] : want) {
    SCOPED_TRACE("object " + id);
    const csg::Object* o = s.find_object(id);
    ASSERT_NE(o, nullptr);
    EXPECT_EQ(o->category, cat_role.first);
    EXPECT_EQ(o->role, cat_role.second);
    EXPECT_EQ(o->room, "room");
    const Expected e = expected_for(std::stoi(id));
    expect_vec(o->position, e.centroid, "centroid");
    expect_vec(o->box.min(), e.lo, "box min");
    expect_vec(o->box.max(), e.hi, "box max");
  }
  // The table's centroid is the mean of its 16 vertices, well below its box centre.
  EXPECT_NEAR(s.get_object("1").position.z(), (0.0 + 0.7 + 0.7 + 0.75) / 4.0, kTol);

  // Support from the boxes: cup on table, books on nightstand; stationary items have no parent.
  EXPECT_EQ(s.get_object("2").parent, "1");
  EXPECT_EQ(s.get_object("2").relation, Relation::on);
  EXPECT_EQ(s.get_object("5").parent, "4");
  EXPECT_EQ(s.get_object("5").relation, Relation::on);
  for (const char* id : {"1", "3", "4"}) EXPECT_TRUE(s.get_object(id).parent.empty()) << id;

  // One room: sceneType "Living room / Lounge", polygon = hull of all vertices = the floor slab.
  ASSERT_EQ(s.rooms.size(), 1u);
  const csg::Room& r = s.rooms[0];
  EXPECT_EQ(r.id, "room");
  EXPECT_EQ(r.type, "living_room");
  ASSERT_EQ(r.polygon.size(), 4u);
  EXPECT_NEAR(std::abs(csg::polygon_area(r.polygon)), 12.0, 1e-4);
  for (const csg::Vec2& corner : {csg::Vec2(0, 0), csg::Vec2(4, 0), csg::Vec2(4, 3), csg::Vec2(0, 3)}) {
    bool found = false;
    for (const csg::Vec2& p : r.polygon) found |= (p - corner).norm() < kTol;
    EXPECT_TRUE(found) << corner.transpose();
  }
  for (const csg::Object& o : s.objects) EXPECT_EQ(s.room_at(o.position.head<2>()), &r) << o.id;
  EXPECT_NO_THROW(csg::validate(s));
}

TEST(ScanNet, AlignmentOffOverrideAndStructure) {
  // Without the alignment everything stays in the raw frame: the cup's centroid is A^-1 * expected.
  ScanNetOptions raw;
  raw.align = false;
  const csg::Scene s = csg::io::import_scannet(fixture_inputs(), raw);
  const Eigen::Matrix4d a = fixture_alignment();
  const Eigen::Matrix3d rt = a.topLeftCorner<3, 3>().transpose();  // A is rigid: A^-1 = [R^T, -R^T t]
  const Vec3 c = expected_for(2).centroid;
  expect_vec(s.get_object("2").position, rt * (c - a.topRightCorner<3, 1>()), "raw cup");
  // An explicit matrix wins over the .txt: identity gives the raw frame too.
  ScanNetInputs in = fixture_inputs();
  in.axis_alignment = Eigen::Matrix4d::Identity();
  const csg::Scene s2 = csg::io::import_scannet(in);
  expect_vec(s2.get_object("2").position, s.get_object("2").position, "identity override");
  // ...and the fixture's own matrix given explicitly reproduces the aligned import.
  in.axis_alignment = fixture_alignment();
  in.info_txt.clear();
  const csg::Scene s3 = csg::io::import_scannet(in);
  expect_vec(s3.get_object("2").position, c, "explicit alignment");
  EXPECT_EQ(s3.rooms[0].type, "unknown");  // no .txt, no sceneType

  ScanNetOptions keep;
  keep.keep_structure = true;
  keep.scene_id = "my_scan";
  const csg::Scene s4 = csg::io::import_scannet(fixture_inputs(), keep);
  EXPECT_EQ(s4.id, "my_scan");
  const csg::Object* floor = s4.find_object("0");
  ASSERT_NE(floor, nullptr);
  EXPECT_EQ(floor->category, "floor");
  EXPECT_EQ(floor->role, Role::stationary);
  expect_vec(floor->box.min(), Vec3(0, 0, -0.05), "floor min");
  expect_vec(floor->box.max(), Vec3(4, 3, 0), "floor max");
}

TEST(ScanNet, RolesFileAndUnknownLabels) {
  ScanCopy copy;
  // A roles file that makes tables movable and nothing else.
  const fs::path roles = copy.root() / "roles.json";
  csg::test::write_text(roles, R"({"format": "csg-scannet-roles", "version": 1, "movable": ["Table"]})");
  ScanNetOptions opts;
  opts.roles_path = roles.string();
  const csg::Scene s = csg::io::import_scannet(copy.inputs(), opts);
  EXPECT_EQ(s.get_object("1").role, Role::movable);
  EXPECT_EQ(s.get_object("2").role, Role::stationary);
  csg::test::write_text(roles, R"({"format": "other", "movable": []})");
  expect_error([&] { csg::io::import_scannet(copy.inputs(), opts); }, ErrorCode::version, roles.string(), "format");

  // A label the map does not know keeps its raw spelling and is looked up in the role list as is.
  json agg = copy.load(kAgg);
  agg["segGroups"][2]["label"] = "coffee mug";
  agg["segGroups"][1]["label"] = "gizmo";
  copy.save(kAgg, agg);
  const csg::Scene u = csg::io::import_scannet(copy.inputs());
  EXPECT_EQ(u.get_object("2").category, "coffee mug");
  EXPECT_EQ(u.get_object("2").role, Role::movable);
  EXPECT_EQ(u.get_object("1").category, "gizmo");
  EXPECT_EQ(u.get_object("1").role, Role::stationary);
}

TEST(ScanNet, BuiltInRolesEqualDataFile) {
  const auto path = csg::test::source_dir() / "data/scannet/roles.json";
  const json j = json::parse(csg::test::read_text(path));
  EXPECT_EQ(j.at("format"), "csg-scannet-roles");
  std::vector<std::string> file_list = j.at("movable").get<std::vector<std::string>>();
  std::vector<std::string> built_in = csg::io::scannet_default_movable_categories();
  std::sort(file_list.begin(), file_list.end());
  std::sort(built_in.begin(), built_in.end());
  EXPECT_EQ(built_in, file_list);
  for (const std::string c : {"cup", "book", "pillow", "backpack", "bag"})
    EXPECT_TRUE(std::binary_search(built_in.begin(), built_in.end(), c)) << c;
  for (const std::string c : {"chair", "table", "bed", "cabinet", "trash can", "lamp", "object"})
    EXPECT_FALSE(std::binary_search(built_in.begin(), built_in.end(), c)) << c;
}

TEST(ScanNet, LabelMapFixture) {
  const ScanNetLabelMap m = ScanNetLabelMap::load(fixture_tsv());
  EXPECT_EQ(m.size(), 7u);
  const csg::io::ScanNetLabel* books = m.find("books");
  ASSERT_NE(books, nullptr);
  EXPECT_EQ(books->category, "book");
  EXPECT_EQ(books->nyu40class, "books");
  EXPECT_EQ(books->nyu40id, 23);
  EXPECT_EQ(books->id, 6);
  EXPECT_EQ(m.find(" books "), books);
  EXPECT_EQ(m.find("book"), nullptr);
  EXPECT_FALSE(m.has("gizmo"));
}

// The fixture map in ScanNet v1's layout: no raw_category column, the category column holds the
// annotators' label (v1 has no normalised spelling), nyu40class dropped as well.
std::string fixture_tsv_v1() {
  std::istringstream in(csg::test::read_text(fixture_tsv()));
  std::string line, out;
  bool header = true;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::istringstream ls(line);
    for (std::string x; std::getline(ls, x, '\t');) f.push_back(x);
    // v2 columns: id raw_category category count nyu40id eigen13id nyuClass nyu40class ...
    if (header) {
      out += "id\tcategory\tcount\tnyuId\tnyu40id\teigen13id\tnyuClass\n";
      header = false;
    } else {
      out += f[0] + "\t" + f[1] + "\t" + f[3] + "\t0\t" + f[4] + "\t" + f[5] + "\t" + f[6] + "\n";
    }
  }
  return out;
}

TEST(ScanNet, LabelMapV1) {
  const ScanNetLabelMap m = ScanNetLabelMap::parse(fixture_tsv_v1(), "scannet-labels.combined.tsv");
  EXPECT_EQ(m.version(), 1);
  EXPECT_EQ(ScanNetLabelMap::load(fixture_tsv()).version(), 2);
  EXPECT_EQ(m.size(), 7u);
  const csg::io::ScanNetLabel* books = m.find("books");
  ASSERT_NE(books, nullptr);
  EXPECT_EQ(books->category, "books");  // the raw label: v1 has nothing else
  EXPECT_EQ(books->nyu40id, 23);
  EXPECT_EQ(books->id, 6);
  EXPECT_EQ(m.find("floor")->nyu40class, "floor");  // from nyu40id 2, the column being absent
  EXPECT_EQ(m.find("table")->nyu40class, "");
  // A v1 header without nyu40id, and a v1 row whose id is no integer.
  expect_error([&] { ScanNetLabelMap::parse("id\tcategory\tcount\n1\tcup\t3\n", "v1.tsv"); }, ErrorCode::parse,
      "v1.tsv", "line 1.nyu40id");
  expect_error([&] { ScanNetLabelMap::parse("id\tcategory\tcount\tnyuId\tnyu40id\nx\tcup\t3\t0\t40\n", "v1.tsv"); },
      ErrorCode::parse, "v1.tsv", "line 2.id");
  expect_error(
      [&] {
        ScanNetLabelMap::parse("id\tcategory\tcount\tnyuId\tnyu40id\n1\tcup\t3\t0\t40\n2\tcup\t1\t0\t40\n", "v1.tsv");
      },
      ErrorCode::invalid, "v1.tsv", "line 3.category");
}

TEST(ScanNet, ImportsWithAV1LabelMap) {
  csg::test::TempDir tmp;
  csg::test::write_text(tmp / "scannet-labels.combined.tsv", fixture_tsv_v1());
  const csg::Scene v1 =
      csg::io::import_scannet(fixture_inputs(fixture_scan(), (tmp / "scannet-labels.combined.tsv").string()));
  const csg::Scene v2 = csg::io::import_scannet(fixture_inputs());
  ASSERT_EQ(v1.objects.size(), v2.objects.size());  // the floor is structure in both (nyu40id 2)
  for (std::size_t k = 0; k < v1.objects.size(); ++k) {
    const csg::Object& a = v1.objects[k];
    const csg::Object& b = v2.objects[k];
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.role, b.role) << a.category;  // "books" is movable as "book" is
    EXPECT_EQ(a.parent, b.parent) << a.category;
    EXPECT_EQ(a.category == "books" ? "book" : a.category, b.category);
  }
}

// The real v1 map (scannet-labels.combined.tsv of the 2017 release) has rows whose NYU ids and
// classes are empty: the whole map was refused at the first. The fixture in that shape
// (make_fixture.py, scannet-labels.v1-fixture.tsv) keeps them with their other columns.
TEST(ScanNet, TheV1MapWithEmptyNyu40IdsImports) {
  const std::string v1 = (fixture_root() / "scannet-labels.v1-fixture.tsv").string();
  const ScanNetLabelMap m = ScanNetLabelMap::load(v1);
  EXPECT_EQ(m.version(), 1);
  EXPECT_EQ(m.size(), 8u);
  for (const char* raw : {"coffee table with drawers", "sock pile"}) {
    const csg::io::ScanNetLabel* row = m.find(raw);
    ASSERT_NE(row, nullptr) << raw;
    EXPECT_EQ(row->nyu40id, 0);
    EXPECT_EQ(row->nyu40class, "");
    EXPECT_EQ(row->category, raw);
  }
  EXPECT_EQ(m.find("books")->nyu40id, 23);
  EXPECT_EQ(m.find("floor")->nyu40class, "floor");
  const csg::Scene s = csg::io::import_scannet(fixture_inputs(fixture_scan(), v1));
  const csg::Scene v2 = csg::io::import_scannet(fixture_inputs());
  ASSERT_EQ(s.objects.size(), v2.objects.size());
  // Without an id column (as v1 maps may come) rows are numbered by their lines; a nyu40id that
  // is present must still be an integer.
  const ScanNetLabelMap no_id =
      ScanNetLabelMap::parse("category\tcount\tnyuId\tnyu40id\ncup\t3\t\t\nmug\t1\t2\t40\n", "v1.tsv");
  EXPECT_EQ(no_id.find("mug")->id, 3);
  EXPECT_EQ(no_id.find("cup")->nyu40id, 0);
  expect_error([&] { ScanNetLabelMap::parse("category\tcount\tnyuId\tnyu40id\ncup\t3\t\tforty\n", "v1.tsv"); },
      ErrorCode::parse, "v1.tsv", "line 2.nyu40id");
}

TEST(ScanNet, LabelMapErrors) {
  const std::string f = "labels.tsv";
  const std::string head = "id\traw_category\tcategory\tcount\tnyu40id\teigen13id\tnyuClass\tnyu40class\n";
  expect_error([&] { ScanNetLabelMap::parse("id\traw_category\tcategory\tnyu40id\n1\tcup\tcup\t40\n", f); },
      ErrorCode::parse, f, "line 1.nyu40class");
  expect_error([&] { ScanNetLabelMap::parse("id,raw_category,category,nyu40id,nyu40class\n", f); }, ErrorCode::parse, f,
      "line 1.category");
  expect_error(
      [&] {
        ScanNetLabelMap::parse(head + "1\tcup\tcup\t3\t40\t7\tcup\totherprop\n2\tmug\tcup\t1\tforty\t\t\tx\n", f);
      },
      ErrorCode::parse, f, "line 3.nyu40id");
  expect_error([&] { ScanNetLabelMap::parse(head + "x\tcup\tcup\t3\t40\t7\tcup\totherprop\n", f); }, ErrorCode::parse,
      f, "line 2.id");
  expect_error([&] { ScanNetLabelMap::parse(head + "1\tcup\tcup\t3\t40\n", f); }, ErrorCode::parse, f, "line 2");
  expect_error(
      [&] {
        ScanNetLabelMap::parse(
            head + "1\tcup\tcup\t3\t40\t7\tcup\totherprop\n2\tcup\tmug\t1\t40\t7\tcup\totherprop\n", f);
      },
      ErrorCode::invalid, f, "line 3.raw_category");
  expect_error([&] { ScanNetLabelMap::parse("\n\n", f); }, ErrorCode::parse, f, "line 1");
  expect_error([&] { ScanNetLabelMap::parse(head + "1\tcup\tcu\xffp\t3\t40\t7\tcup\totherprop\n", f); },
      ErrorCode::parse, f, "");
  expect_error([&] { ScanNetLabelMap::load("/nonexistent/labels.tsv"); }, ErrorCode::io, "labels.tsv", "");
}

TEST(ScanNet, AggregationAndSegsErrors) {
  {  // a segment no vertex has
    ScanCopy c;
    json agg = c.load(kAgg);
    agg["segGroups"][2]["segments"] = json::array({36});
    c.save(kAgg, agg);
    expect_error([&] { csg::io::import_scannet(c.inputs()); }, ErrorCode::invalid, c.file(kAgg).string(),
        "segGroups[2].segments[0]");
  }
  {  // segs and PLY disagree on the vertex count
    ScanCopy c;
    json segs = c.load(kSegs);
    segs["segIndices"].erase(segs["segIndices"].size() - 1);
    c.save(kSegs, segs);
    expect_error(
        [&] { csg::io::import_scannet(c.inputs()); }, ErrorCode::invalid, c.file(kSegs).string(), "segIndices");
  }
  const auto expect_agg = [](const std::function<void(json&)>& edit, ErrorCode code, const std::string& field) {
    ScanCopy c;
    json agg = c.load(kAgg);
    edit(agg);
    c.save(kAgg, agg);
    expect_error([&] { csg::io::import_scannet(c.inputs()); }, code, c.file(kAgg).string(), field);
  };
  expect_agg([](json& a) { a["segGroups"][2]["objectId"] = "2"; }, ErrorCode::parse, "segGroups[2].objectId");
  expect_agg([](json& a) { a["segGroups"][2]["objectId"] = 1; }, ErrorCode::invalid, "segGroups[2].objectId");
  expect_agg([](json& a) { a["segGroups"][2]["objectId"] = -4; }, ErrorCode::invalid, "segGroups[2].objectId");
  expect_agg([](json& a) { a["segGroups"][0]["label"] = 7; }, ErrorCode::parse, "segGroups[0].label");
  expect_agg([](json& a) { a["segGroups"][1]["segments"] = "92,65"; }, ErrorCode::parse, "segGroups[1].segments");
  expect_agg([](json& a) { a["segGroups"][1]["segments"][1] = 6.5; }, ErrorCode::parse, "segGroups[1].segments[1]");
  expect_agg([](json& a) { a["segGroups"] = json::object(); }, ErrorCode::parse, "segGroups");
  expect_agg([](json& a) { a.erase("segGroups"); }, ErrorCode::parse, "segGroups");
  expect_agg([](json& a) { a["segGroups"][3].erase("label"); }, ErrorCode::parse, "segGroups[3].label");
  expect_agg([](json& a) { a["segGroups"][3] = 3; }, ErrorCode::parse, "segGroups[3]");
  {
    ScanCopy c;
    json segs = c.load(kSegs);
    segs["segIndices"][5] = "x";
    c.save(kSegs, segs);
    expect_error(
        [&] { csg::io::import_scannet(c.inputs()); }, ErrorCode::parse, c.file(kSegs).string(), "segIndices[5]");
  }
  {
    ScanCopy c;
    csg::test::write_text(c.file(kSegs), "{\"segIndices\": [1, 2,");
    expect_error([&] { csg::io::import_scannet(c.inputs()); }, ErrorCode::parse, c.file(kSegs).string(), "");
  }
}

TEST(ScanNet, InfoTxtAndPlyErrors) {
  {
    ScanCopy c;
    csg::test::write_text(c.file(".txt"), "axisAlignment = 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0\nsceneType = Kitchen\n");
    expect_error(
        [&] { csg::io::import_scannet(c.inputs()); }, ErrorCode::parse, c.file(".txt").string(), "axisAlignment");
    csg::test::write_text(c.file(".txt"), "axisAlignment = 1 0 0 0 0 1 0 0 0 0 1 0 0 0 1 1\n");
    expect_error(
        [&] { csg::io::import_scannet(c.inputs()); }, ErrorCode::invalid, c.file(".txt").string(), "axisAlignment");
    csg::test::write_text(c.file(".txt"), "axisAlignment = 1 0 0 0 0 1 0 0 0 0 1 zero 0 0 0 1\n");
    expect_error(
        [&] { csg::io::import_scannet(c.inputs()); }, ErrorCode::parse, c.file(".txt").string(), "axisAlignment");
    csg::test::write_text(c.file(".txt"), "sceneType = Bedroom / Hotel\n");
    const csg::Scene s = csg::io::import_scannet(c.inputs());
    EXPECT_EQ(s.rooms[0].type, "bedroom");
  }
  {  // a PLY whose header promises more vertices than it holds
    ScanCopy c;
    std::string ply = csg::test::read_text(c.file("_vh_clean_2.ply"));
    std::string more = ply;
    more.replace(more.find("element vertex 80"), 17, "element vertex 800");  // 800 x 16 bytes > the file
    csg::test::write_text(c.file("_vh_clean_2.ply"), more);
    expect_error(
        [&] { csg::io::import_scannet(c.inputs()); }, ErrorCode::parse, c.file("_vh_clean_2.ply").string(), "vertex");
    // 99 vertices fit in the bytes, but then the faces are read from the wrong offset: still an error.
    more = ply;
    more.replace(more.find("element vertex 80"), 17, "element vertex 99");
    csg::test::write_text(c.file("_vh_clean_2.ply"), more);
    EXPECT_THROW(csg::io::import_scannet(c.inputs()), csg::Error);
  }
}

// --- with the public ScanNet metadata (skipped when ../shared is absent) ------------------------

TEST(ScanNetData, RealLabelMap) {
  CSG_REQUIRE_DATA("scannet_meta/scanrefer/scannetv2-labels.combined.tsv");
  const std::string tsv = (csg::test::data_dir() / "scannet_meta/scanrefer/scannetv2-labels.combined.tsv").string();
  const ScanNetLabelMap m = ScanNetLabelMap::load(tsv);
  EXPECT_EQ(m.size(), 607u);  // the README's count of raw categories
  ASSERT_TRUE(m.has("books") && m.has("kitchen cabinets") && m.has("wardrobe cabinet"));
  EXPECT_EQ(m.find("books")->category, "book");
  EXPECT_EQ(m.find("books")->nyu40class, "books");
  EXPECT_EQ(m.find("books")->nyu40id, 23);
  EXPECT_EQ(m.find("kitchen cabinets")->category, "kitchen cabinet");
  EXPECT_EQ(m.find("wardrobe cabinet")->category, "wardrobe");  // "wardrobe " in the file: trimmed

  // Every movable class of the role list is a category the map produces.
  std::set<std::string> categories;
  std::ifstream in(tsv);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    const auto a = line.find('\t'), b = line.find('\t', a + 1), c = line.find('\t', b + 1);
    std::string cat = line.substr(b + 1, c - b - 1);
    while (!cat.empty() && cat.back() == ' ') cat.pop_back();
    categories.insert(cat);
  }
  for (const std::string& mv : csg::io::scannet_default_movable_categories()) EXPECT_TRUE(categories.count(mv)) << mv;

  // The fixture imports the same way with the real map.
  const csg::Scene s = csg::io::import_scannet(fixture_inputs(fixture_scan(), tsv));
  EXPECT_EQ(s.get_object("5").category, "book");
  EXPECT_EQ(s.get_object("2").role, Role::movable);
  EXPECT_EQ(s.get_object("2").parent, "1");
  EXPECT_EQ(s.objects.size(), 5u);
}

TEST(ScanNetData, Referit3dAxisAlignment) {
  CSG_REQUIRE_DATA("scannet_meta/referit3d/scans_axis_alignment_matrices.json");
  const std::string p = (csg::test::data_dir() / "scannet_meta/referit3d/scans_axis_alignment_matrices.json").string();
  const Eigen::Matrix4d m = csg::io::load_scannet_axis_alignment(p, "scene0000_00");
  // The first row and the z translation as written in the file.
  EXPECT_DOUBLE_EQ(m(0, 0), 0.945519);
  EXPECT_DOUBLE_EQ(m(0, 1), 0.325568);
  EXPECT_DOUBLE_EQ(m(0, 3), -5.38439);
  EXPECT_DOUBLE_EQ(m(2, 3), -0.06435);
  EXPECT_DOUBLE_EQ(m(3, 3), 1.0);
  expect_error([&] { csg::io::load_scannet_axis_alignment(p, "scene9999_99"); }, ErrorCode::invalid, p, "scene9999_99");
}

}  // namespace
