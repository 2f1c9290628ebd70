#include "common/shard.hpp"

#include <charconv>
#include <string_view>

namespace csg::tools {

void add_shard_option(CLI::App& app, Shard& shard) {
  app.add_option_function<std::string>(
      "--shard",
      [&shard](const std::string& s) {
        // Digits only: sscanf's %llu took "-18446744073709551615/2" for 1/2.
        auto number = [](std::string_view t, unsigned long long& v) {
          const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
          return !t.empty() && t.front() != '-' && t.front() != '+' && ec == std::errc() && p == t.data() + t.size();
        };
        const auto slash = s.find('/');
        unsigned long long k = 0, n = 0;
        if (slash == std::string::npos || !number(std::string_view(s).substr(0, slash), k) ||
            !number(std::string_view(s).substr(slash + 1), n) || k < 1 || n < 1 || k > n || n > 1000000)
          throw CLI::ValidationError("--shard", "expected K/N with 1 <= K <= N <= 1000000, got '" + s + "'");
        shard.index = static_cast<std::size_t>(k - 1);
        shard.count = static_cast<std::size_t>(n);
      },
      "process only shard K of N: scene j of input i when (i + j) mod N = K - 1");
}

}  // namespace csg::tools
