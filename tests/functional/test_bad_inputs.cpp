// The bad-input catalogue: every malformed input in tests/data/bad/catalogue.json is run
// through the tool that reads it; the exit code must be the documented one and the message must
// name the file, the field and the problem. Formats no tool reads on its own yet ("lib:<loader>")
// go through the library loader, reported as the tools report a csg::Error. Binary inputs
// (csg-vectors, csg-model) are made here from small valid files, broken as their recipe says.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <functional>
#include <set>

#include "csg/io/json.hpp"
#include "csg/model/weights_file.hpp"
#include "csg/sha256.hpp"
#include "csg/text/knowledge.hpp"
#include "csg/text/vectors.hpp"
#include "csg_test.hpp"

namespace {

using namespace csg::test;
using csg::io::json;

const fs::path kBad = source_dir() / "tests/data/bad";

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& p, const std::string& s) {
  fs::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(s.data(), static_cast<std::streamsize>(s.size()));
}

void put_u32(std::string& s, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s[at + i] = static_cast<char>((v >> (8 * i)) & 0xff);
}

std::uint64_t get_u64(const std::string& s, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= std::uint64_t{static_cast<unsigned char>(s[at + i])} << (8 * i);
  return v;
}

std::string good_vectors() {
  csg::text::VectorTable t(3, 10);
  const float mug[] = {1.0f, 0.5f, -0.5f}, table[] = {-1.0f, 0.25f, 0.0f}, cup[] = {0.9f, 0.6f, -0.4f};
  t.add("mug", 0, mug);
  t.add("table", 2, table);
  t.add("cup", 5, cup);
  return t.serialize(csg::text::Quantization::int8);
}

std::string good_weights(const TempDir& tmp) {
  csg::model::ModelConfig cfg;
  cfg.node_features = 3;
  cfg.edge_text_features = 2;
  cfg.edge_numeric_features = 1;
  cfg.gat_heads = 1;
  cfg.gat_channels = 2;
  cfg.tc_heads = 1;
  cfg.tc_channels = 2;
  cfg.mlp_hidden = 2;
  csg::model::Model model(cfg);
  model.init_random(3);
  csg::model::RandomGraphOptions opt;
  opt.num_nodes = 3;
  opt.table_rows = 2;
  const fs::path p = tmp / "good.csgm";
  csg::model::save_model(
      p.string(), model, {{"encoder", "catalogue"}, {"text_scale", 1}}, {csg::model::random_graph_input(cfg, opt, 7)});
  return read_bytes(p);
}

// The trailer of a version-2 weights file recomputed over the bytes before it (docs/model-format.md).
std::string reseal_weights(std::string body) {
  const std::uint64_t c = csg::model::weights_checksum(body);
  csg::Sha256 sha;
  sha.update(body);
  const auto d = sha.finish();
  body += "csgm-end";
  for (int i = 0; i < 8; ++i) body += static_cast<char>((c >> (8 * i)) & 0xff);
  body.append(reinterpret_cast<const char*>(d.data()), d.size());
  return body;
}

// The weights file with its JSON header replaced and the trailer recomputed, so that the edit
// itself is what the loader meets (layout of docs/model-format.md: 12-byte magic, u32 version,
// u64 header length, header, zero padding to 64 bytes, tensor data, 48-byte trailer).
std::string rewrite_weights_header(const std::string& file, const std::function<void(json&)>& edit) {
  constexpr std::size_t kPrefix = 24, kAlign = 64, kTrailer = 48;
  const std::size_t hlen = get_u64(file, 16);
  const std::size_t data_at = (kPrefix + hlen + kAlign - 1) / kAlign * kAlign;
  json h = json::parse(file.substr(kPrefix, hlen));
  edit(h);
  const std::string header = h.dump();
  std::string out = file.substr(0, 16);
  for (int i = 0; i < 8; ++i) out += static_cast<char>((header.size() >> (8 * i)) & 0xff);
  out += header;
  out.append((kAlign - out.size() % kAlign) % kAlign, '\0');
  return reseal_weights(out + file.substr(data_at, file.size() - kTrailer - data_at));
}

// The weights file with its JSON header text edited by `edit` (no JSON tree: the edit may make
// text no tree could be dumped from) and the trailer recomputed.
std::string rewrite_weights_header_text(const std::string& file, const std::function<void(std::string&)>& edit) {
  constexpr std::size_t kPrefix = 24, kAlign = 64, kTrailer = 48;
  const std::size_t hlen = get_u64(file, 16);
  const std::size_t data_at = (kPrefix + hlen + kAlign - 1) / kAlign * kAlign;
  std::string header = file.substr(kPrefix, hlen);
  edit(header);
  std::string out = file.substr(0, 16);
  for (int i = 0; i < 8; ++i) out += static_cast<char>((header.size() >> (8 * i)) & 0xff);
  out += header;
  out.append((kAlign - out.size() % kAlign) % kAlign, '\0');
  return reseal_weights(out + file.substr(data_at, file.size() - kTrailer - data_at));
}

constexpr std::size_t kDeep = 200'000;  // brackets: far beyond any stack's recursion

std::string deep_brackets() { return std::string(kDeep, '[') + std::string(kDeep, ']'); }

// A csg-scene whose objects are 3000 stationary tables at one point: every pair is an edge.
std::string crowded_scene(int n) {
  std::string s = R"({"header": {"format": "csg-scene", "version": 1}, "rooms": [{"id": "room", "type": "kitchen", )"
                  R"("polygon": [[-2, -2], [2, -2], [2, 2], [-2, 2]]}], "objects": [)";
  for (int i = 0; i < n; ++i) {
    if (i) s += ',';
    s +=
        R"({"id": "t)" + std::to_string(i) +
        R"(", "category": "DiningTable", "role": "stationary", "box": {"center": [0, 0, 0.4], "size": [0.5, 0.5, 0.8]}})";
  }
  s +=
      R"(, {"id": "mug", "category": "Mug", "role": "movable", "box": {"center": [1, 1, 0.05], "size": [0.1, 0.1, 0.1]}}]})";
  return s;
}

// Makes the input of a "generate" recipe (binary, or too large to commit).
std::string generate(const std::string& recipe, const TempDir& tmp) {
  if (recipe == "json:deep") return deep_brackets();
  if (recipe == "json:deep-scene")
    return R"({"header": {"format": "csg-scene", "version": 1}, "objects": )" + deep_brackets() + "}";
  if (recipe.rfind("scene:crowded=", 0) == 0) return crowded_scene(std::stoi(recipe.substr(14)));
  if (recipe == "gzip:bomb") {
    const fs::path p = tmp / "bomb.gz";
    const RunResult r = run("head -c 104857600 /dev/zero | gzip -c > " + quote(p.string()));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return read_bytes(p);
  }
  if (recipe == "gzip:line-bomb") {  // one line of 100 MB from ~100 KB
    const fs::path p = tmp / "line-bomb.gz";
    const RunResult r = run("head -c 104857600 /dev/zero | tr '\\0' x | gzip -c > " + quote(p.string()));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return read_bytes(p);
  }
  if (recipe == "gzip:second-member-corrupt" || recipe == "gzip:trailing-garbage") {
    // A good csg-scene line as one gzip member, then a damaged member or bytes that are none.
    const std::string line = json::parse(read_bytes(kBad / "localize/unknown-target.json")).dump() + "\n";
    const fs::path p = tmp / "member.gz";
    write_bytes(tmp / "member.txt", line);
    const RunResult r = run("gzip -c " + quote((tmp / "member.txt").string()) + " > " + quote(p.string()));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const std::string member = read_bytes(p);
    if (recipe == "gzip:trailing-garbage") return member + "this is no gzip member\n";
    std::string bad = member;
    for (std::size_t k = bad.size() / 3; k < bad.size() / 3 + 4; ++k) bad[k] ^= 0x5a;  // inside the deflate data
    return member + bad;
  }
  if (recipe == "vectors:six-random-words") {
    // The shipped model's width (100) with six made-up words: passes every width check.
    csg::text::VectorTable t(100, 1000);
    std::vector<float> v(100);
    for (int w = 0; w < 6; ++w) {
      for (int k = 0; k < 100; ++k) v[static_cast<std::size_t>(k)] = static_cast<float>((w * 37 + k * 11) % 17) - 8.0f;
      t.add("zqx" + std::to_string(w), static_cast<std::uint32_t>(w), v);
    }
    return t.serialize(csg::text::Quantization::int8);
  }
  if (recipe.rfind("vectors:", 0) == 0) {
    std::string v = good_vectors();
    if (recipe == "vectors:magic")
      v[0] = 'X';
    else if (recipe == "vectors:version=3")
      put_u32(v, 8, 3);
    else if (recipe == "vectors:truncate")
      v.resize(v.size() - 7);
    else if (recipe == "vectors:flip-body")
      v[64 + 6] ^= 0x20;  // first letter of the first word
    else if (recipe == "vectors:flip-code")
      v[v.size() - 9] ^= 0x01;  // a code of the first word (3 words x 3 codes end the file)
    else if (recipe == "vectors:empty")
      v.clear();
    else
      ADD_FAILURE() << "unknown recipe " << recipe;
    return v;
  }
  std::string w = good_weights(tmp);
  if (recipe == "weights:shape") {
    return rewrite_weights_header(w, [](json& h) { h["tensors"][0]["shape"] = json::array({1, 1}); });
  } else if (recipe == "weights:huge-architecture") {
    // 65536 x 65536 floats per GAT weight: must be refused before anything is allocated.
    return rewrite_weights_header(w, [](json& h) {
      h["architecture"]["node_features"] = 65536;
      h["architecture"]["gat"]["channels"] = 65536;
    });
  } else if (recipe == "weights:flip-data") {
    const std::size_t hlen = get_u64(w, 16);
    w[(24 + hlen + 63) / 64 * 64] ^= 0x01;  // lowest mantissa bit of the first weight: still finite
  } else if (recipe == "weights:flip-header") {
    // One bit of a feature option in the header (what the model's inputs are built from).
    const auto at = w.find("\"catalogue\"");
    if (at == std::string::npos)
      ADD_FAILURE() << "no feature option to flip";
    else
      w[at + 1] ^= 0x01;
  } else if (recipe == "weights:flip-text-scale") {
    // One bit of the text scale's first digit: 1 -> 3, a number the loader would take as it is.
    const auto at = w.find("\"text_scale\":");
    if (at == std::string::npos)
      ADD_FAILURE() << "no text_scale in the header";
    else
      w[at + 13] ^= 0x02;
  } else if (recipe == "weights:deep-shape") {
    return rewrite_weights_header_text(w, [](std::string& h) {
      const auto at = h.find("\"shape\":[");
      const auto end = h.find(']', at);
      if (at == std::string::npos || end == std::string::npos)
        ADD_FAILURE() << "no tensor shape in the header";
      else
        h.replace(at + 8, end + 1 - (at + 8), deep_brackets());
    });
  } else if (recipe == "weights:version=9") {
    put_u32(w, 12, 9);
  } else if (recipe == "weights:truncate") {
    w.resize(w.size() - 10);
  } else if (recipe == "weights:magic") {
    w.replace(0, 4, "PK\x03\x04");
  } else {
    ADD_FAILURE() << "unknown recipe " << recipe;
  }
  return w;
}

// A loader without its own tool, reported like run_tool reports a csg::Error.
RunResult run_library(const std::string& loader, const std::string& file) {
  RunResult r;
  try {
    if (loader == "lib:knowledge")
      (void)csg::text::KnowledgeBase::load(file);
    else if (loader == "lib:load_model")
      (void)csg::model::load_model(file, csg::model::Verify::sha256);
    else
      return {2, "", "unknown loader " + loader};
    r.exit_code = 0;
  } catch (const csg::Error& e) {
    r.exit_code = static_cast<int>(e.code());
    r.err = std::string("error: ") + e.what();
  }
  return r;
}

std::string substitute(std::string arg, const std::string& file) {
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"{file}", file}, {"{dir}", kBad.string()}})
    for (auto pos = arg.find(key); pos != std::string::npos; pos = arg.find(key, pos + value.size()))
      arg.replace(pos, key.size(), value);
  return arg;
}

json catalogue() { return csg::io::read_json_file((kBad / "catalogue.json").string()); }

TEST(BadInputs, CatalogueCoversEveryFormat) {
  const json c = catalogue();
  ASSERT_GE(c["entries"].size(), 40u);
  std::set<std::string> kinds, files;
  for (const auto& e : c["entries"]) {
    const std::string f = e["file"];
    kinds.insert(f.substr(0, f.find('/')));
    EXPECT_TRUE(files.insert(f).second) << "listed twice: " << f;
    if (!e.contains("generate")) {
      EXPECT_TRUE(fs::exists(kBad / f)) << f;
    }
    EXPECT_GE(e["message"].size(), 1u) << f;
  }
  for (const char* k : {"scene", "ithor", "procthor", "jsonl", "rearrangement", "scannet", "spark_dsg", "knowledge",
           "vectors", "weights", "wordnet"})
    EXPECT_TRUE(kinds.count(k)) << "no bad input of kind " << k;
}

TEST(BadInputs, EveryEntryIsRefusedWithItsCodeAndAClearMessage) {
  const json c = catalogue();
  TempDir tmp;
  std::size_t passed = 0;
  for (const auto& e : c["entries"]) {
    const std::string rel = e["file"];
    SCOPED_TRACE(rel);
    std::string file = (kBad / rel).string();
    if (e.contains("generate")) {
      file = (tmp / rel).string();
      write_bytes(file, generate(e["generate"], tmp));
    }
    const std::string t = e["tool"];
    RunResult r;
    if (t.rfind("lib:", 0) == 0) {
      r = run_library(t, file);
    } else {
      std::string cmd = quote(tool(t).string());
      for (const auto& a : e["args"]) cmd += " " + quote(substitute(a.get<std::string>(), file));
      r = run(cmd);
    }
    bool ok = r.exit_code == e["exit"].get<int>();
    EXPECT_EQ(r.exit_code, e["exit"].get<int>()) << r.err;
    for (const auto& m : e["message"]) {
      const bool has = r.err.find(m.get<std::string>()) != std::string::npos;
      EXPECT_TRUE(has) << "message lacks \"" << m.get<std::string>() << "\": " << r.err;
      ok = ok && has;
    }
    // A refusal is an error, never a crash (run_tool maps anything else to 70) nor silence.
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
    passed += ok;
  }
  std::cout << "bad-input catalogue: " << passed << " / " << c["entries"].size() << " passed\n";
  EXPECT_EQ(passed, c["entries"].size());
}

}  // namespace
