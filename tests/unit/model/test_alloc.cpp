// The hot path allocates nothing after warm-up: a counting global operator new (and, on glibc
// without sanitizers, a counting malloc, because Eigen's GEMM blocking buffers use malloc). Covers
// the model's forward passes and csg::Localizer's likelihoods on a prepared scene.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <new>
#include <string>

#include "csg/localizer.hpp"
#include "csg/model/model.hpp"
#include "csg/model/weights_file.hpp"

// The replacement operator new / delete pair below is malloc / free on purpose; GCC cannot see
// that both halves are replaced together.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

namespace {
std::atomic<long> g_allocs{0};
std::atomic<bool> g_counting{false};
void* g_where[16];  // callers of the first allocations, for the failure message
void note(void* where) {
  const long k = g_allocs.fetch_add(1, std::memory_order_relaxed);
  if (k < 16) g_where[k] = where;
}
}  // namespace

// Clang links its sanitizer runtimes statically, each with its own operator new, so the counting
// one cannot replace it there (a duplicate definition at link time); those builds skip the tests.
#if defined(__clang__) && defined(CSG_SANITIZED)
#define CSG_NO_NEW_HOOK 1
#else
void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) note(__builtin_return_address(0));
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif

#if defined(__GLIBC__) && !defined(CSG_SANITIZED) && !defined(CSG_NO_MALLOC_HOOK)
#define CSG_COUNT_MALLOC 1
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* malloc(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_counting = false;  // the caller lookup below must not recurse
    note(__builtin_return_address(0));
    g_counting = true;
  }
  return __libc_malloc(n);
}
#endif

namespace {

using namespace csg::model;

TEST(ModelAlloc, HotPathDoesNotAllocateAfterWarmUp) {
#ifdef CSG_NO_NEW_HOOK
  GTEST_SKIP() << "operator new cannot be counted under Clang's sanitizer runtimes; the Release build runs this";
#endif
  ModelConfig c;
  c.node_features = 300;
  c.edge_text_features = 200;
  c.edge_numeric_features = 2;
  // The paper's model, and one with every option beyond it (the shipped kind).
  for (int variant = 0; variant < 4; ++variant) {
    const TargetFlow flow = variant % 2 ? TargetFlow::both_ways : TargetFlow::into_target;
    c.flow = flow;
    if (variant >= 2) {
      c.node_attributes = 11;
      c.pair_priors = 6;
      c.prior_use = kPriorTargetEdge | kPriorHead | kPriorLogit;
      c.bilinear_rank = 32;
    }
    Model m(c);
    m.init_random(1);
    RandomGraphOptions o;
    o.num_nodes = 200;
    o.table_rows = 40;
    const GraphInput big = random_graph_input(c, o, 1);
    o.num_nodes = 50;
    const GraphInput mid = random_graph_input(c, o, 2);
    const TargetInput tmid = target_input(mid);
    Workspace<float> ws;
    m.forward(big, ws);  // warm-up at the largest size
    SceneCache<float> cache;
    if (flow == TargetFlow::into_target) {
      m.prepare_scene(mid, cache);
      m.forward_target(cache, tmid, ws);
    }
    g_allocs = 0;
    g_counting = true;
    float sink = 0;
    for (int rep = 0; rep < 3; ++rep) {
      sink += m.forward(mid, ws)[0];
      sink += m.forward(big, ws)[0];
      if (flow == TargetFlow::into_target) sink += m.forward_target(cache, tmid, ws)[0];
    }
    g_counting = false;
    std::string where;
    for (long k = 0; k < std::min(g_allocs.load(), 16L); ++k) {
      char buf[32];
      std::snprintf(buf, sizeof buf, " %lx",
          static_cast<unsigned long>(reinterpret_cast<char*>(g_where[k]) - reinterpret_cast<char*>(&note)));
      where += buf;
    }
    EXPECT_EQ(g_allocs.load(), 0) << "flow " << to_string(flow) << ", variant " << variant << " (sink " << sink
                                  << "), callers:" << where;
  }
#ifndef CSG_COUNT_MALLOC
  GTEST_LOG_(INFO) << "malloc not counted in this build (sanitizer or non-glibc); operator new only";
#endif
}

}  // namespace

// A robot's repeated localizations of one target on a prepared scene: the link likelihoods come
// from the Localizer's cache, so after the first call the model side allocates nothing.
TEST(ModelAlloc, LocalizerLikelihoodsDoNotAllocateAfterWarmUp) {
#ifdef CSG_NO_NEW_HOOK
  GTEST_SKIP() << "operator new cannot be counted under Clang's sanitizer runtimes; the Release build runs this";
#endif
  const std::string share = std::string(CSG_SOURCE_DIR) + "/data";
  if (!std::filesystem::exists(share + "/models/csg-tl.csgm")) GTEST_SKIP() << "no shipped model";
  csg::LocalizerFiles files = csg::LocalizerFiles::in_share(share);
  files.wordnet.clear();
  csg::Localizer loc = csg::Localizer::load(files);
  csg::Scene s;
  s.id = "alloc";
  s.rooms.push_back({"room", "kitchen", {{0, 0}, {4, 0}, {4, 3}, {0, 3}}});
  auto add = [&](const char* id, const char* cat, double x, double y) {
    csg::Object o;
    o.id = id;
    o.category = cat;
    o.role = csg::Role::stationary;
    o.box = csg::Box{csg::Vec3(x, y, 0.45), csg::Vec3(0.6, 0.6, 0.9)};
    o.position = o.box.center;
    s.objects.push_back(o);
  };
  add("counter", "CounterTop", 0.5, 1.5);
  add("sofa", "Sofa", 3.5, 1.5);
  add("table", "DiningTable", 2.0, 0.6);
  s.reindex();
  loc.prepare(s);
  const csg::TargetQuery mug = loc.resolve("mug"), remote = loc.resolve("remote control");
  const double warm = loc.likelihoods(mug)[0] + loc.likelihoods(remote)[0];  // warm-up: one model pass each
  ASSERT_EQ(loc.scorer_calls(), 2u);
  g_allocs = 0;
  g_counting = true;
  double sink = warm;
  for (int rep = 0; rep < 3; ++rep) {
    sink += loc.likelihoods(mug)[1];
    sink += loc.likelihoods(remote)[2];
  }
  g_counting = false;
  EXPECT_EQ(g_allocs.load(), 0) << "sink " << sink;
  EXPECT_EQ(loc.scorer_calls(), 2u);
}
