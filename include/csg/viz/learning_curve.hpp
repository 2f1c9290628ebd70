#pragma once
/// @file viz/learning_curve.hpp
/// The learning-curve picture of a training run: loss (training steps, training set, validation)
/// and ranking metrics (top-1, top-3, AUROC; training dashed, validation solid) per epoch.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace csg::viz {

/// An SVG document from the records of csg-train's --log (model::EpochRecord::to_json()).
/// Throws Error(parse) naming `file` and the record when a record lacks a field it plots.
std::string learning_curve_svg(
    const std::vector<nlohmann::json>& records, const std::string& title, const std::string& file = "training log");

/// The records of a JSON Lines training log. Errors name `path` and the line.
std::vector<nlohmann::json> read_training_log(const std::string& path);

}  // namespace csg::viz
