// csg-build: reads scenes in any supported format, writes csg-scene files and (on request) the
// commonsense scene graph with every movable object's ground-truth links, and prints a summary.
#include <iostream>

#include "common/batch.hpp"
#include "common/build_options.hpp"
#include "common/graph_summary.hpp"
#include "common/options.hpp"
#include "common/run_files.hpp"
#include "common/shard.hpp"
#include "common/tool.hpp"

using namespace csg;

int main(int argc, char** argv) {
  CLI::App app{"Builds commonsense scene graphs (paper Eq. 1) from scenes in any supported format.", "csg-build"};
  tools::CommonOptions common;
  tools::add_common_options(app, common, /*batch=*/true);
  tools::BuildToolOptions opt;
  tools::add_build_options(app, opt);
  tools::Shard shard;
  tools::add_shard_option(app, shard);

  return tools::run_tool(app, argc, argv, common, [&]() -> int {
    tools::check_build_options(opt);
    const std::vector<std::string> files = tools::expand_all("csg-build", opt.inputs);
    // Every output file is claimed before it is written: an output that is an input, or two
    // scenes whose outputs share a name, are reported, never silently overwritten.
    tools::OutputClaims claims;
    tools::claim_inputs(claims, files, opt.output, opt.graph_out, "--graph");
    // Nor is an output any other input (the asset database, a label file), through links too.
    tools::RunFiles run_files;
    run_files.inputs(files)
        .input(opt.input.load.asset_db)
        .input(opt.input.load.ithor_rooms)
        .input(opt.input.load.scannet_labels)
        .input(opt.scene.labels);
    for (const auto& input : run_files.input_ids()) claims.add_input(input.second);
    if (tools::names_json_file(opt.output)) run_files.output("-o", opt.output);
    if (tools::names_json_file(opt.graph_out)) run_files.output("--graph", opt.graph_out);
    run_files.check();
    std::vector<io::GraphSummary> totals(files.size());
    // A sharded run that writes files claims every scene's names, its own and the other shards',
    // in input order, one input at a time: which scene keeps a colliding name is then the same in
    // every shard, whatever the timing of threads.
    const bool ordered = shard.count > 1 && (!opt.output.empty() || !opt.graph_out.empty());
    const unsigned threads = ordered ? 1 : common.threads;
    const auto results = tools::run_items(files.size(), threads, common.fail_fast, [&](std::size_t i) {
      return tools::build_input(opt, shard, claims, files[i], i, common.fail_fast, totals[i]);
    });
    const int code = tools::claims_exit_code(
        claims, "csg-build", results, common.fail_fast, tools::report_items("csg-build", results, common.fail_fast));
    io::GraphSummary sum;
    for (const io::GraphSummary& t : totals) sum += t;
    if (opt.summary == "text" && sum.scenes > 1)
      std::cout << "total: " << sum.scenes << " scenes, " << sum.text() << '\n';
    return code;
  });
}
