#include "csg/search/runner.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "csg/error.hpp"
#include "csg/io/json.hpp"
#include "csg/model/features.hpp"
#include "csg/search/policies.hpp"
#include "csg/search/simulator.hpp"
#include "csg/text/target.hpp"

namespace csg::search {

namespace {

constexpr std::array<PolicyKind, 5> kKinds = {
    PolicyKind::csg_os, PolicyKind::csg_os_nocs, PolicyKind::statistical, PolicyKind::frontier, PolicyKind::random};

std::string pct(double v) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  s << 100.0 * v;
  return s.str();
}

}  // namespace

const char* to_string(PolicyKind kind) noexcept {
  switch (kind) {
    case PolicyKind::csg_os: return "csg-os";
    case PolicyKind::csg_os_nocs: return "csg-os-nocs";
    case PolicyKind::statistical: return "statistical";
    case PolicyKind::frontier: return "frontier";
    case PolicyKind::random: return "random";
  }
  return "?";
}

std::optional<PolicyKind> parse_policy_kind(std::string_view name) noexcept {
  for (const PolicyKind k : kKinds)
    if (name == to_string(k)) return k;
  return std::nullopt;
}

std::span<const PolicyKind> all_policy_kinds() noexcept { return kKinds; }

std::vector<PolicyKind> parse_policy_list(std::string_view list, const std::string& field) {
  std::vector<PolicyKind> out;
  std::string cur;
  auto flush = [&] {
    if (cur.empty()) return;
    const auto k = parse_policy_kind(cur);
    if (!k)
      throw Error(ErrorCode::usage, "", field,
          "unknown policy '" + cur + "' (csg-os, csg-os-nocs, statistical, frontier, random)");
    // Twice would run every episode twice and print two columns of one policy.
    if (std::find(out.begin(), out.end(), *k) != out.end())
      throw Error(ErrorCode::usage, "", field, "policy '" + cur + "' is given twice");
    out.push_back(*k);
    cur.clear();
  };
  for (const char ch : list) {
    if (ch == ',')
      flush();
    else if (ch != ' ')
      cur.push_back(ch);
  }
  flush();
  if (out.empty()) throw Error(ErrorCode::usage, "", field, "no policy given");
  return out;
}

bool uses_scorer(PolicyKind kind) noexcept {
  return kind == PolicyKind::csg_os || kind == PolicyKind::csg_os_nocs || kind == PolicyKind::statistical;
}

const ItemScorer* PolicyScorers::of(PolicyKind kind) const noexcept {
  switch (kind) {
    case PolicyKind::csg_os: return csg_os.get();
    case PolicyKind::csg_os_nocs: return csg_os_nocs.get();
    case PolicyKind::statistical: return statistical.get();
    default: return nullptr;
  }
}

std::unique_ptr<Policy> make_policy(
    PolicyKind kind, const PolicyScorers& scorers, const LocalizeOptions& ranking, const MotionModel& motion) {
  if (kind == PolicyKind::frontier) return std::make_unique<FrontierPolicy>();
  if (kind == PolicyKind::random) return std::make_unique<RandomWalkPolicy>(motion);
  const ItemScorer* scorer = scorers.of(kind);
  if (!scorer)
    throw Error(ErrorCode::usage, "", to_string(kind), std::string("the ") + to_string(kind) + " policy has no scorer");
  return std::make_unique<RankingPolicy>(scorer, to_string(kind), ranking);
}

SceneRun run_scene_episodes(const Scene& truth, const std::vector<PolicyKind>& policies, const PolicyScorers& scorers,
    const text::Resolver* resolver, const RunOptions& o, const DrawRequest& draw, const std::string& file) {
  SceneRun out;
  nav::GridOptions gopt;
  gopt.cell_size = o.cell_size;
  gopt.limits = o.limits;
  const nav::OccupancyGrid grid = nav::OccupancyGrid::from_scene(truth, gopt, file);
  const Visibility vis(truth, grid);
  if (room_type_of(truth) == kAllRoomTypes)
    throw Error(ErrorCode::invalid, file, "rooms[0].type",
        "the room type 'all' is the name of the summary's total row; give the room another type");
  EpisodeOptions eo;
  eo.per_scene = o.per_scene;
  const std::vector<Episode> episodes = make_episodes(truth, vis, eo, o.seed);
  const bool house = room_type_of(truth) == "house";
  SensorOptions sensor;
  sensor.visibility = o.visibility;
  sensor.miss_probability = o.miss_probability;
  SearchOptions so;
  so.max_steps = house ? o.max_steps_house : o.max_steps;
  so.sensor = sensor;
  so.sensor.miss_probability = 0.0;  // the robot's own model of its sensor: what it looked at, it saw
  LocalizeOptions lo;
  lo.grid = gopt;
  lo.params.radius = o.radius;
  lo.params.hyper =
      house ? nav::Hyperparameters(nav::ProcthorMultiRoomPreset{}) : nav::Hyperparameters(nav::Ai2thorPreset{});
  const Scene known = known_map(truth);
  std::ostringstream lines;
  for (const Episode& e : episodes) {
    TargetQuery q;
    if (resolver)
      q = text::category_target(e.target, *resolver);
    else
      q.category = e.target;
    q.request = e.target;
    for (const PolicyKind kind : policies) {
      const std::unique_ptr<Policy> policy = make_policy(kind, scorers, lo, so.motion);
      Simulator sim(truth, grid, e.start, sensor, so.motion, e.seed);
      SearchLoop loop(known, grid, so);
      const SearchResult r = loop.run(sim, sim, *policy, q, mix_seed(e.seed, 2));
      lines << episode_json(e, to_string(kind), r).dump() << '\n';
      out.rows.push_back(EpisodeRow{e.room_type, kind, r.success, e.shortest_path, r.path_length});
      if (draw.scene && e.index == draw.episode && kind == draw.policy)
        out.svg = trajectory_svg(truth, grid, e, to_string(kind), r);
    }
  }
  out.episodes = episodes.size();
  out.jsonl = lines.str();
  return out;
}

std::vector<EpisodeRow> read_episode_rows(
    const std::vector<std::string>& files, std::vector<PolicyKind>& policies, const Limits& limits) {
  std::vector<EpisodeRow> rows;
  for (const std::string& f : files) {
    std::istringstream in(io::read_file(f, limits));
    std::string line;
    for (std::size_t n = 1; std::getline(in, line); ++n) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      const std::string at = f + ":" + std::to_string(n);
      const nlohmann::json j = io::parse_json(line, at, limits);
      auto need = [&](const char* key, bool (nlohmann::json::*is)() const noexcept) -> const nlohmann::json& {
        if (!j.is_object() || !j.contains(key) || !(j[key].*is)())
          throw Error(ErrorCode::parse, at, key, "not an episode line of csg-search --out (missing or mistyped field)");
        return j[key];
      };
      EpisodeRow r;
      r.room_type = need("room_type", &nlohmann::json::is_string).get<std::string>();
      if (r.room_type == kAllRoomTypes)
        throw Error(
            ErrorCode::invalid, at, "room_type", "'all' is the name of the summary's total row, not a room type");
      const std::string policy = need("policy", &nlohmann::json::is_string).get<std::string>();
      const auto kind = parse_policy_kind(policy);
      if (!kind) throw Error(ErrorCode::invalid, at, "policy", "'" + policy + "' is not a csg-search policy");
      r.policy = *kind;
      r.success = need("success", &nlohmann::json::is_boolean).get<bool>();
      r.shortest = need("shortest_path_length", &nlohmann::json::is_number).get<double>();
      r.path = need("path_length", &nlohmann::json::is_number).get<double>();
      if (!(r.shortest >= 0.0 && std::isfinite(r.shortest)))
        throw Error(ErrorCode::invalid, at, "shortest_path_length", "must be a finite length >= 0");
      if (!(r.path >= 0.0 && std::isfinite(r.path)))
        throw Error(ErrorCode::invalid, at, "path_length", "must be a finite length >= 0");
      if (std::find(policies.begin(), policies.end(), r.policy) == policies.end()) policies.push_back(r.policy);
      rows.push_back(std::move(r));
    }
  }
  if (rows.empty())
    throw Error(ErrorCode::invalid, files.empty() ? std::string() : files.front(), "", "no episode lines to summarize");
  return rows;
}

SearchSummary::SearchSummary(std::vector<PolicyKind> policies) : policies_(std::move(policies)) {
  if (policies_.empty()) throw Error(ErrorCode::usage, "", "policies", "a summary needs at least one policy");
}

void SearchSummary::add(const EpisodeRow& row) {
  if (row.room_type == kAllRoomTypes)
    throw Error(ErrorCode::invalid, "", "room_type", "'all' is the name of the summary's total row, not a room type");
  cells_[{row.room_type, row.policy}].add(row.success, row.shortest, row.path);
  cells_[{kAllRoomTypes, row.policy}].add(row.success, row.shortest, row.path);
  if (std::find(seen_.begin(), seen_.end(), row.room_type) == seen_.end()) seen_.push_back(row.room_type);
}

std::vector<std::string> SearchSummary::room_types() const {
  std::vector<std::string> order;
  for (const char* t : {"kitchen", "living_room", "bedroom", "bathroom", "house"})
    if (std::find(seen_.begin(), seen_.end(), t) != seen_.end()) order.push_back(t);
  for (const std::string& t : seen_)
    if (std::find(order.begin(), order.end(), t) == order.end()) order.push_back(t);
  if (!order.empty()) order.push_back(kAllRoomTypes);
  return order;
}

Metrics SearchSummary::metrics(const std::string& room_type, PolicyKind policy) const {
  const auto it = cells_.find({room_type, policy});
  return it == cells_.end() ? Metrics{} : it->second.result();
}

std::string SearchSummary::markdown() const {
  std::ostringstream md;
  md << "| room type | episodes |";
  for (const PolicyKind p : policies_) md << ' ' << to_string(p) << " SR % | " << to_string(p) << " SPL % |";
  md << "\n|---|---:|";
  for (std::size_t k = 0; k < policies_.size(); ++k) md << "---:|---:|";
  md << '\n';
  for (const std::string& t : room_types()) {
    md << "| " << table_cell(t) << " | " << metrics(t, policies_.front()).episodes << " |";
    for (const PolicyKind p : policies_) {
      const Metrics m = metrics(t, p);
      md << ' ' << pct(m.sr) << " | " << pct(m.spl) << " |";
    }
    md << '\n';
  }
  return md.str();
}

nlohmann::ordered_json SearchSummary::to_json() const {
  nlohmann::ordered_json j;
  j["format"] = "csg-search-summary";
  j["version"] = 1;
  j["policies"] = nlohmann::ordered_json::array();
  for (const PolicyKind p : policies_) j["policies"].push_back(to_string(p));
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const std::string& t : room_types()) {
    nlohmann::ordered_json row;
    row["room_type"] = t;
    row["episodes"] = metrics(t, policies_.front()).episodes;
    nlohmann::ordered_json per;
    for (const PolicyKind p : policies_) {
      const Metrics m = metrics(t, p);
      per[to_string(p)] = {{"episodes", m.episodes}, {"successes", m.successes}, {"sr", m.sr}, {"spl", m.spl}};
    }
    row["policies"] = std::move(per);
    rows.push_back(std::move(row));
  }
  j["rows"] = std::move(rows);
  return j;
}

}  // namespace csg::search
