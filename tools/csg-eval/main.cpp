// csg-eval links: the link-prediction evaluation of paper Table I (method.md §7). Every method
// scores the stationary items of each test scene for each movable object; metrics against the
// Eq. (1) ground truth per dataset and group, as a Markdown table (stdout) and a JSON file.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "common/batch.hpp"
#include "common/data_path.hpp"
#include "common/tool.hpp"
#include "csg/error.hpp"
#include "csg/eval/links.hpp"
#include "csg/io/atomic_file.hpp"
#include "csg/io/load.hpp"
#include "csg/pipeline/csgtl.hpp"
#include "csg/pipeline/statistical.hpp"

namespace fs = std::filesystem;
using namespace csg;

namespace {

/// An inclusive range of iTHOR room numbers within their type (FloorPlan 226 -> 26).
struct RoomRange {
  int first = 1, last = 30;
  bool all = false;
};

RoomRange parse_range(const std::string& s, const char* option) {
  RoomRange r;
  if (s == "all") {
    r.all = true;
    return r;
  }
  int a = 0, b = 0;
  char dash = 0, extra = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%c", &a, &dash, &b, &extra) != 3 || dash != '-' || a < 1 || b > 99 || a > b)
    throw Error(ErrorCode::usage, "", option, "expected FIRST-LAST with 1 <= FIRST <= LAST <= 99, or 'all'; got '" + s + "'");
  r.first = a;
  r.last = b;
  return r;
}

/// FloorPlan number of an iTHOR scene id, or -1.
int floorplan_number(const std::string& id) {
  constexpr std::string_view prefix = "FloorPlan";
  if (!id.starts_with(prefix) || id.size() == prefix.size() || id.size() > prefix.size() + 4) return -1;
  int n = 0;
  for (std::size_t i = prefix.size(); i < id.size(); ++i) {
    if (id[i] < '0' || id[i] > '9') return -1;
    n = n * 10 + (id[i] - '0');
  }
  return n;
}

/// Scenes of iTHOR rooms outside the range are dropped; every other scene is kept.
bool in_range(const Scene& s, const RoomRange& r) {
  const int n = floorplan_number(s.id);
  if (r.all || n < 0) return true;
  const int k = n % 100;
  return k >= r.first && k <= r.last;
}

std::vector<Scene> load_all(const std::vector<std::string>& inputs, const io::LoadOptions& load, const RoomRange& range,
                            const char* option) {
  std::vector<std::string> files;
  for (const std::string& in : inputs)
    for (std::string& f : tools::expand_inputs_noted("csg-eval", in)) files.push_back(std::move(f));
  if (files.empty()) throw Error(ErrorCode::usage, inputs.empty() ? "" : inputs.front(), option, "no scene files found");
  io::SceneLoader loader(load);
  std::vector<Scene> scenes;
  for (const std::string& f : files)
    for (Scene& s : loader.load(f))
      if (in_range(s, range)) scenes.push_back(std::move(s));
  return scenes;
}

/// Forwards to a scorer and adds up the wall time spent in it (for the timing lines on stderr).
class TimedScorer final : public ItemScorer {
 public:
  explicit TimedScorer(std::unique_ptr<ItemScorer> inner) : inner_(std::move(inner)) {}
  std::string name() const override { return inner_->name(); }
  std::vector<double> score(const Scene& scene, const SceneGraph& graph, const TargetQuery& t) const override {
    const auto t0 = std::chrono::steady_clock::now();
    auto r = inner_->score(scene, graph, t);
    add(t0, 1);
    return r;
  }
  std::vector<std::vector<double>> score_many(const Scene& scene, const SceneGraph& graph,
                                              const std::vector<TargetQuery>& targets) const override {
    const auto t0 = std::chrono::steady_clock::now();
    auto r = inner_->score_many(scene, graph, targets);
    add(t0, targets.size());
    return r;
  }
  double seconds() const noexcept { return static_cast<double>(ns_.load()) * 1e-9; }
  std::size_t graphs() const noexcept { return graphs_.load(); }

 private:
  void add(std::chrono::steady_clock::time_point t0, std::size_t n) const {
    ns_ += static_cast<std::uint64_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0).count());
    graphs_ += n;
  }
  std::unique_ptr<ItemScorer> inner_;
  mutable std::atomic<std::uint64_t> ns_{0};
  mutable std::atomic<std::size_t> graphs_{0};
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Evaluates link prediction (paper Table I): statistical baselines and CSG-TL against Eq. 1.", "csg-eval"};
  tools::CommonOptions common;
  tools::add_common_options(app, common, /*batch=*/true);
  app.require_subcommand(1);
  app.fallthrough();

  std::vector<std::string> train, tests, knowledge;
  std::string train_rooms = "1-20", test_rooms = "26-30", cooccurrence, save_cooccurrence, receptacles;
  std::string model_path, nocs_path, vectors, json_out, metric = "center-3d", unseen_arg = "marginal";
  double threshold = eval::kLinkThreshold;
  EdgeRuleOptions rule;
  bool no_nearest = false;
  io::LoadOptions load;

  auto* links = app.add_subcommand("links", "link-prediction metrics per method, dataset and room type");
  links->add_option("--test", tests, "test scenes as [NAME=]PATH (file or folder; repeat for several datasets)")
      ->required();
  links->add_option("--test-rooms", test_rooms, "iTHOR rooms kept from --test: FIRST-LAST within each room type, or all")
      ->capture_default_str();
  links->add_option("--train", train, "training scenes for the co-occurrence counts (files or folders)");
  links->add_option("--train-rooms", train_rooms, "iTHOR rooms kept from --train: FIRST-LAST, or all")
      ->capture_default_str();
  links->add_option("--cooccurrence", cooccurrence, "read the co-occurrence counts (csg-cooccurrence JSON) instead of --train");
  links->add_option("--save-cooccurrence", save_cooccurrence, "write the counts made from --train to this file");
  links->add_option("--unseen", unseen_arg, "score of a pair unseen in training: marginal or zero")
      ->check(CLI::IsMember({"marginal", "zero"}))
      ->capture_default_str();
  links->add_option("--receptacles", receptacles, "ProcTHOR receptacles.json: adds the receptacle-prior method");
  links->add_option("--model", model_path, "CSG-TL weights: adds the csg-tl method");
  links->add_option("--model-nocs", nocs_path, "no-commonsense CSG-TL weights: adds the csg-tl-nocs method");
  links->add_option("--vectors", vectors, "word vectors of the models (default: the shipped ones)");
  links->add_option("--knowledge", knowledge, "knowledge-base files, merged in order (default: the shipped ones)");
  std::string wordnet;
  links->add_option("--wordnet", wordnet,
                    "WordNet 3.0 database folder, or none (default: $CSG_WORDNET_DIR, else /usr/share/wordnet if installed)");
  links->add_option("--asset-db", load.asset_db, "ProcTHOR asset-database.json (default: found next to or above the house)");
  links->add_option("--d-thre", rule.d_thre, "Eq. 1 distance threshold in metres")->capture_default_str();
  links->add_option("--metric", metric, "Eq. 1 distance: center-3d, center-floor or box-gap")->capture_default_str();
  links->add_flag("--no-nearest", no_nearest, "disable Eq. 1's nearest-item fallback (clause 3)");
  links->add_option("--threshold", threshold, "likelihood at which a link is predicted (the paper's 0.5)")
      ->capture_default_str();
  links->add_option("--json", json_out, "write the results (csg-eval-links JSON) to this file");

  return tools::run_tool(app, argc, argv, common, [&]() -> int {
    if (!parse_distance_metric(metric, rule.metric)) throw Error(ErrorCode::usage, "", "--metric", "unknown metric '" + metric + "'");
    if (!(rule.d_thre > 0.0 && rule.d_thre < 1000.0)) throw Error(ErrorCode::usage, "", "--d-thre", "must be in (0, 1000) m");
    if (!(threshold > 0.0 && threshold <= 1.0)) throw Error(ErrorCode::usage, "", "--threshold", "must be in (0, 1]");
    rule.nearest_fallback = !no_nearest;
    Unseen unseen = Unseen::marginal;
    parse_unseen(unseen_arg, unseen);
    const RoomRange train_range = parse_range(train_rooms, "--train-rooms");
    const RoomRange test_range = parse_range(test_rooms, "--test-rooms");
    if (!train.empty() && !cooccurrence.empty())
      throw Error(ErrorCode::usage, "", "--cooccurrence", "give either --train or --cooccurrence, not both");
    if (!save_cooccurrence.empty() && train.empty())
      throw Error(ErrorCode::usage, "", "--save-cooccurrence", "needs --train SCENES to count on");
    if (train.empty() && cooccurrence.empty() && receptacles.empty() && model_path.empty() && nocs_path.empty())
      throw Error(ErrorCode::usage, "", "--train",
                  "no method: pass --train SCENES or --cooccurrence FILE (statistical), --receptacles FILE, --model "
                  "or --model-nocs");

    // Test datasets first, so that a bad --test fails before any training work.
    std::vector<eval::LinkDataset> datasets;
    for (const std::string& spec : tests) {
      eval::LinkDataset ds;
      std::string path = spec;
      if (const auto eq = spec.find('='); eq != std::string::npos && eq > 0) {
        ds.name = spec.substr(0, eq);
        path = spec.substr(eq + 1);
      } else {
        fs::path p(spec);
        if (p.filename().empty()) p = p.parent_path();
        ds.name = p.stem().string();
      }
      for (const eval::LinkDataset& other : datasets)
        if (other.name == ds.name)
          throw Error(ErrorCode::usage, spec, "--test", "two test datasets are called '" + ds.name + "'; name them NAME=PATH");
      ds.scenes = load_all({path}, load, test_range, "--test");
      if (ds.scenes.empty()) throw Error(ErrorCode::usage, path, "--test", "no scene left after --test-rooms " + test_rooms);
      std::cerr << "csg-eval: test '" << ds.name << "': " << ds.scenes.size() << " scenes\n";
      datasets.push_back(std::move(ds));
    }

    std::vector<std::unique_ptr<TimedScorer>> scorers;
    if (!train.empty()) {
      const std::vector<Scene> scenes = load_all(train, load, train_range, "--train");
      for (const eval::LinkDataset& ds : datasets)
        for (const Scene& t : ds.scenes)
          for (const Scene& s : scenes)
            if (s.id == t.id && s.source == t.source)
              throw Error(ErrorCode::usage, s.id, "--train",
                          "scene is in both the training set and test set '" + ds.name + "'");
      CooccurrenceTable table;
      for (const Scene& s : scenes) table.add_scene(s, rule, load.limits);
      std::cerr << "csg-eval: co-occurrence counted on " << scenes.size() << " training scenes\n";
      if (!save_cooccurrence.empty()) table.save(save_cooccurrence);
      scorers.push_back(std::make_unique<TimedScorer>(std::make_unique<StatisticalScorer>(std::move(table), unseen)));
    } else if (!cooccurrence.empty()) {
      scorers.push_back(std::make_unique<TimedScorer>(
          std::make_unique<StatisticalScorer>(CooccurrenceTable::load(cooccurrence, load.limits), unseen)));
    }
    if (!receptacles.empty())
      scorers.push_back(std::make_unique<TimedScorer>(
          std::make_unique<StatisticalScorer>(ReceptaclePrior::load(receptacles, load.limits))));

    std::shared_ptr<const Knowledge> kb;
    if (!model_path.empty() || !nocs_path.empty()) {
      auto shipped = [](const char* rel, const char* option) {
        std::string p = tools::default_data_path(rel);
        if (p.empty()) throw Error(ErrorCode::io, rel, option, std::string("not found in the shipped data; pass ") + option);
        return p;
      };
      if (vectors.empty()) vectors = shipped("vectors/glove-wink-100d-q8.csgv", "--vectors");
      if (knowledge.empty())
        knowledge = {shipped("knowledge/categories.json", "--knowledge"), shipped("knowledge/pairs.json", "--knowledge")};
      kb = Knowledge::load(vectors, knowledge, load.limits, tools::wordnet_dir(wordnet));
      if (!nocs_path.empty())
        scorers.push_back(std::make_unique<TimedScorer>(CsgTlScorer::load(kb, nocs_path, "csg-tl-nocs", load.limits)));
      if (!model_path.empty())
        scorers.push_back(std::make_unique<TimedScorer>(CsgTlScorer::load(kb, model_path, "csg-tl", load.limits)));
    }

    eval::LinkEvalOptions opts;
    opts.edges = rule;
    opts.threshold = threshold;
    opts.threads = common.threads;
    opts.limits = load.limits;
    if (kb)
      opts.query = [kb](const Scene&, const Object& o) { return category_target(o.category, *kb->resolver); };
    std::vector<const ItemScorer*> raw;
    for (const auto& s : scorers) raw.push_back(s.get());
    const eval::LinkEvaluation ev = eval::evaluate_links(datasets, raw, opts);

    if (!json_out.empty()) io::write_file_atomic(json_out, ev.to_json().dump(1) + "\n");
    std::cout << ev.to_markdown();
    for (const auto& s : scorers) {
      char line[200];
      std::snprintf(line, sizeof line, "csg-eval: %s: %zu graphs scored in %.3f s (%.1f us per graph, summed over threads)\n",
                    s->name().c_str(), s->graphs(), s->seconds(),
                    s->graphs() ? 1e6 * s->seconds() / static_cast<double>(s->graphs()) : 0.0);
      std::cerr << line;
    }
    return 0;
  });
}
