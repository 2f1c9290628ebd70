#pragma once
// csg-train --dump: the training and validation examples' pairwise features as NumPy files, for
// prototyping model changes in PyTorch on exactly the features libcsg builds (docs/method.md §4.7).

#include <string>
#include <vector>

#include "csg/model/trainer.hpp"

namespace csg::tools {

/// Writes into `dir` (created): nodes.npy (the distinct node feature rows, U x F) and per split
/// ("train", "val"): <split>_graph.npy (G x 2 int32: first pair row, N), <split>_weight.npy (G),
/// <split>_xt.npy (G x F target rows), <split>_xt_blur.npy (the blurred target rows, or a copy),
/// <split>_node.npy (R int32: row of nodes.npy per pair), <split>_attr.npy (R x A),
/// <split>_pair.npy and <split>_pair_blur.npy (R x P), <split>_label.npy (R); and meta.json (the
/// graphs' names and the widths). Files are written atomically.
void dump_examples(const std::string& dir, const std::vector<model::TrainingExample>& train,
    const std::vector<model::TrainingExample>& val);

}  // namespace csg::tools
