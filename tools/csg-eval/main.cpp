// csg-eval links: the link-prediction evaluation of paper Table I (docs/method.md §7, docs/eval.md).
#include <iostream>

#include "common/eval_options.hpp"
#include "common/tool.hpp"
#include "csg/eval/links.hpp"
#include "csg/io/atomic_file.hpp"

using namespace csg;

int main(int argc, char** argv) {
  CLI::App app{
      "Evaluates link prediction (paper Table I): statistical baselines and CSG-TL against Eq. 1.", "csg-eval"};
  tools::CommonOptions common;
  tools::add_common_options(app, common, /*batch=*/true);
  tools::EvalToolOptions opt;
  tools::add_eval_options(app, opt);

  return tools::run_tool(app, argc, argv, common, [&]() -> int {
    tools::check_eval_options(opt);
    tools::check_eval_files(opt);  // no output onto an input
    // Test datasets first, so that a bad --test fails before any training work.
    const std::vector<eval::LinkDataset> datasets = tools::load_test_datasets(opt);
    std::shared_ptr<const text::KnowledgeBundle> kb;
    const auto scorers = tools::load_link_scorers(opt, datasets, kb);
    std::vector<const ItemScorer*> raw;
    for (const auto& s : scorers) raw.push_back(s.get());
    const eval::LinkEvaluation ev =
        eval::evaluate_links(datasets, raw, tools::link_eval_options(opt, common.threads, kb));
    if (!opt.json_out.empty()) io::write_file_atomic(opt.json_out, ev.to_json().dump(1) + "\n");
    std::cout << ev.to_markdown();
    for (const auto& s : scorers) std::cerr << "csg-eval: " << s->report() << "\n";
    return 0;
  });
}
