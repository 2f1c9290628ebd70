// csg-eval: the link-prediction evaluation of paper Table I (links; docs/method.md §7), the
// placement evaluation against acceptable items (placements) and Housekeep's ORR protocol (orr);
// docs/eval.md.
#include <iostream>

#include "common/eval_options.hpp"
#include "common/tool.hpp"
#include "csg/eval/links.hpp"
#include "csg/eval/orr.hpp"
#include "csg/eval/placements.hpp"
#include "csg/io/atomic_file.hpp"

using namespace csg;

int main(int argc, char** argv) {
  CLI::App app{
      "Evaluates link prediction (paper Table I), placements against acceptable items and Housekeep's "
      "object-room-receptacle protocol: statistical baselines and CSG-TL.",
      "csg-eval"};
  tools::CommonOptions common;
  tools::add_common_options(app, common, /*batch=*/true);
  tools::EvalToolOptions opt;
  tools::add_eval_options(app, opt);

  return tools::run_tool(app, argc, argv, common, [&]() -> int {
    tools::check_eval_options(opt);
    tools::check_eval_files(opt);  // no output onto an input
    std::shared_ptr<const text::KnowledgeBundle> kb;
    auto raw_of = [](const std::vector<std::unique_ptr<eval::TimedScorer>>& scorers) {
      std::vector<const ItemScorer*> raw;
      for (const auto& s : scorers) raw.push_back(s.get());
      return raw;
    };
    auto report = [](const std::vector<std::unique_ptr<eval::TimedScorer>>& scorers) {
      for (const auto& s : scorers) std::cerr << "csg-eval: " << s->report() << "\n";
    };
    if (opt.placements_cmd->parsed()) {
      // The scenes first, so that a bad input fails before any training work.
      const std::vector<eval::LinkDataset> datasets = tools::load_placement_datasets(opt);
      const auto scorers = tools::load_link_scorers(opt, datasets, kb);
      const eval::PlacementEvaluation ev =
          eval::evaluate_placements(datasets, raw_of(scorers), tools::placement_eval_options(opt, common.threads, kb));
      if (!opt.json_out.empty()) io::write_file_atomic(opt.json_out, ev.to_json().dump(1) + "\n");
      std::cout << ev.to_markdown();
      report(scorers);
      return 0;
    }
    if (opt.orr_cmd->parsed()) {
      const eval::OrmVotes votes = eval::OrmVotes::load(opt.votes, opt.load.limits);
      const auto scorers = tools::load_link_scorers(opt, {}, kb);
      const eval::OrrEvaluation ev =
          eval::evaluate_orr(votes, raw_of(scorers), tools::orr_eval_options(opt, common.threads, kb));
      if (!opt.json_out.empty()) io::write_file_atomic(opt.json_out, ev.to_json().dump(1) + "\n");
      std::cout << ev.to_markdown();
      report(scorers);
      return 0;
    }
    // Test datasets first, so that a bad --test fails before any training work.
    const std::vector<eval::LinkDataset> datasets = tools::load_test_datasets(opt);
    const auto scorers = tools::load_link_scorers(opt, datasets, kb);
    const eval::LinkEvaluation ev =
        eval::evaluate_links(datasets, raw_of(scorers), tools::link_eval_options(opt, common.threads, kb));
    if (!opt.json_out.empty()) io::write_file_atomic(opt.json_out, ev.to_json().dump(1) + "\n");
    std::cout << ev.to_markdown();
    report(scorers);
    return 0;
  });
}
