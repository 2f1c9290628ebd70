#include "common/example_dump.hpp"

#include <cstring>
#include <filesystem>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "csg/error.hpp"
#include "csg/io/atomic_file.hpp"

namespace csg::tools {
namespace {

// A .npy (format 1.0) of a C-order array: '<f4' or '<i4'.
template <typename T>
void write_npy(const std::string& path, const std::vector<T>& data, std::vector<std::size_t> shape) {
  static_assert(sizeof(T) == 4);
  const char* descr = std::is_floating_point_v<T> ? "<f4" : "<i4";
  std::string dims;
  for (std::size_t d : shape) dims += std::to_string(d) + ",";
  if (shape.size() > 1) dims.pop_back();
  std::string header = "{'descr': '" + std::string(descr) + "', 'fortran_order': False, 'shape': (" + dims + "), }";
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string out = "\x93NUMPY";
  out += '\x01';
  out += '\x00';
  const auto len = static_cast<std::uint16_t>(header.size());
  out += static_cast<char>(len & 0xff);
  out += static_cast<char>(len >> 8);
  out += header;
  const std::size_t at = out.size();
  out.resize(at + data.size() * 4);
  if (!data.empty()) std::memcpy(out.data() + at, data.data(), data.size() * 4);
  io::write_file_atomic(path, out);
}

}  // namespace

void dump_examples(const std::string& dir, const std::vector<model::TrainingExample>& train,
    const std::vector<model::TrainingExample>& val) {
  std::filesystem::create_directories(dir);
  std::unordered_map<std::string, std::int32_t> node_index;
  std::vector<float> nodes;
  long long F = -1, A = 0, P = 0;
  nlohmann::ordered_json meta;
  for (const auto& [split, set] : {std::pair{"train", &train}, std::pair{"val", &val}}) {
    std::vector<std::int32_t> graph, node;
    std::vector<float> weight, xt, xtb, attr, pair, pairb, label;
    nlohmann::json names = nlohmann::json::array(), categories = nlohmann::json::array();
    for (const model::TrainingExample& ex : *set) {
      const model::GraphInput& in = ex.input;
      // The scored nodes only (the stationary items; labels have one entry each): known movable
      // nodes are context, which a pairwise prototype cannot read.
      const auto n = static_cast<Eigen::Index>(in.num_scored());
      if (F < 0) F = in.node_features.cols(), A = in.node_attributes.cols(), P = in.pair_priors.cols();
      graph.push_back(static_cast<std::int32_t>(label.size()));
      graph.push_back(static_cast<std::int32_t>(n));
      weight.push_back(ex.weight);
      names.push_back(ex.name);
      categories.push_back(ex.category);
      for (Eigen::Index c = 0; c < in.target_features.size(); ++c) xt.push_back(in.target_features(c));
      const Eigen::RowVectorXf& tb = ex.blurred ? ex.blurred->features : in.target_features;
      for (Eigen::Index c = 0; c < tb.size(); ++c) xtb.push_back(tb(c));
      for (Eigen::Index i = 0; i < n; ++i) {
        Eigen::RowVectorXf row = in.node_features.row(i);
        std::string key(reinterpret_cast<const char*>(row.data()), static_cast<std::size_t>(row.size()) * 4);
        auto it = node_index.find(key);
        if (it == node_index.end()) {
          it = node_index.emplace(std::move(key), static_cast<std::int32_t>(node_index.size())).first;
          for (Eigen::Index c = 0; c < row.size(); ++c) nodes.push_back(row(c));
        }
        node.push_back(it->second);
        for (Eigen::Index c = 0; c < in.node_attributes.cols(); ++c) attr.push_back(in.node_attributes(i, c));
        for (Eigen::Index c = 0; c < in.pair_priors.cols(); ++c) pair.push_back(in.pair_priors(i, c));
        const Eigen::MatrixXf& pb = ex.blurred ? ex.blurred->pair_priors : in.pair_priors;
        for (Eigen::Index c = 0; c < pb.cols(); ++c) pairb.push_back(pb(i, c));
        label.push_back(ex.labels[static_cast<std::size_t>(i)]);
      }
    }
    const std::size_t G = weight.size(), R = label.size();
    const std::string pre = dir + "/" + split + "_";
    write_npy(pre + "graph.npy", graph, {G, 2});
    write_npy(pre + "weight.npy", weight, {G});
    write_npy(pre + "xt.npy", xt, {G, static_cast<std::size_t>(std::max(0LL, F))});
    write_npy(pre + "xt_blur.npy", xtb, {G, static_cast<std::size_t>(std::max(0LL, F))});
    write_npy(pre + "node.npy", node, {R});
    write_npy(pre + "attr.npy", attr, {R, static_cast<std::size_t>(A)});
    write_npy(pre + "pair.npy", pair, {R, static_cast<std::size_t>(P)});
    write_npy(pre + "pair_blur.npy", pairb, {R, static_cast<std::size_t>(P)});
    write_npy(pre + "label.npy", label, {R});
    meta[std::string(split) + "_names"] = std::move(names);
    meta[std::string(split) + "_categories"] = std::move(categories);
  }
  write_npy(dir + "/nodes.npy", nodes, {node_index.size(), static_cast<std::size_t>(std::max(0LL, F))});
  meta["node_features"] = F;
  meta["node_attributes"] = A;
  meta["pair_priors"] = P;
  io::write_file_atomic(dir + "/meta.json", meta.dump() + "\n");
}

}  // namespace csg::tools
