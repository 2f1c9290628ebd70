#pragma once
// Reading the "targets" object of csg-cooccurrence documents straight from the JSON parser's
// events (io::SubtreeReader), so that a weights file's pair-count tables (tens of thousands of
// pairs) are not first built as a JSON tree and then walked. The reader accepts only the form
// this library writes ([linked, total] as two unsigned integers, linked <= total, normalised
// names in increasing byte order, "all" the sum of the items); for anything else it gives up and the
// document is read through the tree, whose reading names the field that is wrong. Either way the
// table is the same (tests/unit/model/test_count_reader.cpp).
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "csg/io/json.hpp"
#include "csg/model/cooccurrence.hpp"

namespace csg::model::detail {

/// Reads one "targets" object; take() accepts the path `path` ("targets" for a whole
/// csg-cooccurrence document).
class TargetCountsReader final : public io::SubtreeReader {
 public:
  explicit TargetCountsReader(std::string path = "targets") : path_(std::move(path)) {}

  /// A second subtree at the same path (a repeated key) is taken too, and refused at its first
  /// event: the tree's reading keeps the last one, this reader cannot.
  bool take(const std::string& path) override {
    if (path != path_) return false;
    if (state_ != State::begin) state_ = State::refused;
    return true;
  }
  /// The whole object was read (and was of the accepted form).
  bool done() const noexcept { return state_ == State::done; }
  /// The counts read; the reader is empty afterwards.
  std::map<std::string, TargetCounts> release() { return std::move(targets_); }

  bool null() override { return false; }
  bool boolean(bool) override { return false; }
  bool number_integer(number_integer_t) override { return false; }
  bool number_unsigned(number_unsigned_t v) override;
  bool number_float(number_float_t, const string_t&) override { return false; }
  bool string(string_t&) override { return false; }
  bool binary(binary_t&) override { return false; }
  bool start_object(std::size_t) override;
  bool end_object() override;
  bool start_array(std::size_t) override;
  bool end_array() override;
  bool key(string_t& k) override;

 private:
  enum class State : std::uint8_t {
    begin,
    targets,
    target_value,
    target,
    all_value,
    items_value,
    items,
    item_value,
    linked,
    total,
    pair_end,
    done,
    refused
  };
  std::string path_;
  State state_ = State::begin, pair_of_ = State::begin;
  std::map<std::string, TargetCounts> targets_;
  std::string name_, item_;
  TargetCounts current_;
  PairCount pair_, item_sum_;
  bool have_all_ = false, have_items_ = false;
};

/// Reads the tables of a pair-prior document: the "targets" object of every
/// `<prefix>tables[K].counts` (prefix "priors." inside a weights file's features).
class PriorCountsReader final : public io::SubtreeReader {
 public:
  explicit PriorCountsReader(std::string prefix) : prefix_(std::move(prefix)) {}

  bool take(const std::string& path) override;
  /// The reader of table `k` if that table's targets were read whole, else null.
  TargetCountsReader* table(std::size_t k) noexcept;

  bool null() override { return active_->null(); }
  bool boolean(bool v) override { return active_->boolean(v); }
  bool number_integer(number_integer_t v) override { return active_->number_integer(v); }
  bool number_unsigned(number_unsigned_t v) override { return active_->number_unsigned(v); }
  bool number_float(number_float_t v, const string_t& s) override { return active_->number_float(v, s); }
  bool string(string_t& v) override { return active_->string(v); }
  bool binary(binary_t& v) override { return active_->binary(v); }
  bool start_object(std::size_t n) override { return active_->start_object(n); }
  bool end_object() override { return active_->end_object(); }
  bool start_array(std::size_t n) override { return active_->start_array(n); }
  bool end_array() override { return active_->end_array(); }
  bool key(string_t& k) override { return active_->key(k); }

 private:
  std::string prefix_;
  std::vector<std::unique_ptr<TargetCountsReader>> tables_;  // by table index; null = not seen
  TargetCountsReader* active_ = nullptr;
};

}  // namespace csg::model::detail
