// csg-train: trains CSG-TL (paper Eq. 2–4) on link-prediction graphs built from named sources of
// scenes and writes a csg-model weights file; --plot draws the learning curve of a past run.
#include <algorithm>
#include <fstream>
#include <iostream>

#include "common/options.hpp"
#include "common/scenes.hpp"
#include "common/tool.hpp"
#include "common/train_options.hpp"
#include "csg/error.hpp"
#include "csg/io/atomic_file.hpp"
#include "csg/model/weights_file.hpp"
#include "csg/version.hpp"
#include "csg/viz/learning_curve.hpp"

using namespace csg;

int main(int argc, char** argv) {
  CLI::App app{"Trains the CSG-TL link-prediction model and writes a csg-model weights file.", "csg-train"};
  tools::CommonOptions common;
  tools::add_common_options(app, common, /*batch=*/true);
  std::vector<std::string> train_specs, val_specs, weight_specs, rearrangement;
  std::string out, ithor_rooms, log_path, curve_path, plot_path, rearr_of = "ithor";
  int episodes = 1;
  float rearr_weight = 0.0f;
  train::TrainingSpec spec;
  tools::TrainingFlags flags;
  tools::DataOptions data;
  app.add_option("scenes", train_specs, "training scenes of the source 'main' (same as --train main=PATH)");
  app.add_option("--train", train_specs,
      "NAME=PATH: training scenes of source NAME (iTHOR rooms x21-25 go to validation, x26-30 are dropped)");
  app.add_option("--val", val_specs, "NAME=PATH: validation scenes of source NAME");
  app.add_option("--source-weight", weight_specs, "NAME=W: weight of source NAME's graphs in the loss");
  app.add_option("--rearrangement", rearrangement,
      "rearrangement episode files: placements in their base rooms, a source of their own");
  app.add_option("--rearrangement-weight", rearr_weight, "weight of the rearrangement placements (0 = not used)")
      ->capture_default_str();
  app.add_option("--rearrangement-of", rearr_of, "the source holding their base rooms (its priors leave the room out)")
      ->capture_default_str();
  app.add_option("--ithor-rooms", ithor_rooms, "folder of iTHOR FloorPlan*_physics.json (rearrangement base rooms)");
  app.add_option("--episodes", episodes, "rearrangement episodes used per room (0 = all)")->capture_default_str();
  app.add_option("-o,--output", out, "weights file to write");
  tools::add_data_options(app, data);
  tools::add_training_options(app, spec, flags);
  app.add_option("--log", log_path, "write one JSON line per epoch to this file");
  app.add_option("--curve", curve_path, "write the learning curve (SVG) to this file");
  app.add_option("--plot", plot_path, "draw the learning curve of a past --log (with --curve) and exit");

  return tools::run_tool(app, argc, argv, common, [&]() -> int {
    if (!plot_path.empty()) {
      if (curve_path.empty()) throw Error(ErrorCode::usage, "", "--curve", "--plot needs --curve FILE.svg");
      io::write_file_atomic(
          curve_path, viz::learning_curve_svg(viz::read_training_log(plot_path), plot_path, plot_path));
      return 0;
    }
    if (out.empty()) throw Error(ErrorCode::usage, "", "--output", "required");
    if (train_specs.empty())
      throw Error(ErrorCode::usage, "", "--train", "give training scenes: SCENES or --train NAME=PATH");
    tools::apply_training_options(flags, spec);
    spec.threads = static_cast<int>(common.threads);
    spec.train.threads = spec.threads;
    io::LoadOptions lo;
    lo.ithor_rooms = ithor_rooms;
    for (const auto& s : train_specs) {
      const auto [name, path] = tools::split_named(s, "--train", "main");
      train::add_split_scenes(train::source(spec, name), tools::load_all("csg-train", {path}, lo, "--train"));
    }
    for (const auto& s : val_specs) {
      const auto [name, path] = tools::split_named(s, "--val", "main");
      for (auto& sc : tools::load_all("csg-train", {path}, lo, "--val"))
        train::source(spec, name).val.push_back(std::move(sc));
    }
    if (!rearrangement.empty() && rearr_weight > 0) {
      io::LoadOptions ro = lo;
      ro.format = io::InputFormat::rearrangement;
      if (episodes > 0) ro.episode_last = episodes - 1;
      train::TrainingSource& r = train::source(spec, "rearrangement");
      r.weight = rearr_weight, r.count_priors = false, r.exclude_from = rearr_of;
      train::add_split_scenes(
          r, tools::load_all("csg-train", rearrangement, ro, "--rearrangement"), /*train_only=*/true);
    }
    for (const auto& s : weight_specs) {
      // Not a structured binding: Clang 14 cannot capture one in the lambda below.
      const std::pair<std::string, std::string> named = tools::split_named(s, "--source-weight", "main");
      const std::string& name = named.first;
      const std::string& w = named.second;
      auto it = std::find_if(spec.sources.begin(), spec.sources.end(), [&](const auto& x) { return x.name == name; });
      if (it == spec.sources.end()) throw Error(ErrorCode::usage, "", "--source-weight", "no source '" + name + "'");
      it->weight = static_cast<float>(tools::parse_number(w, "--source-weight"));
    }
    auto kn = tools::load_knowledge(data);
    spec.resolver = kn->resolver.get();
    std::ofstream log = log_path.empty() ? std::ofstream() : std::ofstream(log_path);
    std::vector<nlohmann::json> records;
    spec.train.progress = [&](const model::TrainProgress& p) {
      model::print_progress(p);
      records.push_back(p.record->to_json());
      if (log) log << records.back().dump() << "\n" << std::flush;
    };
    const train::TrainingOutcome res = train::run_training(kn->kb, *kn->encoder, spec);
    std::cerr << "csg-train: " << res.train_scenes << " training scenes -> " << res.train_graphs << " graphs; "
              << res.val_scenes << " validation scenes -> " << res.val_graphs << " graphs\n";
    model::save_model(out, *res.model,
        train::weights_metadata(
            res, spec, data.vectors, kn->encoder->dim(), std::string("csg-train ") + CSG_VERSION_STRING),
        res.self_tests);
    if (!curve_path.empty()) io::write_file_atomic(curve_path, viz::learning_curve_svg(records, out));
    std::cout << train::summary_line(res, spec, out) << "\n";
    return 0;
  });
}
