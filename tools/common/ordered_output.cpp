#include "common/ordered_output.hpp"

namespace csg::tools {

OrderedOutput::OrderedOutput(const std::string& path, std::size_t items) : out_(path), pending_(items), done_(items) {}

void OrderedOutput::append(std::size_t item, std::string_view text) {
  const std::lock_guard lock(mutex_);
  if (item == current_)
    out_.append(text);
  else
    pending_[item].append(text);
}

void OrderedOutput::finish(std::size_t item, bool ok) {
  const std::lock_guard lock(mutex_);
  done_[item] = ok;
  if (!ok) pending_[item].clear();
  advance();
}

void OrderedOutput::advance() {
  while (current_ < done_.size() && done_[current_]) {
    if (!*done_[current_]) out_.truncate(current_start_);
    ++current_;
    current_start_ = out_.size();
    if (current_ < done_.size()) {
      out_.append(pending_[current_]);
      std::string().swap(pending_[current_]);
    }
  }
}

void OrderedOutput::commit() {
  const std::lock_guard lock(mutex_);
  out_.commit();
}

}  // namespace csg::tools
