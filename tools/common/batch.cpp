#include "common/batch.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <new>
#include <thread>

#include "csg/error.hpp"
#include "csg/io/load.hpp"

namespace csg::tools {

namespace {
// The item the calling worker thread is running, for record_part.
thread_local ItemResult* current_item = nullptr;
constexpr const char* kOutOfMemory =
    "out of memory while processing this input (it needs more memory than is available)";
}  // namespace

void record_part(const csg::Error* error) {
  if (!current_item) return;
  ++current_item->parts;
  if (!error) return;
  ++current_item->failed_parts;
  if (current_item->part_failures.size() < kKeptPartFailures)
    current_item->part_failures.push_back({static_cast<int>(error->code()), error->what()});
}

std::vector<ItemResult> run_items(
    std::size_t n, unsigned threads, bool fail_fast, const std::function<std::string(std::size_t)>& work) {
  std::vector<ItemResult> results(n);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= n || stop.load()) return;
      ItemResult& r = results[i];
      current_item = &r;
      // A worker thread's function must not throw (that is std::terminate): every failure of an
      // item, even running out of memory while recording a failure, ends here.
      try {
        try {
          r.output = work(i);
          r.ok = true;
        } catch (const csg::Error& e) {
          r.code = static_cast<int>(e.code());
          r.message = e.what();
        } catch (const std::bad_alloc&) {
          // The input needed more memory than there is: a limit of this machine, reported like a
          // csg::Limits refusal; the next input starts afresh (the failed one's memory is freed).
          r.code = static_cast<int>(csg::ErrorCode::limit);
          r.message = kOutOfMemory;
        } catch (const std::exception& e) {
          r.code = 70;
          r.message = std::string("internal error: ") + e.what();
        } catch (...) {
          r.code = 70;
          r.message = "internal error: an exception of unknown type";
        }
      } catch (...) {
        r.ok = false;
        r.code = static_cast<int>(csg::ErrorCode::limit);
        r.message.clear();  // report_items prints kOutOfMemory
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
  for (const ItemResult& r : results)
    if (r.ok) std::cout << r.output;
  std::cout.flush();
  return report_failures(tool, results, fail_fast);
}

int report_failures(const std::string& tool, const std::vector<ItemResult>& results, bool fail_fast) {
  std::size_t failed = 0, inputs = 0;
  bool all_done = true;
  int first_code = 0;
  for (const ItemResult& r : results) {
    inputs += std::max<std::size_t>(r.parts, 1);
    for (const PartFailure& p : r.part_failures) {
      if (!first_code) first_code = p.code;
      std::cerr << tool << ": error: " << printable(p.message) << '\n';
    }
    failed += r.failed_parts;
    if (r.failed_parts > r.part_failures.size())
      std::cerr << tool << ": error: ... and " << r.failed_parts - r.part_failures.size()
                << " more failed lines of the same input (the first " << r.part_failures.size() << " are listed)\n";
    if (!r.ok && r.code != 0) {
      ++failed;
      if (!first_code) first_code = r.code;
      std::cerr << tool << ": error: " << (r.message.empty() ? std::string(kOutOfMemory) : printable(r.message))
                << '\n';
    } else if (!r.ok) {
      all_done = false;
    }
  }
  if (failed == 0) return 0;
  if (inputs > 1)
    std::cerr << tool << ": " << failed << " of " << inputs << " inputs failed"
              << (!all_done ? " (stopped early by --fail-fast)" : "") << '\n';
  return (inputs == 1 || fail_fast) ? first_code : 1;
}

std::string file_name_for_id(const std::string& id) {
  std::string s;
  for (char c : id) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '.' || c == '_';
    s += ok ? c : '_';
  }
  while (!s.empty() && s.front() == '.') s.erase(s.begin());
  return s.empty() ? "scene" : s;
}

}  // namespace csg::tools

namespace csg::tools {

bool batch_output_wanted(const std::vector<ItemResult>& results, bool fail_fast) {
  bool any_ok = false, any_failed = false;
  for (const ItemResult& r : results) {
    if (r.ok && (r.parts == 0 || r.failed_parts < r.parts)) any_ok = true;
    if ((!r.ok && r.code != 0) || r.failed_parts > 0) any_failed = true;
  }
  return any_ok && !(fail_fast && any_failed);
}

std::vector<std::string> expand_inputs_noted(const std::string& tool, const std::string& path) {
  std::vector<std::string> skipped;
  std::vector<std::string> files = io::expand_inputs(path, &skipped);
  for (const std::string& s : skipped)
    spdlog::warn(
        "{}: skipped {}: not a regular file (a FIFO or device is never read from a folder)", tool, printable(s));
  return files;
}

std::string printable(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out;
}

namespace {
std::string canonical_key(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::weakly_canonical(std::filesystem::absolute(path, ec), ec);
  return ec ? path : p.string();
}
}  // namespace

void OutputClaims::add_input(const std::string& path) {
  const std::lock_guard<std::mutex> lock(mutex_);
  inputs_.emplace(canonical_key(path), path);
  if (const auto id = io::file_id(path)) input_ids_.emplace(*id, path);
}

bool OutputClaims::write(const std::string& path, std::size_t item, std::size_t scene, const std::string& id,
    const std::string& input, const std::function<void()>& write) {
  return claim(path, item, scene, id, input, false, &write);
}

void OutputClaims::reserve(
    const std::string& path, std::size_t item, std::size_t scene, const std::string& id, const std::string& input) {
  (void)claim(path, item, scene, id, input, true, nullptr);
}

bool OutputClaims::claim(const std::string& path, std::size_t item, std::size_t scene, const std::string& id,
    const std::string& input, bool reserved, const std::function<void()>* write) {
  const std::string key = canonical_key(path);
  const std::optional<io::FileId> file = io::file_id(path);
  std::shared_ptr<std::mutex> writing;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!reserved && (inputs_.count(key) || (file && input_ids_.count(*file)))) {
      collisions_.push_back({item, scene,
          input + ": scene '" + id + "': output " + path +
              " is an input of this run; it was not overwritten (choose another output)"});
      return false;
    }
    const Claim me{item, scene, id, input, nullptr, reserved};
    const auto [it, fresh] = claims_.try_emplace(key, me);
    Claim& owner = it->second;
    if (fresh) {
      owner.writing = std::make_shared<std::mutex>();
    } else {
      const bool earlier = std::pair(item, scene) < std::pair(owner.item, owner.scene);
      const Claim& loser = earlier ? owner : me;
      const Claim& winner = earlier ? me : owner;
      if (!loser.reserved)  // a reserved loser is the other run's to report
        collisions_.push_back({loser.item, loser.scene,
            loser.input + ": scene '" + loser.id + "': output name collision: scene '" + winner.id + "' of " +
                winner.input + (winner.reserved ? " (written by another --shard run)" : "") + " writes the same file " +
                path +
                (loser.id == winner.id ? " (the same scene id)"
                                       : " (the ids differ only in characters a file name cannot hold)") +
                "; the first in input order keeps it"});
      if (!earlier) return false;
      owner.item = item;
      owner.scene = scene;
      owner.id = id;
      owner.input = input;
      owner.reserved = reserved;
    }
    if (reserved) return false;
    writing = owner.writing;
  }
  const std::lock_guard<std::mutex> w(*writing);
  {
    // A scene earlier in input order may have taken the file over while this one waited.
    const std::lock_guard<std::mutex> lock(mutex_);
    const Claim& owner = claims_.at(key);
    if (owner.item != item || owner.scene != scene) return false;
  }
  (*write)();
  return true;
}

std::size_t OutputClaims::report(const std::string& tool) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::vector<Collision> sorted = collisions_;
  std::stable_sort(sorted.begin(), sorted.end(),
      [](const Collision& a, const Collision& b) { return std::pair(a.item, a.scene) < std::pair(b.item, b.scene); });
  for (const Collision& c : sorted) std::cerr << tool << ": error: " << printable(c.message) << '\n';
  return sorted.size();
}

}  // namespace csg::tools
