// Builds the CSG of a scene through the installed libcsg and prints its size.
#include <csg/csg.hpp>
#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: app <scene.json>\n";
    return 2;
  }
  try {
    const csg::Scene scene = csg::io::load_scene(argv[1]);
    const csg::SceneGraph graph = csg::build_graph(scene);
    std::cout << "libcsg " << csg::version_string() << ": " << graph.num_nodes() << " nodes, " << graph.num_edges() / 2
              << " edges\n";
  } catch (const csg::Error& e) {
    std::cerr << e.what() << '\n';
    return static_cast<int>(e.code());
  }
  return 0;
}
