// Writes the binary seed files of the fuzz corpus: small csg-vectors tables and a tiny csg-model
// weights file (with self-test cases). Usage: csg_fuzz_make_seeds <corpus-folder>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "csg/model/weights_file.hpp"
#include "csg/text/vectors.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <corpus-folder>\n", argv[0]);
    return 2;
  }
  const std::filesystem::path root = argv[1];
  std::filesystem::create_directories(root / "fuzz_vectors");
  std::filesystem::create_directories(root / "fuzz_weights");

  csg::text::VectorTable t(3, 10);
  const std::vector<std::pair<std::string, std::vector<float>>> words = {{"the", {0.1f, -0.2f, 0.3f}},
      {"mug", {1.0f, 0.5f, -0.5f}}, {"table", {-1.0f, 0.25f, 0.0f}}, {"cup", {0.9f, 0.6f, -0.4f}}};
  std::uint32_t rank = 0;
  for (const auto& [w, v] : words) t.add(w, rank++ * 2, v);
  t.save((root / "fuzz_vectors/int8.csgv").string(), csg::text::Quantization::int8);
  t.save((root / "fuzz_vectors/float32.csgv").string(), csg::text::Quantization::float32);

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
  opt.max_degree = 1;
  opt.table_rows = 2;
  const auto test = csg::model::random_graph_input(cfg, opt, 7);
  csg::model::save_model((root / "fuzz_weights/tiny.csgm").string(), model, {{"encoder", "fuzz-seed"}}, {test});
  return 0;
}
