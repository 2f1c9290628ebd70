// Localizes a target through the installed libcsg and its installed data (share/csg): what a robot
// stack that links csg::csg does (README, "Using the library"). The body of main() between the
// markers is the README's example, kept compiling here.
#include <csg/localizer.hpp>  // the one header a robot stack needs (load, prepare, localize, update, errors, scenes)
#include <iostream>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: app_localize <scene.json> <share/csg> <target>\n";
    return 2;
  }
  try {
    const csg::Scene scene = csg::io::load_scene(argv[1]);
    const std::string share = argv[2];
    const csg::Vec2 robot_xy(1.0, 1.0);
    const std::string request = argv[3];
    // README example begins
    csg::Localizer loc = csg::Localizer::load(share);         // model, knowledge, vectors, WordNet if installed
    loc.prepare(scene);                                       // Eq. 1 graph, occupancy grid, scorer state
    csg::LocalizeResult r = loc.localize(request, robot_xy);  // Eq. 2 likelihoods, Eq. 5-7 regions and goal
    if (auto goal = r.localization.goal())
      std::cout << "go to (" << goal->point_world.x() << ", " << goal->point_world.y() << ")\n";
    csg::Observations seen;                         // during the search: what the robot saw
    seen.objects.push_back(scene.objects.front());  // (already known: ignored)
    loc.update(seen);
    r = loc.localize(r.target, csg::Vec2(1.5, 1.0));  // same scene state: likelihoods reused
    // README example ends
    const auto goal = r.localization.goal();
    if (!goal || r.items.empty() || loc.scorer_calls() != 1) {
      std::cerr << "no reachable candidate, or the likelihoods were computed twice\n";
      return 1;
    }
    std::cout << r.target.category << ": most likely near " << r.items.front().id << ", go to ("
              << goal->point_world.x() << ", " << goal->point_world.y() << ")\n";
  } catch (const csg::Error& e) {
    std::cerr << e.what() << '\n';
    return static_cast<int>(e.code());
  }
  return 0;
}
