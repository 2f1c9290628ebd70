// csg-knowledge: the commonsense knowledge base (docs/knowledge-format.md) against a set of
// scenes: coverage report (check), Eq. 1 pair counts (pairs), LLM fill of what is missing (fill),
// and one entry (show).
#include "common/knowledge_options.hpp"
#include "common/options.hpp"
#include "common/tool.hpp"

using namespace csg;

int main(int argc, char** argv) {
  CLI::App app{"The commonsense knowledge base against a set of scenes (docs/knowledge-format.md).", "csg-knowledge"};
  tools::CommonOptions common;
  tools::add_common_options(app, common, /*batch=*/true);
  tools::KnowledgeToolOptions opt;
  tools::add_knowledge_options(app, opt);

  return tools::run_tool(app, argc, argv, common, [&]() -> int {
    if (*opt.fill) tools::require_llm("fill");
    if (*opt.show) return tools::knowledge_show(opt);
    tools::check_knowledge_options(opt);
    if (*opt.check) return tools::knowledge_check(opt, common);
    if (*opt.pairs) return tools::knowledge_pairs(opt, common);
    return tools::knowledge_fill(opt, common);
  });
}
