// Localizes a target through the installed libcsg and its installed data (share/csg): what a robot
// stack that links csg::csg does (README, "Using the library").
#include <csg/csg.hpp>
#include <csg/pipeline/csgtl.hpp>
#include <csg/pipeline/localize.hpp>
#include <csg/text/target.hpp>
#include <iostream>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: app_localize <scene.json> <share/csg> <target>\n";
    return 2;
  }
  try {
    const std::string share = argv[2];
    const csg::Scene scene = csg::io::load_scene(argv[1]);
    // WordNet is optional: locate_wordnet() finds Debian's wordnet-base if installed.
    const auto knowledge = csg::text::KnowledgeBundle::load(share + "/vectors/glove-wink-100d-q8.csgv",
                                                            {share + "/knowledge/categories.json", share + "/knowledge/pairs.json"},
                                                            {}, csg::text::locate_wordnet({}, {share}).value_or(""));
    const auto scorer = csg::CsgTlScorer::load(knowledge, share + "/models/csg-tl.csgm");
    const csg::LocalizeOptions opts;
    const csg::PreparedScene prepared = csg::PreparedScene::make(scene, opts);
    const csg::TargetQuery target = csg::text::resolve_target(argv[3], *knowledge->resolver);
    const csg::LocalizeResult r = csg::localize(prepared, *scorer, target, csg::Vec2(1.0, 1.0), opts);
    const auto goal = r.localization.goal();
    if (!goal) {
      std::cerr << "no reachable candidate\n";
      return 1;
    }
    std::cout << target.category << ": most likely near " << r.items.front().id << ", go to (" << goal->point_world.x()
              << ", " << goal->point_world.y() << ")\n";
  } catch (const csg::Error& e) {
    std::cerr << e.what() << '\n';
    return static_cast<int>(e.code());
  }
  return 0;
}
