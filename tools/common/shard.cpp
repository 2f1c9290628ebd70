#include "common/shard.hpp"

#include <cstdio>

namespace csg::tools {

void add_shard_option(CLI::App& app, Shard& shard) {
  app.add_option_function<std::string>(
      "--shard",
      [&shard](const std::string& s) {
        unsigned long long k = 0, n = 0;
        char slash = 0, extra = 0;
        if (std::sscanf(s.c_str(), "%llu%c%llu%c", &k, &slash, &n, &extra) != 3 || slash != '/' || k < 1 || n < 1 ||
            k > n || n > 1000000)
          throw CLI::ValidationError("--shard", "expected K/N with 1 <= K <= N, got '" + s + "'");
        shard.index = static_cast<std::size_t>(k - 1);
        shard.count = static_cast<std::size_t>(n);
      },
      "process only shard K of N: scene j of input i when (i + j) mod N = K - 1");
}

}  // namespace csg::tools
