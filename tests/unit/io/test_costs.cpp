// Work in proportion to the input (docs/reliability.md, "Limits"): a label file's long line or
// millions of empty lines cost no memory per field or line and its messages quote at most a few
// dozen bytes; a ScanNet scan whose instances share segments costs vertices + listed segments,
// not instances x vertices.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>

#include "csg/io/scannet.hpp"
#include "csg/io/spark_dsg.hpp"
#include "csg_test.hpp"

namespace {

using namespace csg::test;
using csg::Error;
using csg::ErrorCode;

TEST(LabelFiles, ALongLineIsRefusedWithoutSplittingItAndTheMessageQuotesLittle) {
  // 20 M commas on one line (a 100 MB one took 2.2 GB: one string view per field).
  const std::string csv = "label,name\n" + std::string(20 << 20, ',') + "\n";
  Error e = catch_error([&] { (void)csg::io::parse_label_names(csv, "big.csv"); });
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_EQ(e.field(), "line 2");
  EXPECT_LT(std::strlen(e.what()), 200u);
  // A label that is no integer is quoted in part.
  e = catch_error(
      [&] { (void)csg::io::parse_label_names("1,mug\n" + std::string(1 << 20, '7') + "x,cup\n", "l.csv"); });
  EXPECT_EQ(e.code(), ErrorCode::parse);
  EXPECT_LT(std::strlen(e.what()), 200u);
  EXPECT_NE(e.problem().find("(1048577 bytes)"), std::string::npos) << e.what();
  // The same in a YAML flow entry of 10 M pairs.
  std::string yaml = "label_names:\n  - {label: 1, name: mug";
  for (int i = 0; i < 1'000'000; ++i) yaml += ", a: b";
  yaml += "}\n";
  const csg::io::LabelNames names = csg::io::parse_label_names(yaml, "flow.yaml");
  EXPECT_EQ(names.size(), 1u);
  EXPECT_EQ(names.at(1), "mug");
}

TEST(LabelFiles, NoLabelsAtAllIsAnErrorNotASilentFallback) {
  // Millions of empty lines, a header-only CSV, an empty label_names list: the graph's own
  // label space would be used without a word.
  for (const auto& [text_, file_] : std::vector<std::pair<std::string, std::string>>{
           {std::string(10 << 20, '\n'), "empty-lines.csv"}, {"label,name\n", "header-only.csv"}, {"", "empty.csv"},
           {"label_names:\nother: 1\n", "no-entries.yaml"}, {"# comment\nlabel_names:\n", "nothing.yaml"}}) {
    const std::string& text = text_;  // Clang 14 cannot capture a structured binding
    const std::string& file = file_;
    SCOPED_TRACE(file);
    const Error e = catch_error([&] { (void)csg::io::parse_label_names(text, file); });
    EXPECT_EQ(e.code(), ErrorCode::invalid) << e.what();
    EXPECT_NE(std::string(e.what()).find("label"), std::string::npos) << e.what();
  }
  // A second top-level label_names list would be ignored: refused.
  const Error e = catch_error([] {
    (void)csg::io::parse_label_names(
        "label_names:\n  - {label: 1, name: mug}\nmetadata: x\nlabel_names:\n  - {label: 2, name: cup}\n", "two.yaml");
  });
  EXPECT_EQ(e.code(), ErrorCode::invalid);
  EXPECT_EQ(e.field(), "line 4");
  EXPECT_NE(e.problem().find("second top-level 'label_names:'"), std::string::npos) << e.what();
}

// A scan of `vertices` vertices in `segments` segments and `instances` instances that each list
// every segment: the case that cost instances x vertices.
struct SharedScan {
  TempDir tmp;
  csg::io::ScanNetInputs in;
  SharedScan(std::size_t vertices, std::size_t segments, std::size_t instances) {
    const fs::path dir = tmp / "scene0997_00";
    fs::create_directories(dir);
    std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(vertices) +
                      "\nproperty float x\nproperty float y\nproperty float z\nelement face 0\n"
                      "property list uchar int vertex_indices\nend_header\n";
    std::string segs = R"({"sceneId": "scannet.scene0997_00", "segIndices": [)";
    for (std::size_t i = 0; i < vertices; ++i) {
      const float p[3] = {static_cast<float>(i % 1000) * 0.004f, static_cast<float>(i / 1000 % 1000) * 0.004f,
          static_cast<float>(i % 7) * 0.1f + 0.05f};
      ply.append(reinterpret_cast<const char*>(p), sizeof p);
      segs += (i ? "," : "") + std::to_string(i * segments / vertices);
    }
    segs += "]}";
    std::string all;
    for (std::size_t s = 0; s < segments; ++s) all += (s ? "," : "") + std::to_string(s);
    std::string agg = R"({"sceneId": "scannet.scene0997_00", "segGroups": [)";
    for (std::size_t k = 0; k < instances; ++k)
      agg += (k ? "," : "") + std::string(R"({"id": )") + std::to_string(k) + R"(, "objectId": )" + std::to_string(k) +
             R"(, "label": ")" + (k % 2 ? "table" : "cup") + R"(", "segments": [)" + all + "]}";
    agg += "]}";
    write_text(dir / "scene0997_00_vh_clean_2.ply", ply);
    write_text(dir / "scene0997_00_vh_clean_2.0.010000.segs.json", segs);
    write_text(dir / "scene0997_00.aggregation.json", agg);
    in = csg::io::scannet_inputs_from_folder(
        dir.string(), (source_dir() / "tests/data/scannet/scannetv2-labels.fixture.tsv").string());
  }
};

TEST(ScanNetCost, InstancesSharingSegmentsCostTheirSegmentsNotTheirVertices) {
  const SharedScan small(20'000, 50, 30);
  const csg::Scene s = csg::io::import_scannet(small.in);
  ASSERT_EQ(s.objects.size(), 30u);
  // Every instance is the whole scan: the union of the segments' boxes and their mean.
  for (const csg::Object& o : s.objects) {
    EXPECT_NEAR(o.box.min().x(), 0.0, 1e-6);
    EXPECT_NEAR(o.box.max().x(), 999 * 0.004, 1e-5);
    EXPECT_NEAR(o.box.max().y(), 19 * 0.004, 1e-5);
    EXPECT_NEAR(o.position.x(), 499.5 * 0.004, 1e-4);
  }
#if !defined(CSG_SANITIZED)
  // 20 times the instances on the same vertices: about the same time (it was 20 times the work:
  // 2,000 instances on 1 M vertices took 9.5 s).
  const SharedScan few(400'000, 200, 100), many(400'000, 200, 2000);
  auto time = [](const SharedScan& scan) {
    const auto t0 = std::chrono::steady_clock::now();
    (void)csg::io::import_scannet(scan.in);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const double t_few = time(few), t_many = time(many);
  EXPECT_LT(t_many, 4 * t_few + 0.3) << "100 instances: " << t_few << " s, 2000: " << t_many << " s";
#endif
}

}  // namespace
