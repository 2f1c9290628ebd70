#include "common/tool.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <exception>
#include <iostream>

#include "csg/error.hpp"
#include "csg/version.hpp"

namespace csg::tools {

void add_common_options(CLI::App& app, CommonOptions& opts, bool batch) {
  app.set_version_flag("--version", std::string(app.get_name()) + " (libcsg) " + csg::version_string());
  app.add_option("--log-level", opts.log_level, "trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
  if (batch) {
    app.add_option("--threads", opts.threads, "worker threads (0 = all cores)")->capture_default_str();
    app.add_flag("--fail-fast", opts.fail_fast, "stop at the first bad input instead of going on");
  }
}

int run_tool(CLI::App& app, int argc, char** argv, const CommonOptions& opts, const std::function<int()>& body) {
  const std::string name = app.get_name();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : static_cast<int>(csg::ErrorCode::usage);
  }
  try {
    auto logger = spdlog::stderr_color_st(name);
    spdlog::set_default_logger(logger);
    spdlog::set_level(spdlog::level::from_str(opts.log_level));
    spdlog::set_pattern("%^%l%$: %v");
  } catch (const std::exception&) {
    // A second logger of the same name (in tests that call run_tool twice) is harmless.
  }
  try {
    return body();
  } catch (const csg::Error& e) {
    std::cerr << name << ": error: " << e.what() << '\n';
    return static_cast<int>(e.code());
  } catch (const std::bad_alloc&) {
    std::cerr << name << ": error: out of memory\n";
    return 70;
  } catch (const std::exception& e) {
    std::cerr << name << ": internal error: " << e.what() << '\n';
    return 70;
  }
}

}  // namespace csg::tools
