#include "csg/search/run.hpp"

#include <memory>

#include "csg/error.hpp"
#include "csg/pipeline/features.hpp"
#include "csg/search/loop.hpp"
#include "csg/search/policies.hpp"

namespace csg::search {

std::vector<EpisodeRun> run_scene_episodes(
    const Scene& truth, const std::vector<PolicySpec>& policies, const SceneSearchOptions& options,
    const text::Resolver* resolver, const std::string& source,
    const std::function<void(const EpisodeRun&, const nav::OccupancyGrid&)>& on_run) {
  for (const PolicySpec& p : policies)
    if (p.name != "frontier" && p.name != "random" && p.scorer == nullptr)
      throw Error(ErrorCode::usage, source, "policies", "the ranking policy '" + p.name + "' has no scorer");
  nav::GridOptions gopt;
  gopt.cell_size = options.cell_size;
  gopt.limits = options.limits;
  const nav::OccupancyGrid grid = nav::OccupancyGrid::from_scene(truth, gopt, source);
  const Visibility vis(truth, grid);
  EpisodeOptions eo;
  eo.per_scene = options.per_scene;
  const std::vector<Episode> episodes = make_episodes(truth, vis, eo, options.seed);
  const bool house = room_type_of(truth) == "house";
  SensorOptions sensor;
  sensor.visibility = options.visibility;
  sensor.miss_probability = options.miss_probability;
  SearchOptions so;
  so.max_steps = house ? options.max_steps_house : options.max_steps;
  so.sensor = sensor;
  // The robot's own sensor model (its exploration map) assumes it sees what is in view; misses
  // happen in the simulated detector only.
  so.sensor.miss_probability = 0.0;
  LocalizeOptions lo;
  lo.grid = gopt;
  lo.params.radius = options.radius;
  lo.params.hyper = house ? nav::Hyperparameters(nav::ProcthorMultiRoomPreset{}) : nav::Hyperparameters(nav::Ai2thorPreset{});
  const Scene known = known_map(truth);

  std::vector<EpisodeRun> runs;
  runs.reserve(episodes.size() * policies.size());
  for (const Episode& e : episodes) {
    TargetQuery q;
    if (resolver != nullptr) {
      q = category_target(e.target, *resolver);
    } else {
      q.category = e.target;
    }
    q.request = e.target;
    for (const PolicySpec& p : policies) {
      std::unique_ptr<Policy> policy;
      if (p.name == "frontier") policy = std::make_unique<FrontierPolicy>();
      else if (p.name == "random") policy = std::make_unique<RandomWalkPolicy>(so.motion);
      else policy = std::make_unique<RankingPolicy>(p.scorer, p.name, lo);
      Simulator sim(truth, grid, e.start, sensor, so.motion, e.seed);
      SearchLoop loop(known, grid, so);
      runs.push_back(EpisodeRun{e, p.name, loop.run(sim, sim, *policy, q, mix_seed(e.seed, 2))});
      if (on_run) on_run(runs.back(), grid);
    }
  }
  return runs;
}

}  // namespace csg::search
