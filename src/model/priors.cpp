#include "csg/model/priors.hpp"

#include "count_reader.hpp"

#include <algorithm>
#include <cmath>

#include "csg/error.hpp"

namespace csg::model {

PriorTables::PriorTables(std::vector<Table> tables, double smoothing)
    : tables_(std::move(tables)), smoothing_(smoothing) {
  if (!(smoothing_ > 0 && std::isfinite(smoothing_)))
    throw Error(ErrorCode::invalid, "PriorTables", "smoothing", "must be a positive finite number");
}

namespace {

struct Counts {
  double linked = 0, total = 0;
};

Counts minus(const PairCount* a, const PairCount* b) {
  Counts c;
  if (a) c = {static_cast<double>(a->linked), static_cast<double>(a->total)};
  if (b) c.linked -= static_cast<double>(b->linked), c.total -= static_cast<double>(b->total);
  return {std::max(0.0, c.linked), std::max(0.0, c.total)};
}

}  // namespace

void PriorTables::features(const std::string& target, const std::string& item, std::span<float> out,
    std::span<const CooccurrenceTable* const> exclude) const {
  features(std::span<const std::string>(&target, 1), item, out, exclude);
}

void PriorTables::features(std::span<const std::string> targets, const std::string& item, std::span<float> out,
    std::span<const CooccurrenceTable* const> exclude) const {
  const double a = smoothing_;
  for (std::size_t k = 0; k < tables_.size(); ++k) {
    const CooccurrenceTable& t = tables_[k].counts;
    const CooccurrenceTable* ex = k < exclude.size() ? exclude[k] : nullptr;
    const Counts all = minus(&t.overall(), ex ? &ex->overall() : nullptr);
    const double p_all = all.total > 0 ? all.linked / all.total : 0.0;
    double p = p_all, trials = 0, seen = 0;
    for (std::size_t c = 0; c < targets.size(); ++c) {
      const std::string& target = targets[c];
      const TargetCounts* tc = t.find_target(target);
      const TargetCounts* tx = ex ? ex->find_target(target) : nullptr;
      const Counts tgt = minus(tc ? &tc->all : nullptr, tx ? &tx->all : nullptr);
      if (!(tgt.total > 0)) continue;
      seen = c == 0 ? 1.0 : 0.5;
      const double p_t = (tgt.linked + a * p_all) / (tgt.total + a);
      const Counts pr = minus(t.find_pair(target, item), ex ? ex->find_pair(target, item) : nullptr);
      trials = pr.total;
      p = (pr.linked + a * p_t) / (pr.total + a);
      break;
    }
    p = std::clamp(p, 1e-4, 1.0 - 1e-4);
    out[kPerTable * k] = static_cast<float>(std::log(p / (1 - p)));
    out[kPerTable * k + 1] = static_cast<float>(std::log1p(trials));
    out[kPerTable * k + 2] = static_cast<float>(seen);
  }
}

nlohmann::ordered_json PriorTables::to_json() const {
  nlohmann::ordered_json j;
  j["smoothing"] = smoothing_;
  nlohmann::ordered_json tabs = nlohmann::ordered_json::array();
  for (const Table& t : tables_)
    tabs.push_back({{"name", t.name}, {"counts", nlohmann::ordered_json::parse(t.counts.to_json())}});
  j["tables"] = std::move(tabs);
  return j;
}

namespace detail {

bool PriorCountsReader::take(const std::string& path) {
  // "<prefix>tables[K].counts.targets"
  const std::string head = prefix_ + "tables[", tail = "].counts.targets";
  if (path.size() <= head.size() + tail.size() || path.compare(0, head.size(), head) != 0 ||
      path.compare(path.size() - tail.size(), tail.size(), tail) != 0)
    return false;
  const std::string digits = path.substr(head.size(), path.size() - head.size() - tail.size());
  if (digits.size() > 6 || digits.find_first_not_of("0123456789") != std::string::npos) return false;
  const std::size_t k = std::stoul(digits);
  if (tables_.size() <= k) tables_.resize(k + 1);
  if (!tables_[k]) tables_[k] = std::make_unique<TargetCountsReader>(path);
  active_ = tables_[k].get();
  return active_->take(path);
}

TargetCountsReader* PriorCountsReader::table(std::size_t k) noexcept {
  return k < tables_.size() && tables_[k] && tables_[k]->done() ? tables_[k].get() : nullptr;
}

}  // namespace detail

PriorTables PriorTables::from_json(const nlohmann::json& j, const std::string& file, detail::PriorCountsReader* read) {
  if (!j.is_object()) throw Error(ErrorCode::parse, file, "priors", "expected an object");
  const auto sm = j.find("smoothing");
  if (sm == j.end() || !sm->is_number()) throw Error(ErrorCode::parse, file, "priors.smoothing", "expected a number");
  const auto tabs = j.find("tables");
  if (tabs == j.end() || !tabs->is_array()) throw Error(ErrorCode::parse, file, "priors.tables", "expected an array");
  std::vector<Table> tables;
  for (std::size_t k = 0; k < tabs->size(); ++k) {
    const auto& t = (*tabs)[k];
    const std::string at = "priors.tables[" + std::to_string(k) + "]";
    if (!t.is_object() || !t.contains("name") || !t["name"].is_string() || !t.contains("counts"))
      throw Error(ErrorCode::parse, file, at, "expected {\"name\": string, \"counts\": csg-cooccurrence}");
    try {
      tables.push_back({t["name"].get<std::string>(),
          CooccurrenceTable::from_json(t["counts"], file, {}, read ? read->table(k) : nullptr)});
    } catch (const Error& e) {
      throw Error(e.code(), file, at + ".counts." + e.field(), e.problem());
    }
  }
  const double a = sm->get<double>();
  if (!(a > 0 && std::isfinite(a))) throw Error(ErrorCode::invalid, file, "priors.smoothing", "must be > 0");
  return PriorTables(std::move(tables), a);
}

}  // namespace csg::model
