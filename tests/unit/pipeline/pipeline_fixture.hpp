#pragma once
// A tiny world for the pipeline tests: 2-d word vectors chosen by hand, a knowledge base of four
// categories and one pair, and a kitchen-sized scene.

#include "csg/scene.hpp"
#include "csg/text/encoder.hpp"
#include "csg/text/knowledge.hpp"
#include "csg/text/vectors.hpp"

namespace csg::test {

inline text::VectorTable tiny_vectors() {
  text::VectorTable t(2, 100);
  auto add = [&](const char* w, std::uint32_t rank, float x, float y) {
    const float v[2] = {x, y};
    t.add(w, rank, v);
  };
  add("mug", 10, 1, 0);
  add("cup", 11, 0.9f, 0.1f);
  add("table", 12, 0, 1);
  add("counter", 13, 0.2f, 1);
  add("top", 14, 0.3f, 0.8f);
  add("sofa", 15, -1, 0);
  add("remote", 16, -0.9f, 0.3f);
  add("control", 17, -0.8f, 0.4f);
  add("kitchen", 18, 0.5f, 0.5f);
  add("drink", 19, 0.7f, -0.7f);
  add("sit", 20, -0.7f, -0.7f);
  add("coffee", 21, 0.8f, -0.2f);
  add("beverage", 22, 0.75f, -0.1f);
  return t;
}

inline text::KnowledgeBase tiny_kb() {
  text::KnowledgeBase kb;
  kb.add_category({"mug", {"coffee mug"}, "kitchen counter top", "drink coffee"});
  kb.add_category({"counter top", {"countertop"}, "kitchen", "table top"});
  kb.add_category({"sofa", {"couch"}, "sofa", "sit"});
  kb.add_category({"remote control", {"remote"}, "sofa table", "control sofa"});
  kb.add_pair({"mug", "counter top", "mug top", "drink kitchen"});
  return kb;
}

inline Object make_object(
    const std::string& id, const std::string& category, Role role, Vec3 c, Vec3 size = Vec3(0.4, 0.4, 0.4)) {
  Object o;
  o.id = id;
  o.category = category;
  o.role = role;
  o.box = Box{c, size};
  o.position = c;
  return o;
}

/// A 4 m x 3 m room: a counter and a sofa 3 m apart, a mug on the counter, a remote on the sofa.
inline Scene tiny_scene(const std::string& id = "FloorPlan1") {
  Scene s;
  s.id = id;
  s.rooms.push_back({"room", "kitchen", {{0, 0}, {4, 0}, {4, 3}, {0, 3}}});
  s.objects.push_back(make_object("counter", "CounterTop", Role::stationary, {0.5, 1.5, 0.45}, {0.6, 2.0, 0.9}));
  s.objects.push_back(make_object("sofa", "Sofa", Role::stationary, {3.5, 1.5, 0.4}, {0.8, 2.0, 0.8}));
  s.objects.push_back(make_object("mug", "Mug", Role::movable, {0.5, 1.5, 0.95}, {0.1, 0.1, 0.1}));
  s.objects.back().parent = "counter";
  s.objects.back().relation = Relation::on;
  s.objects.push_back(make_object("remote", "RemoteControl", Role::movable, {3.5, 1.5, 0.85}, {0.1, 0.2, 0.05}));
  s.objects.back().parent = "sofa";
  s.objects.back().relation = Relation::on;
  s.reindex();
  return s;
}

/// Vectors, encoder and knowledge base of the tiny world (the encoder refers to `vectors`, so a
/// World is neither copied nor moved).
struct TinyKnowledge {
  text::VectorTable vectors = tiny_vectors();
  text::SentenceEncoder enc{vectors};
  text::KnowledgeBase kb = tiny_kb();
  TinyKnowledge() = default;
  TinyKnowledge(const TinyKnowledge&) = delete;
  TinyKnowledge& operator=(const TinyKnowledge&) = delete;
};

}  // namespace csg::test
