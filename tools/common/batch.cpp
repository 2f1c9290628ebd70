#include "common/batch.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <iostream>
#include <new>
#include <thread>

#include "csg/error.hpp"

namespace csg::tools {

namespace {
// The item the calling worker thread is running, for record_part.
thread_local ItemResult* current_item = nullptr;
}  // namespace

void record_part(const csg::Error* error) {
  if (!current_item) return;
  ++current_item->parts;
  if (error) current_item->part_failures.push_back({static_cast<int>(error->code()), error->what()});
}

std::vector<ItemResult> run_items(std::size_t n, unsigned threads, bool fail_fast,
                                  const std::function<std::string(std::size_t)>& work) {
  std::vector<ItemResult> results(n);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= n || stop.load()) return;
      ItemResult& r = results[i];
      current_item = &r;
      try {
        r.output = work(i);
        r.ok = true;
      } catch (const csg::Error& e) {
        r.code = static_cast<int>(e.code());
        r.message = e.what();
      } catch (const std::bad_alloc&) {
        r.code = 70;
        r.message = "out of memory";
      } catch (const std::exception& e) {
        r.code = 70;
        r.message = std::string("internal error: ") + e.what();
      }
      current_item = nullptr;
      if (!r.ok && fail_fast) stop = true;
    }
  };
  unsigned t = threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : threads;
  if (t > n) t = static_cast<unsigned>(std::max<std::size_t>(n, 1));
  if (t <= 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (unsigned k = 0; k < t; ++k) pool.emplace_back(worker);
    for (auto& th : pool) th.join();
  }
  return results;
}

int report_items(const std::string& tool, const std::vector<ItemResult>& results, bool fail_fast) {
  std::size_t failed = 0, inputs = 0;
  bool all_done = true;
  int first_code = 0;
  for (const ItemResult& r : results) {
    inputs += std::max<std::size_t>(r.parts, 1);
    for (const PartFailure& p : r.part_failures) {
      ++failed;
      if (!first_code) first_code = p.code;
      std::cerr << tool << ": error: " << p.message << '\n';
    }
    if (r.ok) {
      std::cout << r.output;
    } else if (r.code != 0) {
      ++failed;
      if (!first_code) first_code = r.code;
      std::cerr << tool << ": error: " << r.message << '\n';
    } else {
      all_done = false;
    }
  }
  std::cout.flush();
  if (failed == 0) return 0;
  if (inputs > 1)
    std::cerr << tool << ": " << failed << " of " << inputs << " inputs failed"
              << (!all_done ? " (stopped early by --fail-fast)" : "") << '\n';
  return (inputs == 1 || fail_fast) ? first_code : 1;
}

std::string file_stem(const std::string& id) {
  std::string s;
  for (char c : id) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '.' || c == '_';
    s += ok ? c : '_';
  }
  while (!s.empty() && s.front() == '.') s.erase(s.begin());
  return s.empty() ? "scene" : s;
}

}  // namespace csg::tools
