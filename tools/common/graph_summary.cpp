#include "common/graph_summary.hpp"

#include <initializer_list>
#include <sstream>

namespace csg::io {

GraphSummary GraphSummary::of(const Scene& s, const SceneGraph& g, const SceneInfo& info) {
  const ReasonCounts rc = g.reason_counts();
  GraphSummary t;
  t.scenes = 1;
  t.rooms = s.rooms.size();
  t.stationary = g.num_nodes();
  t.movable = s.count(Role::movable);
  t.edges = g.num_edges() / 2;  // stored once per direction
  t.distance = rc.distance;
  t.receptacle = rc.receptacle;
  t.nearest = rc.nearest;
  t.unknown_imported = info.unknown_assets_imported;
  t.unknown_skipped = info.unknown_assets_skipped;
  return t;
}

GraphSummary& GraphSummary::operator+=(const GraphSummary& o) noexcept {
  for (std::size_t GraphSummary::*f : {&GraphSummary::scenes, &GraphSummary::rooms, &GraphSummary::stationary,
           &GraphSummary::movable, &GraphSummary::edges, &GraphSummary::distance, &GraphSummary::receptacle,
           &GraphSummary::nearest, &GraphSummary::unknown_imported, &GraphSummary::unknown_skipped})
    this->*f += o.*f;
  return *this;
}

std::string GraphSummary::text() const {
  std::ostringstream out;
  out << "rooms " << rooms << ", stationary " << stationary << ", movable " << movable << ", edges " << edges
      << " (distance " << distance << ", receptacle " << receptacle << ", nearest " << nearest << ")";
  // Only inputs with assets the database lacks say so, so that other summaries keep their form.
  if (unknown_imported + unknown_skipped > 0)
    out << ", unknown assets " << unknown_imported << " imported, " << unknown_skipped << " skipped";
  return out.str();
}

ordered_json GraphSummary::to_json(const std::string& scene, const std::string& input, std::size_t line) const {
  ordered_json j = {{"scene", scene}, {"input", input}, {"rooms", rooms}, {"stationary", stationary},
      {"movable", movable}, {"edges", edges},
      {"reasons", {{"distance", distance}, {"receptacle", receptacle}, {"nearest", nearest}}}};
  if (line > 0) j["line"] = line;
  if (unknown_imported + unknown_skipped > 0)
    j["unknown_assets"] = {{"imported", unknown_imported}, {"skipped", unknown_skipped}};
  return j;
}

}  // namespace csg::io
