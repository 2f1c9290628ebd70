#pragma once
/// @file io/category_names.hpp
/// Category names of data sets that are not scenes csg-build can load: the ProcTHOR asset
/// database, ProcTHOR-10K-style house lists (gzip JSON Lines), the ScanNet label map and
/// Spark-DSG label spaces. `csg-knowledge check --names` reports how each one resolves.

#include <cstddef>
#include <string>
#include <vector>

#include "csg/limits.hpp"

namespace csg::io {

/// The category names of `path`, by its kind:
///  - a folder: every *.jsonl / *.jsonl.gz below it (house lists);
///  - *.jsonl, *.jsonl.gz: one ProcTHOR house per line, the objectType of every object, child,
///    door and window; Objaverse types lose their "Obja" prefix ("ObjaChest" -> "Chest");
///  - *.tsv: a ScanNet label map (scannetv2-labels.combined.tsv): the `scannet_top` most frequent
///    raw_category values by the column `count`, ties in file order;
///  - *.yaml, *.yml: a Spark-DSG / Hydra label space: every `name:` of `label_names` but "unknown";
///  - *.json: a ProcTHOR asset database: its keys and every asset's objectType;
///  - anything else: one name per line, '#' starting a comment line.
/// Names come back as written (not normalised), without repeats. Throws Error(io / parse)
/// naming the file and the field.
std::vector<std::string> dataset_names(const std::string& path, std::size_t scannet_top, const Limits& limits = {});

/// "ObjaChest" -> "Chest"; any other name unchanged.
std::string strip_objaverse_prefix(const std::string& type);

}  // namespace csg::io
