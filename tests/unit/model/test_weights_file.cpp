#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "csg/error.hpp"
#include "csg/model/weights_file.hpp"
#include "csg/sha256.hpp"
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
  // every option beyond the paper, so that the file carries them all
  c.node_attributes = 2;
  c.pair_priors = 3;
  c.prior_use = kPriorTargetEdge | kPriorLogit;
  c.bilinear_rank = 2;
  c.gat_layers = 1;
  return c;
}

constexpr std::size_t kTrailer = 48;

/// Recomputes the trailer of a version-2 file after a deliberate edit.
void reseal(std::string& file) {
  std::string body = file.substr(0, file.size() - kTrailer);
  const std::uint64_t c = weights_checksum(body);
  csg::Sha256 sha;
  sha.update(body);
  const auto d = sha.finish();
  std::string tr = file.substr(file.size() - kTrailer, 8);
  for (int i = 0; i < 8; ++i) tr += static_cast<char>((c >> (8 * i)) & 0xff);
  tr.append(reinterpret_cast<const char*>(d.data()), d.size());
  file = body + tr;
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

csg::ErrorCode code_of(const std::string& path, Verify verify = Verify::sha256, std::string* field = nullptr) {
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
  EXPECT_EQ(lm.features(), feats);
  ASSERT_EQ(lm.tests.size(), 3u);
  // The stored expected outputs are the model's outputs on the stored inputs.
  Workspace<float> w;
  const auto p = m.forward(lm.tests[2].input, w);
  ASSERT_EQ(p.size(), lm.tests[2].expected.size());
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_EQ(p[i], lm.tests[2].expected[i]);
  // The trailer: a tag, the checksum and the SHA-256 of every byte before it.
  const std::string bytes = slurp(path);
  const std::string body = bytes.substr(0, bytes.size() - kTrailer);
  EXPECT_EQ(bytes.substr(body.size(), 8), "csgm-end");
  EXPECT_EQ(lm.sha256, csg::sha256_hex(body));
  EXPECT_EQ(std::memcmp(bytes.data(), "csg-model\n\x1a", 12), 0);
  EXPECT_EQ(static_cast<unsigned char>(bytes[12]), kWeightsFormatVersion);
  // A calibration survives the round trip.
  m.set_calibration({0.8, -0.25, -0.5});
  save_model(path, m, feats, cases());
  EXPECT_EQ(load_model(path).model.calibration(), (Calibration{0.8, -0.25, -0.5}));
}

TEST(WeightsFile, ReadsVersionOneFiles) {
  // A version-1 file written by hand from its documented layout: the paper architecture, no
  // trailer, the SHA-256 of the tensor bytes in the header.
  TempDir dir;
  const std::string path = (dir / "v1.csgmodel").string();
  ModelConfig c = paper_config(6, 4, 1, TargetFlow::into_target);
  c.gat_heads = 2, c.gat_channels = 3, c.tc_heads = 2, c.tc_channels = 3, c.mlp_hidden = 5;
  Model m(c);
  m.init_random(3);
  std::string data(m.num_parameters() * 4, '\0');
  std::memcpy(data.data(), m.parameters().data(), data.size());  // little-endian host
  nlohmann::ordered_json h;
  h["format"] = "csg-model";
  h["version"] = 1;
  h["architecture"] = {{"model", "CSG-TL"}, {"node_features", 6}, {"edge_text_features", 4},
      {"edge_numeric_features", 1},
      {"gat", {{"layers", 2}, {"heads", 2}, {"channels", 3}, {"concat", true}, {"negative_slope", 0.2},
                  {"self_loops", true}, {"activation", "elu"}}},
      {"transformer", {{"heads", 2}, {"channels", 3}, {"concat", true}, {"root_weight", true}, {"beta", false},
                          {"activation", "none"}}},
      {"head", {{"hidden", 5}, {"activation", "relu"}, {"output", "sigmoid"}}}, {"target_flow", "into_target"}};
  h["features"] = nlohmann::ordered_json::object();
  nlohmann::ordered_json tensors = nlohmann::ordered_json::array();
  for (const auto& t : m.tensors())
    tensors.push_back({{"name", t.name}, {"dtype", "float32"}, {"shape", {t.rows, t.cols}}, {"offset", t.offset * 4}});
  h["tensors"] = tensors;
  h["data_bytes"] = data.size();
  h["sha256"] = csg::sha256_hex(data);
  h["test_cases"] = nlohmann::ordered_json::array();
  const std::string header = h.dump();
  std::string file = std::string("csg-model\n\x1a", 12);
  for (int i = 0; i < 4; ++i) file += static_cast<char>((1u >> (8 * i)) & 0xff);
  for (int i = 0; i < 8; ++i) file += static_cast<char>((header.size() >> (8 * i)) & 0xff);
  file += header;
  file.append((64 - file.size() % 64) % 64, '\0');
  file += data;
  spit(path, file);
  const LoadedModel lm = load_model(path, Verify::sha256);
  EXPECT_EQ(lm.model.config(), c);
  for (std::size_t i = 0; i < m.num_parameters(); ++i) ASSERT_EQ(lm.model.parameters()[i], m.parameters()[i]);
  file[file.size() - 3] ^= 0x10;
  spit(path, file);
  std::string field;
  EXPECT_EQ(code_of(path, Verify::checksum, &field), csg::ErrorCode::verify);
  EXPECT_EQ(field, "sha256");
}

TEST(WeightsFile, DetectsCorruption) {
  TempDir dir;
  const std::string path = (dir / "m.csgmodel").string();
  Model m(cfg());
  m.init_random(7);
  save_model(path, m, {{"text_encoder", "test"}}, cases());
  const std::string good = slurp(path);
  std::string field;

  std::string bad = good;
  bad[bad.size() - kTrailer - 5] ^= 0x01;  // flip one bit of the last tensor
  spit(path, bad);
  EXPECT_EQ(code_of(path, Verify::checksum, &field), csg::ErrorCode::verify);
  EXPECT_EQ(field, "trailer");
  EXPECT_EQ(code_of(path, Verify::none), csg::ErrorCode{0});  // without verification it loads

  // The header is covered too: one flipped bit in a feature option of the header is caught.
  bad = good;
  const auto at = bad.find("\"text_encoder\"");
  ASSERT_NE(at, std::string::npos);
  bad[at + 2] ^= 0x01;
  spit(path, bad);
  EXPECT_EQ(code_of(path, Verify::checksum, &field), csg::ErrorCode::verify);
  EXPECT_EQ(field, "trailer");
  // ... and a forged checksum with an untouched SHA-256 by the full check.
  bad = good;
  bad[bad.size() - 40] ^= 0x01;
  spit(path, bad);
  EXPECT_EQ(code_of(path, Verify::checksum), csg::ErrorCode::verify);

  bad = good;
  bad[0] = 'X';
  spit(path, bad);
  EXPECT_EQ(code_of(path), csg::ErrorCode::version);

  bad = good;
  bad[12] = 3;  // format version
  spit(path, bad);
  EXPECT_EQ(code_of(path), csg::ErrorCode::version);

  bad = good.substr(0, good.size() - 8);
  spit(path, bad);
  EXPECT_EQ(code_of(path), csg::ErrorCode::parse);

  bad = good;
  patch(bad, "\"shape\":[2,4]", "\"shape\":[4,2]");  // gat1.att_src
  reseal(bad);
  spit(path, bad);
  EXPECT_EQ(code_of(path, Verify::sha256, &field), csg::ErrorCode::invalid);
  EXPECT_EQ(field, "tensors[1].shape");
  try {
    load_model(path);
  } catch (const csg::Error& e) {
    EXPECT_NE(std::string(e.what()).find("gat1.att_src"), std::string::npos) << e.what();
  }
}

// `file` with the tensors of `other` (a model of the same shape), resealed, so that only its
// self-test cases no longer match.
std::string with_tensors_of(std::string file, const Model& other, const TempDir& dir) {
  const std::string path = (dir / "o.csgmodel").string();
  save_model(path, other, nlohmann::ordered_json::object(), {});
  const std::string b = slurp(path);
  const std::size_t nbytes = other.num_parameters() * 4;
  file.replace(file.size() - kTrailer - nbytes, nbytes, b.substr(b.size() - kTrailer - nbytes, nbytes));
  reseal(file);
  return file;
}

TEST(WeightsFile, TestCaseMismatchNamesCaseAndPosition) {
  TempDir dir;
  const std::string path = (dir / "m.csgmodel").string();
  Model m(cfg());
  m.init_random(9);
  // Save, then save a different model's tensors under the same header: every test case fails.
  save_model(path, m, nlohmann::ordered_json::object(), cases());
  Model m2(cfg());
  m2.init_random(10);
  std::string a = with_tensors_of(slurp(path), m2, dir);  // so that the test cases are what fails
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

// Verify::integrity (the tools' start-up) checks the checksum but neither parses nor runs the
// self-tests: the same file whose test cases fail under Verify::checksum loads, with the same
// tensors and features; a damaged byte inside the skipped test cases still fails the checksum.
TEST(WeightsFile, IntegrityLoadSkipsTheSelfTestsButNotTheChecksum) {
  TempDir dir;
  const std::string path = (dir / "m.csgmodel").string();
  Model m(cfg());
  m.init_random(9);
  nlohmann::ordered_json feats = {{"text_encoder", "test"}, {"note", "a \"test_cases\": [ in a string"}};
  save_model(path, m, feats, cases());
  Model m2(cfg());
  m2.init_random(10);
  std::string a = with_tensors_of(slurp(path), m2, dir);
  spit(path, a);
  EXPECT_THROW(load_model(path, Verify::checksum), csg::Error);
  const LoadedModel lm = load_model(path, Verify::integrity);
  EXPECT_TRUE(lm.tests.empty());
  EXPECT_EQ(lm.features(), feats);
  for (std::size_t i = 0; i < m2.num_parameters(); ++i) ASSERT_EQ(lm.model.parameters()[i], m2.parameters()[i]);
  // One byte of a test case's input changed (a digit for another digit): the checksum fails.
  const std::size_t at = a.find("\"test_cases\"");
  ASSERT_NE(at, std::string::npos);
  const std::size_t digit = a.find_first_of("123456789", at + 40);
  a[digit] = a[digit] == '9' ? '8' : static_cast<char>(a[digit] + 1);
  spit(path, a);
  try {
    load_model(path, Verify::integrity);
    ADD_FAILURE() << "no error";
  } catch (const csg::Error& e) {
    EXPECT_EQ(e.code(), csg::ErrorCode::verify);
    EXPECT_EQ(e.field(), "trailer");
  }
}

TEST(WeightsFile, RejectsNonObjectFeatures) {
  TempDir dir;
  Model m(cfg());
  EXPECT_THROW(save_model((dir / "x").string(), m, nlohmann::ordered_json::array(), {}), csg::Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "x"));
}

}  // namespace
