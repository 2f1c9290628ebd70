#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "csg/error.hpp"
#include "csg/sha256.hpp"
#include "csg/model/weights_file.hpp"
#include "csg_test.hpp"

using namespace csg::model;
using csg::test::TempDir;

namespace {

ModelConfig cfg() {
  ModelConfig c;
  c.node_features = 6;
  c.edge_text_features = 4;
  c.edge_numeric_features = 1;
  c.gat_heads = 2;
  c.gat_channels = 4;
  c.tc_heads = 2;
  c.tc_channels = 3;
  c.mlp_hidden = 5;
  c.beta = true;
  c.flow = TargetFlow::both_ways;
  return c;
}

std::vector<GraphInput> cases() {
  std::vector<GraphInput> v;
  for (int i = 0; i < 3; ++i) {
    RandomGraphOptions o;
    o.num_nodes = 3 + 4 * i;
    v.push_back(random_graph_input(cfg(), o, 1000 + static_cast<std::uint64_t>(i)));
  }
  return v;
}

std::string slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}
void spit(const std::string& p, const std::string& s) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f << s;
}

csg::ErrorCode code_of(const std::string& path, bool verify = true, std::string* field = nullptr) {
  try {
    load_model(path, verify);
  } catch (const csg::Error& e) {
    if (field) *field = e.field();
    return e.code();
  }
  return csg::ErrorCode{0};
}

// Replaces the first occurrence of `from` in the JSON header by `to` (same length keeps the
// tensor data where it was).
void patch(std::string& file, const std::string& from, const std::string& to) {
  const auto at = file.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  ASSERT_EQ(from.size(), to.size());
  file.replace(at, from.size(), to);
}

TEST(WeightsFile, RoundTripAndSelfTest) {
  TempDir dir;
  const std::string path = (dir / "m.csgmodel").string();
  Model m(cfg());
  m.init_random(42);
  nlohmann::ordered_json feats = {{"text_encoder", "test"}, {"dims", {3, 2, 1}}};
  save_model(path, m, feats, cases());
  const LoadedModel lm = load_model(path);
  EXPECT_EQ(lm.model.config(), m.config());
  ASSERT_EQ(lm.model.num_parameters(), m.num_parameters());
  for (std::size_t i = 0; i < m.num_parameters(); ++i) ASSERT_EQ(lm.model.parameters()[i], m.parameters()[i]);
  EXPECT_EQ(lm.features, feats);
  ASSERT_EQ(lm.tests.size(), 3u);
  // The stored expected outputs are the model's outputs on the stored inputs.
  Workspace<float> w;
  const auto p = m.forward(lm.tests[2].input, w);
  ASSERT_EQ(p.size(), lm.tests[2].expected.size());
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_EQ(p[i], lm.tests[2].expected[i]);
  // The hash is the SHA-256 of the last data_bytes bytes of the file.
  const std::string bytes = slurp(path);
  EXPECT_EQ(lm.sha256, csg::sha256_hex(bytes.substr(bytes.size() - m.num_parameters() * 4)));
  EXPECT_EQ(std::memcmp(bytes.data(), "csg-model\n\x1a", 12), 0);
}

TEST(WeightsFile, DetectsCorruption) {
  TempDir dir;
  const std::string path = (dir / "m.csgmodel").string();
  Model m(cfg());
  m.init_random(7);
  save_model(path, m, nlohmann::ordered_json::object(), cases());
  const std::string good = slurp(path);
  std::string field;

  std::string bad = good;
  bad[bad.size() - 5] ^= 0x01;  // flip one bit of the last tensor
  spit(path, bad);
  EXPECT_EQ(code_of(path, true, &field), csg::ErrorCode::verify);
  EXPECT_EQ(field, "sha256");
  EXPECT_EQ(code_of(path, false), csg::ErrorCode{0});  // without verify it loads

  bad = good;
  bad[0] = 'X';
  spit(path, bad);
  EXPECT_EQ(code_of(path), csg::ErrorCode::version);

  bad = good;
  bad[12] = 2;  // format version
  spit(path, bad);
  EXPECT_EQ(code_of(path), csg::ErrorCode::version);

  bad = good.substr(0, good.size() - 8);
  spit(path, bad);
  EXPECT_EQ(code_of(path), csg::ErrorCode::parse);

  bad = good;
  patch(bad, "\"shape\":[2,4]", "\"shape\":[4,2]");  // gat1.att_src
  spit(path, bad);
  EXPECT_EQ(code_of(path, true, &field), csg::ErrorCode::invalid);
  EXPECT_EQ(field, "tensors[1].shape");
  try {
    load_model(path);
  } catch (const csg::Error& e) {
    EXPECT_NE(std::string(e.what()).find("gat1.att_src"), std::string::npos) << e.what();
  }
}

TEST(WeightsFile, TestCaseMismatchNamesCaseAndPosition) {
  TempDir dir;
  const std::string path = (dir / "m.csgmodel").string();
  Model m(cfg());
  m.init_random(9);
  // Save, then save a different model's tensors under the same header: every test case fails.
  save_model(path, m, nlohmann::ordered_json::object(), cases());
  std::string a = slurp(path);
  Model m2(cfg());
  m2.init_random(10);
  const std::string other = (dir / "o.csgmodel").string();
  save_model(other, m2, nlohmann::ordered_json::object(), {});
  const std::string b = slurp(other);
  const std::size_t nbytes = m.num_parameters() * 4;
  a.replace(a.size() - nbytes, nbytes, b.substr(b.size() - nbytes));
  // fix the hash so that the test cases are what fails
  const std::string h_old = csg::sha256_hex(slurp(path).substr(a.size() - nbytes));
  const std::string h_new = csg::sha256_hex(a.substr(a.size() - nbytes));
  patch(a, h_old, h_new);
  spit(path, a);
  try {
    load_model(path);
    ADD_FAILURE() << "no error";
  } catch (const csg::Error& e) {
    EXPECT_EQ(e.code(), csg::ErrorCode::verify);
    EXPECT_EQ(e.field().rfind("test_cases[0].output[", 0), 0u) << e.field();
    EXPECT_NE(e.problem().find("the file says"), std::string::npos);
  }
}

TEST(WeightsFile, RejectsNonObjectFeatures) {
  TempDir dir;
  Model m(cfg());
  EXPECT_THROW(save_model((dir / "x").string(), m, nlohmann::ordered_json::array(), {}), csg::Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "x"));
}

}  // namespace
