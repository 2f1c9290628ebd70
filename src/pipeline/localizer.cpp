#include "csg/localizer.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <future>

#include "csg/edge_rule.hpp"
#include "csg/error.hpp"
#include "csg/pipeline/csgtl.hpp"
#include "csg/text/bundle.hpp"
#include "csg/text/target.hpp"
#include "csg/text/wordnet.hpp"

namespace csg {

struct Localizer::Cached {
  TargetQuery target;
  std::vector<double> p;
};

namespace {

// Every field a scorer may read: two queries equal here get the same likelihoods.
bool same_query(const TargetQuery& a, const TargetQuery& b) noexcept { return a == b; }

}  // namespace

LocalizerFiles LocalizerFiles::in_share(const std::string& share_dir) {
  LocalizerFiles f;
  const std::string d = share_dir.empty() ? std::string(".") : share_dir;
  f.model = d + "/" + shipped_files::kModel;
  f.vectors = d + "/" + shipped_files::kVectors;
  f.knowledge = {d + "/" + shipped_files::kCategories, d + "/" + shipped_files::kPairs};
  std::error_code ec;
  for (const std::string* p : {&f.model, &f.vectors, &f.knowledge[0], &f.knowledge[1]})
    if (!std::filesystem::is_regular_file(*p, ec))
      throw Error(
          ErrorCode::io, *p, "", "not found in the share folder '" + d + "' (is libcsg's data installed there?)");
  f.wordnet = text::locate_wordnet({}, {d}).value_or("");
  return f;
}

Localizer::Localizer(std::shared_ptr<const ItemScorer> scorer, std::shared_ptr<const text::KnowledgeBundle> knowledge,
    LocalizeOptions options, Limits limits)
    : scorer_(std::move(scorer)), knowledge_(std::move(knowledge)), opts_(std::move(options)), limits_(limits) {
  if (!scorer_) throw Error(ErrorCode::usage, "", "scorer", "a Localizer needs a scorer");
}

Localizer::~Localizer() = default;
Localizer::Localizer(Localizer&&) noexcept = default;
Localizer& Localizer::operator=(Localizer&&) noexcept = default;

Localizer Localizer::load(const LocalizerFiles& files, const Limits& limits) {
  // The weights need no knowledge: read them on a second thread while the knowledge loads (the
  // two are most of a tool's start-up). An error of the knowledge is reported first, as before.
  auto weights = std::async(std::launch::async, [&] { return CsgTlScorer::read_weights(files.model, limits); });
  std::shared_ptr<const text::KnowledgeBundle> kn =
      text::KnowledgeBundle::load(files.vectors, files.knowledge, limits, files.wordnet);
  std::shared_ptr<const ItemScorer> scorer = CsgTlScorer::load(kn, weights.get(), files.model_name, limits);
  return Localizer(std::move(scorer), std::move(kn), LocalizeOptions{}, limits);
}

Localizer Localizer::load(const std::string& share_dir, const Limits& limits) {
  return load(LocalizerFiles::in_share(share_dir), limits);
}

Localizer Localizer::fork() const { return Localizer(scorer_, knowledge_, opts_, limits_); }

void Localizer::prepare(Scene scene) {
  nav::OccupancyGrid grid = nav::OccupancyGrid::from_scene(scene, opts_.grid, scene.id);
  prepare(std::move(scene), std::move(grid));
}

void Localizer::prepare(Scene scene, nav::OccupancyGrid grid) {
  session_.reset();
  prepared_.reset();
  scene_ = std::make_shared<Scene>(std::move(scene));
  scene_->reindex();
  prepared_ = std::make_unique<PreparedScene>(PreparedScene::make(scene_, std::move(grid), opts_, limits_));
  checked_ids_.clear();
  mark_checked();
  cache_.clear();
  session_ = scorer_->prepare(scene_, prepared_->scoring_graph(*scorer_));
  ++version_;
}

void Localizer::rebuild_graph(bool scores_change) {
  if (!scores_change) {
    // Only known movable nodes were added and the scorer does not read them: its graph, the
    // stationary part, stays as it is (the session refers to it), and so do the likelihoods.
    prepared_->graph = build_graph_with_known(*scene_, opts_.edges, limits_);
    return;
  }
  session_.reset();
  prepared_->rebuild_graph(opts_.edges, limits_);
  mark_checked();
  cache_.clear();
  session_ = scorer_->prepare(scene_, prepared_->scoring_graph(*scorer_));
  ++version_;
}

// Node order may change when the graph is rebuilt: the checked items are kept by id.
void Localizer::mark_checked() {
  const auto& nodes = prepared_->graph.nodes();
  checked_.assign(prepared_->graph.num_stationary(), 0);
  for (std::size_t i = 0; i < checked_.size(); ++i)
    if (std::find(checked_ids_.begin(), checked_ids_.end(), nodes[i].id) != checked_ids_.end()) checked_[i] = 1;
}

const PreparedScene& Localizer::scene() const {
  if (!prepared_) throw Error(ErrorCode::usage, "", "scene", "Localizer::prepare() was not called");
  return *prepared_;
}

TargetQuery Localizer::resolve(std::string_view request) const {
  if (!knowledge_ || !knowledge_->resolver)
    throw Error(ErrorCode::usage, "", "knowledge", "this Localizer has no knowledge base to resolve requests with");
  return text::resolve_target(request, *knowledge_->resolver);
}

const Localizer::Cached* Localizer::find_cached(const TargetQuery& target) const {
  for (const auto& c : cache_)
    if (same_query(c->target, target)) return c.get();
  return nullptr;
}

const Localizer::Cached& Localizer::add_cached(TargetQuery target, std::vector<double> p) {
  ++scorer_calls_;
  if (p.size() != prepared_->graph.num_stationary())
    throw Error(ErrorCode::invalid, scene_->id, "scores",
        "scorer '" + scorer_->name() + "' returned " + std::to_string(p.size()) + " scores for " +
            std::to_string(prepared_->graph.num_stationary()) + " items");
  auto c = std::make_unique<Cached>();
  c->target = std::move(target);
  c->p = std::move(p);
  cache_.push_back(std::move(c));
  return *cache_.back();
}

const Localizer::Cached& Localizer::score_cached(const TargetQuery& target) {
  scene();  // throws before prepare()
  if (const Cached* c = find_cached(target)) return *c;
  std::vector<double> p;
  session_->score(target, p);
  return add_cached(target, std::move(p));
}

void Localizer::score_targets(std::span<const TargetQuery> targets) {
  scene();  // throws before prepare()
  if (!scorer_->shares_scene_work()) return;
  std::vector<TargetQuery> todo;
  for (const TargetQuery& t : targets)
    if (!find_cached(t) &&
        std::none_of(todo.begin(), todo.end(), [&](const TargetQuery& q) { return same_query(q, t); }))
      todo.push_back(t);
  if (todo.size() < 2) return;
  std::vector<std::vector<double>> scores = scorer_->score_many(*scene_, prepared_->scoring_graph(*scorer_), todo);
  if (scores.size() != todo.size())
    throw Error(ErrorCode::invalid, scene_->id, "scores",
        "scorer '" + scorer_->name() + "' returned " + std::to_string(scores.size()) + " score lists for " +
            std::to_string(todo.size()) + " targets");
  for (std::size_t k = 0; k < todo.size(); ++k) (void)add_cached(std::move(todo[k]), std::move(scores[k]));
}

std::span<const double> Localizer::likelihoods(const TargetQuery& target) { return score_cached(target).p; }

LocalizeResult Localizer::localize(const TargetQuery& target, const std::optional<Vec2>& robot) {
  const Cached& c = score_cached(target);
  if (std::none_of(checked_.begin(), checked_.end(), [](std::uint8_t f) { return f != 0; }))
    return localize_scored(*prepared_, c.p, target, robot, opts_);
  work_.assign(c.p.begin(), c.p.end());
  for (std::size_t i = 0; i < work_.size(); ++i)
    if (checked_[i]) work_[i] = 0.0;
  return localize_scored(*prepared_, work_, target, robot, opts_);
}

LocalizeResult Localizer::localize(std::string_view request, const std::optional<Vec2>& robot) {
  return localize(resolve(request), robot);
}

namespace {

bool finite3(const Vec3& v) noexcept { return v.allFinite(); }

// Checks one observed object before anything is changed; errors name the field.
void check_observed(const Object& o, std::size_t k, const Scene& scene) {
  const std::string at = "observations.objects[" + std::to_string(k) + "]";
  if (o.category.empty())
    throw Error(ErrorCode::invalid, scene.id, at + ".category", "an observed object needs a category");
  if (o.id.empty() && o.role == Role::stationary)
    throw Error(ErrorCode::invalid, scene.id, at + ".id", "an observed stationary item needs an id");
  if (!finite3(o.position))
    throw Error(ErrorCode::invalid, scene.id, at + ".position", "coordinate is NaN or infinite");
  if (!finite3(o.box.center))
    throw Error(ErrorCode::invalid, scene.id, at + ".box.center", "coordinate is NaN or infinite");
  if (!finite3(o.box.size) || (o.box.size.array() < 0).any())
    throw Error(ErrorCode::invalid, scene.id, at + ".box.size", "sizes must be finite and >= 0");
  if (o.yaw && !std::isfinite(*o.yaw)) throw Error(ErrorCode::invalid, scene.id, at + ".yaw", "yaw is not finite");
  if (o.parent.empty() != (o.relation == Relation::none))
    throw Error(ErrorCode::invalid, scene.id, at + ".relation",
        "relation must be 'on' or 'in' when a parent is given, and absent otherwise");
  // A parent the scene lacks is kept as given (the search loop may see an apple before its bowl):
  // the receptacle clause ignores it until the parent is known.
  if (!o.parent.empty() && o.parent == o.id)
    throw Error(ErrorCode::invalid, scene.id, at + ".parent", "an object cannot be its own parent");
}

// A fresh id for an observed object given without one: "<category>#seen<k>", unused in the scene.
std::string fresh_id(const Scene& scene, const std::string& category) {
  for (std::size_t k = 1;; ++k) {
    std::string id = category + "#seen" + std::to_string(k);
    if (!scene.has_object(id)) return id;
  }
}

}  // namespace

void Localizer::update(const Observations& seen) {
  scene();  // throws before prepare()
  for (std::size_t k = 0; k < seen.objects.size(); ++k) check_observed(seen.objects[k], k, *scene_);
  bool stationary_added = false, known_added = false;
  for (const Object& obs : seen.objects) {
    if (!obs.id.empty()) {
      if (Object* have = scene_->find_object(obs.id)) {
        // Already in the scene: a movable object becomes known; anything else stays as it is.
        if (have->role == Role::movable && !have->known) {
          have->known = true;
          known_added = true;
        }
        continue;
      }
    }
    Object o = obs;
    if (o.id.empty()) o.id = fresh_id(*scene_, o.category);
    // A point detection (no box given): the box is its position.
    if (o.box.size.isZero() && o.box.center.isZero()) o.box.center = o.position;
    if (o.role == Role::movable) {
      o.known = true;
      known_added = true;
    } else {
      o.known = false;
      stationary_added = true;
    }
    scene_->objects.push_back(std::move(o));
    scene_->reindex();
  }
  if (stationary_added || known_added) rebuild_graph(stationary_added || scorer_->reads_known_nodes());
  for (const std::string& id : seen.checked)
    if (std::find(checked_ids_.begin(), checked_ids_.end(), id) == checked_ids_.end()) checked_ids_.push_back(id);
  if (!seen.checked.empty()) mark_checked();
}

}  // namespace csg
