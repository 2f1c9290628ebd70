// Rearrangement episodes: load, then apply every episode's start and target poses to a base room.
#include "csg/io/rearrangement.hpp"
#include "fuzz_common.hpp"

namespace {

// Base room (library frame): a table, a shelf, an openable fridge; a book and an apple on the table.
csg::Scene base_scene() {
  csg::Scene s;
  s.id = "FloorPlan5";
  s.rooms.push_back({"room", "kitchen", {{-1, -1}, {9, -1}, {9, 2}, {-1, 2}}});
  auto add = [&](const std::string& id, const std::string& name, csg::Role role, csg::Vec3 c, csg::Vec3 size) {
    csg::Object o;
    o.id = id;
    o.name = name;
    o.category = id.substr(0, id.find('|'));
    o.role = role;
    o.box = {c, size};
    o.position = c;
    o.room = "room";
    s.objects.push_back(o);
  };
  add("Table|1", "Table_a", csg::Role::stationary, {1, 0.5, 0.375}, {2, 1, 0.75});
  add("Shelf|1", "Shelf_b", csg::Role::stationary, {4.5, 0.5, 1.19}, {1, 0.6, 0.02});
  add("Fridge|1", "Fridge_c", csg::Role::stationary, {7.5, 0.5, 0.9}, {1, 1, 1.8});
  add("Book|1", "Book_d", csg::Role::movable, {1, 0.5, 0.8}, {0.4, 0.2, 0.1});
  add("Apple|1", "Apple_e", csg::Role::movable, {0.5, 0.5, 0.8}, {0.1, 0.1, 0.1});
  s.objects[3].parent = "Table|1";
  s.objects[3].relation = csg::Relation::on;
  s.objects[4].parent = "Table|1";
  s.objects[4].relation = csg::Relation::on;
  s.objects[2].openable = true;
  s.reindex();
  csg::validate(s, "base");
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const csg::Scene base = base_scene();
  static const std::string path = (csg::fuzz::scratch_dir() / "episodes.json").string();
  csg::fuzz::write_file(path, csg::fuzz::bytes(data, size));
  return csg::fuzz::guarded([&] {
    const auto episodes = csg::io::load_rearrangement(path);
    for (const auto& ep : episodes) {
      for (const auto which : {csg::io::PoseSet::start, csg::io::PoseSet::target}) {
        try {
          const csg::Scene s = csg::io::apply_rearrangement(base, ep, which);
          csg::validate(s, "applied");
          (void)csg::io::changed_objects(base, ep, which);
        } catch (const csg::Error& e) {
          if (e.file().empty() || e.problem().empty())
            csg::fuzz::finding("csg::Error without file or problem:", e.what());
        }
      }
    }
  });
}
