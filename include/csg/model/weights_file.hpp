#pragma once
/// @file model/weights_file.hpp
/// The "csg-model" weights file (docs/model-format.md): architecture, calibration, feature
/// configuration, named float32 tensors and self-test cases re-run on load, with a trailer that
/// checks every byte before it.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "csg/limits.hpp"
#include "csg/model/graph_input.hpp"
#include "csg/model/model.hpp"

namespace csg::model {

/// Format version written by save_model(). load_model() reads this version and version 1 (the
/// paper architecture, whose hash covers the tensors only).
inline constexpr std::uint32_t kWeightsFormatVersion = 2;

/// One self-test of a weights file: an input and the probabilities computed when it was saved.
struct ModelTestCase {
  GraphInput input;
  std::vector<float> expected;
};

/// A loaded weights file.
struct LoadedModel {
  Model model;
  /// The caller's feature configuration: the JSON text of the header's "features" object, as
  /// saved. Kept as text so that a tool's start-up parses it once, into what it needs
  /// (FeatureOptions::parse); with Verify::integrity the loader does not parse it at all.
  std::string features_json;
  std::vector<ModelTestCase> tests;
  std::string sha256;  ///< hex SHA-256 of the file's bytes before the trailer (v1: of the tensors)

  /// features_json parsed, in its saved key order.
  nlohmann::ordered_json features() const { return nlohmann::ordered_json::parse(features_json); }
};

/// How much load_model() checks.
enum class Verify : std::uint8_t {
  none,       ///< structure only
  integrity,  ///< the trailer's 64-bit checksum of the whole file; the self-test cases and the
              ///< features are not parsed (LoadedModel::tests stays empty; the checksum covers
              ///< their bytes): the start-up path of the tools
  checksum,   ///< + the self-test cases, parsed and re-run
  sha256,     ///< + the SHA-256 of the whole file (csg tools' --verify)
};

/// Writes `model` to `path` atomically (temp file + rename). The outputs of `tests` are computed
/// now and stored with them. `features` must be a JSON object (Error(invalid) otherwise).
void save_model(const std::string& path, const Model& model, const nlohmann::ordered_json& features,
    const std::vector<GraphInput>& tests);

/// Reads a weights file. Wrong magic or version -> Error(version); malformed -> Error(parse);
/// a tensor of the wrong shape -> Error(invalid) naming it. With `verify` above none, a checksum
/// or hash mismatch -> Error(verify) on `trailer`, and a self-test output that differs ->
/// Error(verify) with the case, the position and both values (tolerance 1e-4 relative + 1e-6
/// absolute, for other compilers / CPUs).
LoadedModel load_model(const std::string& path, Verify verify = Verify::checksum, const Limits& limits = {});
/// load_model() on the bytes of a weights file already in memory; `name` names it in errors.
LoadedModel parse_model(
    std::string_view bytes, const std::string& name, Verify verify = Verify::checksum, const Limits& limits = {});

/// The 64-bit checksum of the trailer (a fast non-cryptographic hash of `bytes`).
std::uint64_t weights_checksum(std::string_view bytes) noexcept;

/// Options of random_graph_input().
struct RandomGraphOptions {
  int num_nodes = 8;
  int max_degree = 4;         ///< each node links to up to this many others (both directions)
  int table_rows = 6;         ///< U
  bool isolated_node = true;  ///< node 0 gets no scene edge (exercises the empty softmax)
  float scale = 1.0f;         ///< features uniform in ±scale
};

/// A reproducible random input that fits `cfg` (for tests, parity checks and file self-tests).
GraphInput random_graph_input(const ModelConfig& cfg, const RandomGraphOptions& opt, std::uint64_t seed);

/// JSON form of a GraphInput (as stored in test cases and in the parity dumps).
nlohmann::ordered_json graph_input_to_json(const GraphInput& in);
/// Inverse of graph_input_to_json(); errors name `file` and the field under `path`.
GraphInput graph_input_from_json(
    const nlohmann::json& j, const std::string& file, const std::string& path, const Limits& limits = {});

}  // namespace csg::model
