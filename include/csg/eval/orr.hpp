#pragma once
/// @file eval/orr.hpp
/// Housekeep's object-room-receptacle (ORR) protocol (Kant et al., ECCV 2022; their
/// cos_eor/scripts/orm/evaluate_scores.py) through libcsg's scorers (csg-eval orr, docs/eval.md):
/// for every object of a split and every room type of the human votes, the receptacle categories
/// of that room type are ranked by a method's likelihood for the object as target; a receptacle is
/// correct when at least `votes_threshold` of the annotators (6 of 10) called it a place where the
/// object belongs; the score is the mean over (object, room type) pairs with at least one correct
/// receptacle of the average precision (eval/ranking.hpp), with the exact expectation of a
/// uniformly random ranking beside it.
///
/// Each room type becomes one synthetic scene (orr_scene): one room holding one stationary item
/// per receptacle category, so any ItemScorer ranks them exactly as in a real scene.

#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "csg/edge_rule.hpp"
#include "csg/eval/links.hpp"
#include "csg/eval/placements.hpp"
#include "csg/io/json.hpp"
#include "csg/limits.hpp"
#include "csg/pipeline/scorer.hpp"
#include "csg/scene.hpp"

namespace csg::eval {

/// The human votes of Housekeep's ORR study as scripts/housekeep-orm-votes.py writes them
/// (`human/orm_votes_trainval.json` of the public data): per object and per "room|receptacle"
/// pair, how many annotators called the pair correct / misplaced.
struct OrmVotes {
  struct ObjectVotes {
    std::string name;                     ///< "bath_sheet"
    std::string split;                    ///< "train", "val", ...
    std::vector<int> correct, misplaced;  ///< one count per room_receptacles entry
  };
  int annotators = 0;                         ///< votes per pair (10)
  std::vector<std::string> room_receptacles;  ///< "room|receptacle" ("childs_room|bottom_cabinet"), file order
  std::vector<ObjectVotes> objects;           ///< file order

  /// Reads the file. Error(io) when it cannot be read; Error(parse) for a missing field or a wrong
  /// type; Error(invalid) naming the field for an annotator count below 1, a pair that is not
  /// "room|receptacle" or listed twice, vote lists of another length than room_receptacles,
  /// counts outside [0, annotators] or correct + misplaced above annotators, an empty split.
  static OrmVotes load(const std::string& path, const Limits& limits = {});
  static OrmVotes from_json(const io::json& doc, const std::string& file, const Limits& limits = {});

  /// The room types, in order of first appearance in room_receptacles.
  std::vector<std::string> room_types() const;
  /// The receptacles of `room_type` (the text after '|'), in file order, with their indices into
  /// room_receptacles.
  std::vector<std::pair<std::string, std::size_t>> receptacles_of(const std::string& room_type) const;
  /// The splits the objects belong to, sorted.
  std::vector<std::string> splits() const;
};

/// Centre-to-centre spacing (m) of the synthetic layout's grid.
inline constexpr double kOrrSpacing = 2.5;

/// The box size (m: width x, depth y, height z) orr_scene gives a receptacle category: a typical
/// size for each of Housekeep's 35 receptacle categories (bathtub 1.7 × 0.75 × 0.55, fridge
/// 0.8 × 0.75 × 1.8, carpet 2 × 1.4 × 0.02, ...: the table in src/eval/orr.cpp and
/// docs/eval.md), a 0.6 m cube for any other.
Vec3 orr_item_size(std::string_view category);

/// The synthetic scene of one room type: id "orr/<room type>", source "orr", one room (id and
/// type `room_type`) and one stationary item per receptacle (id and category = the receptacle as
/// given, e.g. "bottom_cabinet"), in order, on a grid of ceil(√n) columns kOrrSpacing apart
/// (item k at column k mod c, row k div c; centre (1.25 + 2.5·col, 1.25 + 2.5·row)), each
/// standing on the floor with orr_item_size() (a top_cabinet hangs with its bottom 1.4 m up),
/// openable when io::housekeep_closed_storage() says so. The room is the grid's rectangle
/// [0, 2.5·c] × [0, 2.5·rows]. No movable object, no robot.
Scene orr_scene(const std::string& room_type, const std::vector<std::string>& receptacles);

/// Options of evaluate_orr().
struct OrrOptions {
  std::string split = "val";  ///< the objects of this split; "all" = every object of the file
  int votes_threshold = 6;    ///< correct = at least this many "correct" votes (1..annotators)
  EdgeRuleOptions edges;      ///< Eq. (1) for the synthetic scenes' graphs
  unsigned threads = 1;       ///< worker threads over room types (0 = all cores)
  Limits limits;
  QueryFn query;  ///< how an object name becomes the query (called with a movable Object whose
                  ///< category is the name); empty: plain_query
};

/// One method's (or kRandomMethod's) result over one room type or over all ("all").
struct OrrGroupResult {
  std::string method;
  std::string group;       ///< a room type or "all"
  RankingSummary summary;  ///< cases = (object, room type) pairs with a correct receptacle; ap = their mAP
};

/// What evaluate_orr() returns.
struct OrrEvaluation {
  std::vector<std::string> methods;  ///< the scorers' names
  std::string split;
  int votes_threshold = 6;
  int annotators = 0;
  std::size_t objects = 0;              ///< objects of the split
  std::vector<std::string> room_types;  ///< file order
  /// Per room type (file order), then "all"; within each, the methods in order, then kRandomMethod.
  std::vector<OrrGroupResult> results;

  const OrrGroupResult* find(const std::string& method, const std::string& group) const;
  /// The "csg-eval-orr" v1 document (docs/eval.md).
  nlohmann::ordered_json to_json() const;
  /// A Markdown table of the "all" rows: split, method, objects, pairs, mAP, top-1, top-3.
  std::string to_markdown() const;
};

/// Evaluates every scorer on the ORR protocol. Error(usage) for a split no object has (naming the
/// splits there are), a threshold outside 1..annotators, no method, duplicate names or a method
/// called "random"; Error(invalid) as evaluate_placements() for a scorer's bad output.
OrrEvaluation evaluate_orr(
    const OrmVotes& votes, const std::vector<const ItemScorer*>& scorers, const OrrOptions& opts = {});

}  // namespace csg::eval
