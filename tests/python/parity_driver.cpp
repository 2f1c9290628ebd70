// Writes random CSG-TL models (csg-model files) and random inputs with the C++ outputs, for
// tests/python/check_parity.py to recompute in PyTorch.
//   csg_model_parity_driver OUT_DIR
//   csg_model_parity_driver --shipped-like FILE   (a random model of the shipped size, F = 900,
//                                                  D_text = 600, G = 2, with 3 self-test cases)
// OUT_DIR/manifest.json lists the cases; each case has a weights file and a JSON of inputs,
// probabilities, logits (and, with the backward pass, gradients of the BCE loss).
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "csg/model/gradients.hpp"
#include "csg/model/model.hpp"
#include "csg/model/weights_file.hpp"

using namespace csg::model;

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--shipped-like") {
    try {
      ModelConfig c;
      c.node_features = 900;
      c.edge_text_features = 600;
      c.edge_numeric_features = 2;
      Model m(c);
      m.init_random(1);
      std::vector<GraphInput> tests;
      for (int k = 0; k < 3; ++k) {
        RandomGraphOptions o;
        o.num_nodes = 3 + 2 * k;
        tests.push_back(random_graph_input(c, o, static_cast<std::uint64_t>(k)));
      }
      save_model(argv[2], m, {{"driver", "shipped-like"}}, tests);
      std::printf("%s: %zu parameters, %ju bytes\n", argv[2], m.num_parameters(),
          static_cast<std::uintmax_t>(std::filesystem::file_size(argv[2])));
      load_model(argv[2]);  // and verify it
      return 0;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      return 1;
    }
  }
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR [TRAINED.csgm ...]\n", argv[0]);
    return 2;
  }
  try {
    const std::filesystem::path dir = argv[1];
    std::filesystem::create_directories(dir);
    nlohmann::ordered_json manifest = nlohmann::ordered_json::array();
    // The paper's architecture in every (widths, beta, flow) combination, then one model per
    // option beyond the paper, each on small odd widths.
    std::vector<std::pair<std::string, ModelConfig>> configs;
    int id = 0;
    for (int widths = 0; widths < 2; ++widths)
      for (bool beta : {false, true})
        for (TargetFlow flow : {TargetFlow::into_target, TargetFlow::both_ways}) {
          ModelConfig c;
          c.node_features = widths ? 40 : 11;
          c.edge_text_features = widths ? 24 : 6;
          c.edge_numeric_features = (id % 3 == 1) ? 0 : 2;
          if (widths == 0) {  // odd small widths catch head/channel mix-ups
            c.gat_heads = 3, c.gat_channels = 5, c.tc_heads = 2, c.tc_channels = 7, c.mlp_hidden = 9;
          }  // else the shipped defaults: 4 x 32, 4 x 32, 64
          c.beta = beta;
          c.flow = flow;
          configs.push_back({"paper", c});
          ++id;
        }
    auto small = [](TargetFlow flow) {
      ModelConfig c;
      c.node_features = 11, c.edge_text_features = 6, c.edge_numeric_features = 2;
      c.gat_heads = 3, c.gat_channels = 5, c.tc_heads = 2, c.tc_channels = 7, c.mlp_hidden = 9;
      c.flow = flow;
      return c;
    };
    for (const auto& [label, use] :
        std::vector<std::pair<std::string, std::uint8_t>>{{"priors:node_input", kPriorNodeInput},
            {"priors:target_edge", kPriorTargetEdge}, {"priors:head", kPriorHead}, {"priors:logit", kPriorLogit},
            {"priors:all", kPriorNodeInput | kPriorTargetEdge | kPriorHead | kPriorLogit}}) {
      ModelConfig c = small(TargetFlow::both_ways);
      c.pair_priors = 6;
      c.prior_use = use;
      configs.push_back({label, c});
    }
    {
      ModelConfig c = small(TargetFlow::into_target);
      c.node_attributes = 3;
      c.pair_priors = 3;
      c.prior_use = kPriorTargetEdge | kPriorHead | kPriorLogit;
      c.bilinear_rank = 4;
      c.beta = true;
      configs.push_back({"attributes+bilinear+priors, into_target", c});
    }
    for (int layers : {0, 1, 3}) {
      ModelConfig c = small(TargetFlow::both_ways);
      c.gat_layers = layers;
      c.node_attributes = 2;
      c.bilinear_rank = 3;
      configs.push_back({"gat_layers=" + std::to_string(layers), c});
    }
    id = 0;
    for (const auto& [label, c] : configs) {
      Model m(c);
      m.init_random(1000 + static_cast<std::uint64_t>(id));
      if (label != "paper" && id % 2 == 0) m.set_calibration({0.7, -0.3, id % 4 == 0 ? -0.4 : 0.0});
      const std::string name = "case" + std::to_string(id);
      save_model((dir / (name + ".csgmodel")).string(), m, {{"driver", "parity"}}, {});
      nlohmann::ordered_json inputs = nlohmann::ordered_json::array();
      Workspace<float> ws;
      const BasicModel<double> md = m.cast<double>();
      Workspace<double> wsd;
      int k = 0;
      for (int N : {1, 4, 17, 60}) {
        RandomGraphOptions o;
        o.num_nodes = N;
        o.table_rows = N > 10 ? 9 : 3;
        o.isolated_node = (k % 2 == 0);
        GraphInput in = random_graph_input(c, o, 77 * static_cast<std::uint64_t>(id) + static_cast<std::uint64_t>(k));
        // The larger graphs end with 4 known movable nodes: context, not scored (the calibration's
        // ln N and the loss read the scored ones).
        if (N >= 17) in.scored = N - 4;
        const int S = in.num_scored();
        const auto p = m.forward(in, ws);
        const std::vector<float> prob(p.begin(), p.end());
        const auto l = m.last_logits(ws);
        const std::vector<float> logits(l.begin(), l.end());
        nlohmann::ordered_json rec = {{"input", graph_input_to_json(in)}, {"prob", prob}, {"logits", logits}};
        if (N <= 17) {
          // Loss gradients in double precision (the file's float weights, converted exactly)
          std::vector<float> labels(static_cast<std::size_t>(S));
          for (int i = 0; i < S; ++i) labels[static_cast<std::size_t>(i)] = ((i * 7 + k + id) % 3 == 0) ? 1.0f : 0.0f;
          LossOptions lo;
          lo.pos_weight = (id % 2) ? 2.5 : 1.0;
          if (label != "paper") lo.bce_weight = 0.4, lo.listwise_weight = 0.8;
          std::vector<double> grad(md.num_parameters(), 0.0);
          const double loss = loss_and_gradient(md, in, labels, lo, wsd, std::span<double>(grad));
          nlohmann::ordered_json gj;
          for (const auto& t : md.tensors())
            gj[t.name] = std::vector<double>(grad.begin() + static_cast<std::ptrdiff_t>(t.offset),
                grad.begin() + static_cast<std::ptrdiff_t>(t.offset + t.size()));
          rec["labels"] = labels;
          rec["pos_weight"] = lo.pos_weight;
          rec["bce_weight"] = lo.bce_weight;
          rec["listwise_weight"] = lo.listwise_weight;
          rec["loss"] = loss;
          rec["grad"] = std::move(gj);
        }
        inputs.push_back(std::move(rec));
        ++k;
      }
      std::ofstream((dir / (name + ".json")).string()) << nlohmann::ordered_json{{"inputs", inputs}}.dump();
      manifest.push_back({{"name", name + " (" + label + ")"}, {"weights", name + ".csgmodel"},
          {"data", name + ".json"}, {"beta", c.beta}, {"flow", to_string(c.flow)}});
      ++id;
    }
    // Trained models on the real graphs stored in their files (iTHOR validation rooms): forward
    // outputs and double-precision gradients against labels of a fixed pattern.
    for (int a = 2; a < argc; ++a) {
      const LoadedModel lm = load_model(argv[a]);
      const BasicModel<double> md = lm.model.cast<double>();
      Workspace<float> ws;
      Workspace<double> wsd;
      nlohmann::ordered_json inputs = nlohmann::ordered_json::array();
      for (std::size_t k = 0; k < lm.tests.size(); ++k) {
        const GraphInput& in = lm.tests[k].input;
        const auto p = lm.model.forward(in, ws);
        const std::vector<float> prob(p.begin(), p.end());
        std::vector<float> labels(static_cast<std::size_t>(in.num_scored()));
        for (std::size_t i = 0; i < labels.size(); ++i) labels[i] = (i % 4 == k % 4) ? 1.0f : 0.0f;
        std::vector<double> grad(md.num_parameters(), 0.0);
        LossOptions lo;
        lo.pos_weight = 2.0;
        const double loss = loss_and_gradient(md, in, labels, lo, wsd, std::span<double>(grad));
        nlohmann::ordered_json gj;
        for (const auto& t : md.tensors())
          gj[t.name] = std::vector<double>(grad.begin() + static_cast<std::ptrdiff_t>(t.offset),
              grad.begin() + static_cast<std::ptrdiff_t>(t.offset + t.size()));
        inputs.push_back({{"input", graph_input_to_json(in)}, {"prob", prob}, {"labels", labels}, {"pos_weight", 2.0},
            {"loss", loss}, {"grad", std::move(gj)}});
      }
      const std::string name = "trained" + std::to_string(a - 1);
      std::ofstream((dir / (name + ".json")).string()) << nlohmann::ordered_json{{"inputs", inputs}}.dump();
      manifest.push_back({{"name", name + ":" + std::filesystem::path(argv[a]).filename().string()},
          {"weights", std::filesystem::absolute(argv[a]).string()}, {"data", name + ".json"},
          {"beta", lm.model.config().beta}, {"flow", to_string(lm.model.config().flow)}});
    }
    std::ofstream((dir / "manifest.json").string()) << manifest.dump(1);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
