#include "csg/model/weights_file.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <optional>
#include <random>
#include <set>

#include "csg/error.hpp"
#include "csg/io/atomic_file.hpp"
#include "csg/io/files.hpp"
#include "csg/io/json.hpp"
#include "csg/sha256.hpp"

namespace csg::model {

namespace {

using io::JsonField;
using ojson = nlohmann::ordered_json;

// "csg-model\n\x1a\0": a text-mode transfer or a truncated copy breaks the magic visibly.
constexpr char kMagic[12] = {'c', 's', 'g', '-', 'm', 'o', 'd', 'e', 'l', '\n', '\x1a', '\0'};
constexpr std::size_t kPrefix = 12 + 4 + 8;  // magic, u32 version, u64 header length
constexpr std::size_t kAlign = 64;
constexpr double kRelTol = 1e-4, kAbsTol = 1e-6;

template <typename T>
void put_le(std::string& out, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i)
    out += static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xff);
}
template <typename T>
T get_le(std::string_view s, std::size_t at) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) v |= std::uint64_t{static_cast<unsigned char>(s[at + i])} << (8 * i);
  return static_cast<T>(v);
}

std::string tensor_bytes(std::span<const float> p) {
  std::string out(p.size() * 4, '\0');
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto u = std::bit_cast<std::uint32_t>(p[i]);
    for (std::size_t b = 0; b < 4; ++b) out[4 * i + b] = static_cast<char>((u >> (8 * b)) & 0xff);
  }
  return out;
}

ojson architecture_json(const ModelConfig& c) {
  ojson a;
  a["model"] = "CSG-TL";
  a["node_features"] = c.node_features;
  a["node_attributes"] = c.node_attributes;
  a["pair_priors"] = c.pair_priors;
  if (c.knowledge_features > 0) a["knowledge_features"] = c.knowledge_features;
  a["prior_use"] = prior_use_to_string(c.prior_use);
  a["edge_text_features"] = c.edge_text_features;
  a["edge_numeric_features"] = c.edge_numeric_features;
  a["gat"] = {{"layers", c.gat_layers}, {"heads", c.gat_heads}, {"channels", c.gat_channels}, {"concat", true},
      {"negative_slope", 0.2}, {"self_loops", true}, {"activation", "elu"}};
  a["transformer"] = {{"heads", c.tc_heads}, {"channels", c.tc_channels}, {"concat", true}, {"root_weight", true},
      {"beta", c.beta}, {"activation", "none"}};
  a["head"] = {{"input", "[v_hat_t, v_hat_i, priors], v_hat = [v*, x, attributes]"}, {"hidden", c.mlp_hidden},
      {"activation", "relu"}, {"bilinear_rank", c.bilinear_rank}, {"output", "sigmoid"}};
  a["target_flow"] = to_string(c.flow);
  return a;
}

/// Version 1 files have the paper architecture only: the new fields are absent (their defaults).
ModelConfig architecture_from_json(const JsonField& a, std::uint32_t version) {
  ModelConfig c;
  auto int_of = [](const JsonField& f) {
    const long long v = f.integer();
    if (v < 0 || v > 65536) f.fail(ErrorCode::invalid, "must be in 0..65536");
    return static_cast<int>(v);
  };
  auto expect = [](const JsonField& f, const std::string& want) {
    const std::string got = f.raw().is_string() ? f.string() : f.raw().dump();
    if (got != want) f.fail(ErrorCode::unsupported, "this build supports only " + want + ", the file has " + got);
  };
  if (a["model"].string() != "CSG-TL") a["model"].fail(ErrorCode::unsupported, "expected \"CSG-TL\"");
  c.node_features = int_of(a["node_features"]);
  c.edge_text_features = int_of(a["edge_text_features"]);
  c.edge_numeric_features = int_of(a["edge_numeric_features"]);
  const auto g = a["gat"];
  if (version == 1) expect(g["layers"], "2");
  c.gat_layers = int_of(g["layers"]);
  c.gat_heads = int_of(g["heads"]);
  c.gat_channels = int_of(g["channels"]);
  expect(g["concat"], "true");
  expect(g["negative_slope"], "0.2");
  expect(g["self_loops"], "true");
  expect(g["activation"], "elu");
  const auto t = a["transformer"];
  c.tc_heads = int_of(t["heads"]);
  c.tc_channels = int_of(t["channels"]);
  expect(t["concat"], "true");
  expect(t["root_weight"], "true");
  c.beta = t["beta"].boolean();
  expect(t["activation"], "none");
  const auto h = a["head"];
  c.mlp_hidden = int_of(h["hidden"]);
  expect(h["activation"], "relu");
  expect(h["output"], "sigmoid");
  if (version >= 2) {
    c.node_attributes = int_of(a["node_attributes"]);
    c.pair_priors = int_of(a["pair_priors"]);
    if (auto k = a.find("knowledge_features")) c.knowledge_features = int_of(*k);
    const std::string use = a["prior_use"].string();
    if (!parse_prior_use(use, c.prior_use))
      a["prior_use"].fail(ErrorCode::invalid, "unknown prior use \"" + use + "\"");
    c.bilinear_rank = int_of(h["bilinear_rank"]);
  }
  const std::string flow = a["target_flow"].string();
  if (!parse_target_flow(flow, c.flow))
    a["target_flow"].fail(ErrorCode::invalid, "expected \"into_target\" or \"both_ways\", got \"" + flow + "\"");
  c.validate(a.file());
  return c;
}

ojson matrix_json(const Eigen::MatrixXf& m) {
  ojson rows = ojson::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    ojson row = ojson::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(std::move(row));
  }
  return rows;
}

Eigen::MatrixXf matrix_from(const JsonField& f, Eigen::Index cols_if_empty, const Limits& limits) {
  const std::size_t rows = f.array_size(limits.max_edges);
  if (rows == 0) return Eigen::MatrixXf(0, cols_if_empty);
  const std::size_t cols = f.at(0).array_size(65536);
  Eigen::MatrixXf m(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  for (std::size_t r = 0; r < rows; ++r) {
    const auto row = f.at(r);
    if (row.array_size(65536) != cols) row.fail(ErrorCode::parse, "expected " + std::to_string(cols) + " numbers");
    for (std::size_t c = 0; c < cols; ++c)
      m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = static_cast<float>(row.at(c).number());
  }
  return m;
}

std::vector<std::int32_t> ints_from(const JsonField& f, const Limits& limits) {
  const std::size_t n = f.array_size(limits.max_edges);
  std::vector<std::int32_t> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    const long long x = f.at(i).integer();
    if (x < 0 || x > 0x7fffffff) f.at(i).fail(ErrorCode::invalid, "index out of range");
    v[i] = static_cast<std::int32_t>(x);
  }
  return v;
}

}  // namespace

ojson graph_input_to_json(const GraphInput& in) {
  ojson j;
  j["node_features"] = matrix_json(in.node_features);
  ojson t = ojson::array();
  for (Eigen::Index i = 0; i < in.target_features.size(); ++i) t.push_back(in.target_features(i));
  j["target_features"] = std::move(t);
  if (in.node_attributes.size() > 0) j["node_attributes"] = matrix_json(in.node_attributes);
  if (in.pair_priors.size() > 0) j["pair_priors"] = matrix_json(in.pair_priors);
  j["edge_src"] = in.edge_src;
  j["edge_dst"] = in.edge_dst;
  j["edge_table"] = matrix_json(in.edge_table);
  j["edge_feature"] = in.edge_feature;
  j["target_edge_feature"] = in.target_edge_feature;
  j["edge_numeric"] = matrix_json(in.edge_numeric);
  if (in.scored >= 0) j["scored"] = in.scored;
  return j;
}

GraphInput graph_input_from_json(
    const nlohmann::json& j, const std::string& file, const std::string& path, const Limits& limits) {
  const JsonField f(j, file, path, &limits);
  GraphInput in;
  const auto tf = f["target_features"];
  const std::size_t F = tf.array_size(65536);
  in.target_features.resize(static_cast<Eigen::Index>(F));
  for (std::size_t i = 0; i < F; ++i)
    in.target_features(static_cast<Eigen::Index>(i)) = static_cast<float>(tf.at(i).number());
  in.node_features = matrix_from(f["node_features"], static_cast<Eigen::Index>(F), limits);
  if (const auto a = f.find("node_attributes")) in.node_attributes = matrix_from(*a, 0, limits);
  if (const auto p = f.find("pair_priors")) in.pair_priors = matrix_from(*p, 0, limits);
  in.edge_src = ints_from(f["edge_src"], limits);
  in.edge_dst = ints_from(f["edge_dst"], limits);
  in.edge_table = matrix_from(f["edge_table"], 0, limits);
  in.edge_feature = ints_from(f["edge_feature"], limits);
  in.target_edge_feature = ints_from(f["target_edge_feature"], limits);
  in.edge_numeric = matrix_from(f["edge_numeric"], 0, limits);
  if (const auto s = f.find("scored")) {
    const double v = s->number();
    if (!(v >= 0 && v == std::floor(v) && v <= static_cast<double>(in.node_features.rows())))
      throw Error(ErrorCode::invalid, file, path + ".scored", "must be a whole number in 0..the number of nodes");
    in.scored = static_cast<int>(v);
  }
  return in;
}

GraphInput random_graph_input(const ModelConfig& cfg, const RandomGraphOptions& opt, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto uni = [&] {
    return static_cast<float>(
        (static_cast<double>(rng() >> 11) * 0x1.0p-53 * 2.0 - 1.0) * static_cast<double>(opt.scale));
  };
  auto below = [&](int n) { return static_cast<int>(rng() % static_cast<std::uint64_t>(std::max(n, 1))); };
  const int N = std::max(opt.num_nodes, 0), F = cfg.node_features, U = std::max(opt.table_rows, 1);
  GraphInput in;
  in.node_features.resize(N, F);
  for (int i = 0; i < N; ++i)
    for (int c = 0; c < F; ++c) in.node_features(i, c) = uni();
  in.target_features.resize(F);
  for (int c = 0; c < F; ++c) in.target_features(c) = uni();
  in.edge_table.resize(U, cfg.edge_text_features);
  for (int r = 0; r < U; ++r)
    for (int c = 0; c < cfg.edge_text_features; ++c) in.edge_table(r, c) = uni();
  const int first = opt.isolated_node ? 1 : 0;
  std::set<std::pair<int, int>> seen;
  for (int i = first; i < N; ++i) {
    const int d = 1 + below(std::max(opt.max_degree, 1));
    for (int t = 0; t < d && N - first > 1; ++t) {
      const int j = first + below(N - first);
      if (j == i || seen.count({std::min(i, j), std::max(i, j)})) continue;
      seen.insert({std::min(i, j), std::max(i, j)});
      const int f1 = below(U), f2 = below(U);
      in.edge_src.push_back(i), in.edge_dst.push_back(j), in.edge_feature.push_back(f1);
      in.edge_src.push_back(j), in.edge_dst.push_back(i), in.edge_feature.push_back(f2);
    }
  }
  for (int i = 0; i < N; ++i) in.target_edge_feature.push_back(below(U));
  const int E = static_cast<int>(in.edge_src.size()), G = cfg.edge_numeric_features;
  in.edge_numeric.resize(G > 0 ? E : 0, G);
  for (int k = 0; k < in.edge_numeric.rows(); ++k)
    for (int c = 0; c < G; ++c) in.edge_numeric(k, c) = uni();
  // Drawn last, so that a configuration without them gets the same graph as before.
  if (cfg.node_attributes > 0) {
    in.node_attributes.resize(N, cfg.node_attributes);
    for (int i = 0; i < N; ++i)
      for (int c = 0; c < cfg.node_attributes; ++c) in.node_attributes(i, c) = uni();
  }
  if (cfg.pair_priors > 0) {
    in.pair_priors.resize(N, cfg.pair_priors);
    for (int i = 0; i < N; ++i)
      for (int c = 0; c < cfg.pair_priors; ++c) in.pair_priors(i, c) = uni();
  }
  return in;
}

std::uint64_t weights_checksum(std::string_view bytes) noexcept {
  // 64-bit multiply-xorshift over little-endian 8-byte words: a few GB/s, enough to catch any
  // corruption on load; SHA-256 (Verify::sha256) is the cryptographic check.
  std::uint64_t h = 0x9E3779B97F4A7C15ull ^ static_cast<std::uint64_t>(bytes.size());
  std::size_t i = 0;
  auto mixin = [&h](std::uint64_t w) {
    h ^= w * 0xBF58476D1CE4E5B9ull;
    h = (h << 27 | h >> 37) * 0x94D049BB133111EBull;
  };
  for (; i + 8 <= bytes.size(); i += 8) mixin(get_le<std::uint64_t>(bytes, i));
  std::uint64_t tail = 0;
  for (std::size_t k = 0; i + k < bytes.size(); ++k)
    tail |= std::uint64_t{static_cast<unsigned char>(bytes[i + k])} << (8 * k);
  mixin(tail);
  h ^= h >> 31;
  return h;
}

namespace {

// The trailer: a tag, the checksum and the SHA-256 of every byte before the trailer.
constexpr char kTrailerTag[8] = {'c', 's', 'g', 'm', '-', 'e', 'n', 'd'};
constexpr std::size_t kTrailer = 8 + 8 + 32;

}  // namespace

void save_model(
    const std::string& path, const Model& model, const ojson& features, const std::vector<GraphInput>& tests) {
  if (!features.is_object())
    throw Error(ErrorCode::invalid, path, "features", "the feature configuration must be a JSON object");
  const std::string data = tensor_bytes(model.parameters());
  ojson h;
  h["format"] = "csg-model";
  h["version"] = kWeightsFormatVersion;
  h["architecture"] = architecture_json(model.config());
  h["calibration"] = {{"scale", model.calibration().scale}, {"bias", model.calibration().bias},
      {"log_items", model.calibration().log_items}};
  h["features"] = features;
  ojson tensors = ojson::array();
  for (const auto& t : model.tensors())
    tensors.push_back({{"name", t.name}, {"dtype", "float32"}, {"shape", {t.rows, t.cols}}, {"offset", t.offset * 4}});
  h["tensors"] = std::move(tensors);
  h["data_bytes"] = data.size();
  h["tolerance"] = {{"relative", kRelTol}, {"absolute", kAbsTol}};
  ojson cases = ojson::array();
  Workspace<float> ws;
  for (const auto& in : tests) {
    const auto p = model.forward(in, ws);
    cases.push_back({{"input", graph_input_to_json(in)}, {"output", std::vector<float>(p.begin(), p.end())}});
  }
  h["test_cases"] = std::move(cases);
  const std::string header = h.dump();
  std::string out(kMagic, sizeof kMagic);
  put_le<std::uint32_t>(out, kWeightsFormatVersion);
  put_le<std::uint64_t>(out, header.size());
  out += header;
  out.append((kAlign - out.size() % kAlign) % kAlign, '\0');
  out += data;
  const std::uint64_t check = weights_checksum(out);
  Sha256 sha;
  sha.update(out);
  const auto digest = sha.finish();
  out.append(kTrailerTag, sizeof kTrailerTag);
  put_le<std::uint64_t>(out, check);
  out.append(reinterpret_cast<const char*>(digest.data()), digest.size());
  io::write_file_atomic(path, out);
}

namespace {

// The bytes that matter to a structural scan of JSON; everything else (digits, letters, white
// space) is skipped a run at a time.
constexpr std::array<bool, 256> kStructural = [] {
  std::array<bool, 256> t{};
  for (unsigned char c : {'"', '[', ']', '{', '}', ','}) t[c] = true;
  return t;
}();

/// The byte range [first, second) of the value of key `key` of the top-level object `json`, or
/// nullopt (not an object, no such key, or malformed: the JSON parser then reports it). Strings
/// are skipped with their escapes, so a key or bracket inside a string does not count. The
/// self-test cases (2.3 MB of numbers in the shipped model) are scanned to their end at start-up:
/// hence the skipping by table and memchr rather than a test per byte.
std::optional<std::pair<std::size_t, std::size_t>> top_level_value(
    std::string_view json, std::string_view key) noexcept {
  int depth = 0;
  const std::size_t n = json.size();
  const char* const p = json.data();
  auto skip_string = [&](std::size_t at) {  // at: the opening quote; returns one past the closing one
    for (std::size_t k = at + 1; k < n;) {
      const void* q = std::memchr(p + k, '"', n - k);
      if (!q) return n;
      std::size_t e = static_cast<std::size_t>(static_cast<const char*>(q) - p);
      // Escaped when an odd number of backslashes precede it.
      std::size_t b = e;
      while (b > at + 1 && p[b - 1] == '\\') --b;
      if ((e - b) % 2 == 0) return e + 1;
      k = e + 1;
    }
    return n;
  };
  auto next_structural = [&](std::size_t at) {
    while (at < n && !kStructural[static_cast<unsigned char>(p[at])]) ++at;
    return at;
  };
  auto skip_ws = [&](std::size_t at) {
    while (at < n && (json[at] == ' ' || json[at] == '\n' || json[at] == '\r' || json[at] == '\t')) ++at;
    return at;
  };
  for (std::size_t i = next_structural(0); i < n; i = next_structural(i)) {
    const char c = json[i];
    if (c == '"') {
      const std::size_t end = skip_string(i);
      if (depth == 1 && end - i == key.size() + 2 && json.substr(i + 1, key.size()) == key) {
        std::size_t v = skip_ws(end);
        if (v >= n || json[v] != ':') return std::nullopt;
        v = skip_ws(v + 1);
        // The value ends where depth returns to 1 at a ',' or '}'.
        int d = 0;
        std::size_t k = next_structural(v);
        while (k < n) {
          const char ck = json[k];
          if (ck == '"') {
            k = next_structural(skip_string(k));
            continue;
          }
          if (ck == '[' || ck == '{')
            ++d;
          else if (ck == ']' || ck == '}') {
            if (d == 0) break;
            --d;
          } else if (ck == ',' && d == 0)
            break;
          k = next_structural(k + 1);
        }
        if (k >= n || d != 0) return std::nullopt;
        std::size_t e = k;
        while (e > v && (json[e - 1] == ' ' || json[e - 1] == '\n' || json[e - 1] == '\r' || json[e - 1] == '\t')) --e;
        return std::make_pair(v, e);
      }
      i = end;
      continue;
    }
    if (c == '{' || c == '[')
      ++depth;
    else if (c == '}' || c == ']')
      --depth;
    ++i;
  }
  return std::nullopt;
}

}  // namespace

LoadedModel load_model(const std::string& path, Verify verify, const Limits& limits) {
  // Mapped, not read: parse_model() copies out what it keeps (tensors, features text).
  return parse_model(io::FileView(path, limits).bytes(), path, verify, limits);
}

LoadedModel parse_model(std::string_view bytes, const std::string& path, Verify verify, const Limits& limits) {
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw Error(ErrorCode::version, path, "magic", "not a csg-model weights file");
  if (bytes.size() < kPrefix) throw Error(ErrorCode::parse, path, "header", "file truncated");
  const auto version = get_le<std::uint32_t>(bytes, 12);
  if (version != kWeightsFormatVersion && version != 1)
    throw Error(ErrorCode::version, path, "version",
        "format version " + std::to_string(version) + "; this build reads versions 1 and " +
            std::to_string(kWeightsFormatVersion));
  // Version 2: every byte before the trailer is covered by it, the header included.
  std::string_view body = bytes;
  std::uint64_t stored_check = 0;
  std::string stored_sha;
  if (version >= 2) {
    if (bytes.size() < kPrefix + kTrailer) throw Error(ErrorCode::parse, path, "trailer", "file truncated");
    body = bytes.substr(0, bytes.size() - kTrailer);
    const std::string_view tr = bytes.substr(body.size());
    if (std::memcmp(tr.data(), kTrailerTag, sizeof kTrailerTag) != 0)
      throw Error(ErrorCode::parse, path, "trailer", "missing or damaged (file truncated?)");
    stored_check = get_le<std::uint64_t>(tr, 8);
    std::array<std::uint8_t, 32> d{};
    std::memcpy(d.data(), tr.data() + 16, 32);
    stored_sha = to_hex(d);
    if (verify != Verify::none && weights_checksum(body) != stored_check)
      throw Error(ErrorCode::verify, path, "trailer", "checksum mismatch: the file is damaged");
    if (verify == Verify::sha256) {
      const std::string digest = sha256_hex(body);
      if (digest != stored_sha)
        throw Error(ErrorCode::verify, path, "trailer", "SHA-256 " + digest + " differs from the stored " + stored_sha);
    }
  }
  const auto hlen = get_le<std::uint64_t>(body, 16);
  if (hlen > body.size() - kPrefix) throw Error(ErrorCode::parse, path, "header", "file truncated");
  std::string_view header = body.substr(kPrefix, hlen);
  // The features (pair-count tables) and the self-test inputs (whole validation graphs as JSON
  // numbers) are nearly all of the header. The features are kept as text for the one caller that
  // parses them (FeatureOptions::parse); the self-tests are parsed only when they are run. The
  // structure is parsed without both; when the scan fails the whole header is parsed and the
  // parser names the problem.
  const auto features_at = top_level_value(header, "features");
  const auto tests_at = verify == Verify::integrity ? top_level_value(header, "test_cases") : std::nullopt;
  std::string trimmed;
  std::string features_text;
  if (features_at) {
    features_text.assign(header.substr(features_at->first, features_at->second - features_at->first));
    std::vector<std::pair<std::pair<std::size_t, std::size_t>, std::string_view>> cuts{{*features_at, "{}"}};
    if (tests_at) cuts.push_back({*tests_at, "[]"});
    std::sort(cuts.begin(), cuts.end());
    std::size_t from = 0;
    for (const auto& [range, stub] : cuts) {
      trimmed.append(header.substr(from, range.first - from)).append(stub);
      from = range.second;
    }
    trimmed.append(header.substr(from));
    header = trimmed;
  }
  const nlohmann::json hj = io::parse_json(header, path, limits);
  const JsonField h(hj, path, "", &limits);
  if (h["format"].string() != "csg-model") h["format"].fail(ErrorCode::version, "expected \"csg-model\"");
  if (h["version"].integer() != version) h["version"].fail(ErrorCode::version, "header version differs");
  const ModelConfig cfg = architecture_from_json(h["architecture"], version);
  // The architecture alone fixes the tensor bytes (up to 65536^2 floats per tensor): check them
  // against what the file holds before the model allocates them.
  std::size_t expected_params = 0;
  for (const TensorInfo& t : tensor_layout(cfg)) expected_params += t.size();
  if (expected_params > (body.size() - kPrefix - hlen) / 4)
    throw Error(ErrorCode::parse, path, "data",
        "tensor data has at most " + std::to_string(body.size() - kPrefix - hlen) + " bytes, expected " +
            std::to_string(expected_params * 4) + " for this architecture");
  LoadedModel lm{Model(cfg), {}, {}, stored_sha};
  if (const auto cal = h.find("calibration")) {
    Calibration c;
    c.scale = (*cal)["scale"].number();
    c.bias = (*cal)["bias"].number();
    if (const auto li = cal->find("log_items")) c.log_items = li->number();
    if (!(c.scale > 0)) (*cal)["scale"].fail(ErrorCode::invalid, "must be > 0");
    lm.model.set_calibration(c);
  }
  const auto feats = h["features"];
  if (!feats.is_object() || (features_at && features_text.front() != '{')) feats.expected("an object");
  if (!features_at) features_text = feats.raw().dump();
  if (verify != Verify::integrity) (void)io::parse_json(features_text, path + " (features)", limits);
  lm.features_json = std::move(features_text);
  // Tensors: the same names, shapes and offsets as this build's layout.
  const auto& layout = lm.model.tensors();
  const auto tj = h["tensors"];
  if (tj.array_size(1024) != layout.size())
    tj.fail(ErrorCode::invalid,
        "has " + std::to_string(tj.array_size()) + " tensors, the architecture needs " + std::to_string(layout.size()));
  for (std::size_t i = 0; i < layout.size(); ++i) {
    const auto t = tj.at(i);
    const std::string name = t["name"].string();
    if (name != layout[i].name)
      t["name"].fail(ErrorCode::invalid, "tensor \"" + name + "\" where \"" + layout[i].name + "\" was expected");
    if (t["dtype"].string() != "float32") t["dtype"].fail(ErrorCode::unsupported, "only float32 tensors are supported");
    const auto shape = t["shape"];
    const std::size_t dims = shape.array_size(8);
    const long long r = dims == 2 ? shape.at(0).integer() : -1, c = dims == 2 ? shape.at(1).integer() : -1;
    if (r != layout[i].rows || c != layout[i].cols)
      shape.fail(ErrorCode::invalid, "tensor \"" + name + "\" has shape " + shape.raw().dump() +
                                         ", the architecture needs [" + std::to_string(layout[i].rows) + "," +
                                         std::to_string(layout[i].cols) + "]");
    if (t["offset"].integer() != static_cast<long long>(layout[i].offset * 4))
      t["offset"].fail(ErrorCode::invalid, "tensor \"" + name + "\" is not where the layout puts it");
  }
  const std::size_t data_at = (kPrefix + hlen + kAlign - 1) / kAlign * kAlign;
  const std::size_t need = lm.model.num_parameters() * 4;
  if (static_cast<std::size_t>(h["data_bytes"].integer()) != need)
    h["data_bytes"].fail(ErrorCode::invalid, "does not match the tensors (" + std::to_string(need) + " bytes)");
  if (body.size() < data_at || body.size() - data_at != need)
    throw Error(ErrorCode::parse, path, "data",
        "tensor data has " + std::to_string(body.size() > data_at ? body.size() - data_at : 0) + " bytes, expected " +
            std::to_string(need));
  const std::string_view data = body.substr(data_at);
  auto params = lm.model.parameters();
  for (std::size_t i = 0; i < params.size(); ++i) params[i] = std::bit_cast<float>(get_le<std::uint32_t>(data, 4 * i));
  if (version == 1) {
    lm.sha256 = h["sha256"].string();
    if (verify != Verify::none && sha256_hex(data) != lm.sha256)
      throw Error(ErrorCode::verify, path, "sha256",
          "tensor data hash " + sha256_hex(data) + " differs from the header's " + lm.sha256);
  }
  for (std::size_t i = 0; i < params.size(); ++i)
    if (!std::isfinite(params[i])) {
      std::size_t t = 0;
      while (t + 1 < layout.size() && layout[t + 1].offset <= i) ++t;
      throw Error(ErrorCode::invalid, path, "tensors[" + std::to_string(t) + "]",
          "tensor \"" + layout[t].name + "\" contains NaN or infinity");
    }
  const auto cases = h["test_cases"];
  const std::size_t nc = cases.array_size(1000);
  for (std::size_t i = 0; i < nc; ++i) {
    const std::string at = "test_cases[" + std::to_string(i) + "]";
    ModelTestCase tc;
    tc.input = graph_input_from_json(cases.at(i)["input"].raw(), path, at + ".input", limits);
    const auto out = cases.at(i)["output"];
    const std::size_t n = out.array_size(limits.max_objects);
    for (std::size_t k = 0; k < n; ++k) tc.expected.push_back(static_cast<float>(out.at(k).number()));
    lm.tests.push_back(std::move(tc));
  }
  if (verify == Verify::checksum || verify == Verify::sha256) {
    Workspace<float> ws;
    for (std::size_t i = 0; i < lm.tests.size(); ++i) {
      const std::string at = "test_cases[" + std::to_string(i) + "]";
      std::span<const float> p;
      try {
        p = lm.model.forward(lm.tests[i].input, ws);
      } catch (const Error& e) {
        throw Error(ErrorCode::verify, path, at + ".input." + e.field(), e.problem());
      }
      if (p.size() != lm.tests[i].expected.size())
        throw Error(ErrorCode::verify, path, at + ".output",
            "has " + std::to_string(lm.tests[i].expected.size()) + " values, the input has " +
                std::to_string(p.size()) + " nodes");
      for (std::size_t k = 0; k < p.size(); ++k) {
        const double want = static_cast<double>(lm.tests[i].expected[k]), got = static_cast<double>(p[k]);
        if (!(std::abs(got - want) <= kAbsTol + kRelTol * std::abs(want)))
          throw Error(ErrorCode::verify, path, at + ".output[" + std::to_string(k) + "]",
              "this build computes " + std::to_string(got) + ", the file says " + std::to_string(want));
      }
    }
  }
  return lm;
}

}  // namespace csg::model
