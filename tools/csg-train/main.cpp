// csg-train: trains CSG-TL (paper Eq. 2–4) on link-prediction graphs built from named sources of
// scenes and writes a csg-model weights file; --plot draws the learning curve of a past run.
#include <fstream>
#include <iostream>

#include "common/example_dump.hpp"
#include "common/options.hpp"
#include "common/tool.hpp"
#include "common/train_options.hpp"
#include "csg/io/atomic_file.hpp"
#include "csg/model/weights_file.hpp"
#include "csg/version.hpp"
#include "csg/viz/learning_curve.hpp"

using namespace csg;

int main(int argc, char** argv) {
  CLI::App app{"Trains the CSG-TL link-prediction model and writes a csg-model weights file.", "csg-train"};
  tools::CommonOptions common;
  tools::add_common_options(app, common, /*batch=*/true);
  tools::TrainToolOptions opt;
  tools::add_train_options(app, opt);

  return tools::run_tool(app, argc, argv, common, [&]() -> int {
    tools::check_train_files(opt);  // no output onto an input (a --log is truncated at the start)
    if (!opt.plot.empty()) return tools::plot_training_log(opt), 0;
    tools::check_train_options(opt, common.threads);
    tools::load_training_sources(opt);
    train::TrainingSpec& spec = opt.spec;
    auto kn = tools::load_knowledge(opt.data);
    spec.resolver = kn->resolver.get();
    tools::apply_exclusions(opt, kn->kb);
    if (!opt.dump.empty())
      spec.on_examples = [&](const auto& tr, const auto& va) { tools::dump_examples(opt.dump, tr, va); };
    std::ofstream log = opt.log.empty() ? std::ofstream() : std::ofstream(opt.log);
    std::vector<nlohmann::json> records;
    spec.train.progress = [&](const model::TrainProgress& p) {
      model::print_progress(p);
      records.push_back(p.record->to_json());
      if (log) log << records.back().dump() << "\n" << std::flush;
    };
    const train::TrainingOutcome res = train::run_training(kn->kb, *kn->encoder, spec);
    std::cerr << "csg-train: " << res.train_scenes << " training scenes -> " << res.train_graphs << " graphs; "
              << res.val_scenes << " validation scenes -> " << res.val_graphs << " graphs\n";
    if (spec.examples_only) {
      std::cout << "wrote the examples to " << opt.dump << "\n";
      return 0;
    }
    model::save_model(opt.out, *res.model,
        train::weights_metadata(
            res, spec, opt.data.vectors, kn->encoder->dim(), std::string("csg-train ") + CSG_VERSION_STRING),
        res.self_tests);
    if (!opt.curve.empty()) io::write_file_atomic(opt.curve, viz::learning_curve_svg(records, opt.out));
    std::cout << train::summary_line(res, spec, opt.out) << "\n";
    return 0;
  });
}
