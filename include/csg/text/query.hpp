#pragma once
/// @file text/query.hpp
/// What a localization request becomes before it reaches a scorer: the thing asked for, the
/// category that stands in for it (if one truly does), and its commonsense — texts and the rooms
/// and receptacles where it usually is (docs/method.md §2).

#include <string>
#include <vector>

#include "csg/text/match_kind.hpp"

namespace csg {

/// A name with a weight in (0, 1]: a room kind or a receptacle category of a target's lists,
/// the most typical weighing most (docs/method.md §2.4).
struct WeightedName {
  std::string name;
  float weight = 1.0f;
  bool operator==(const WeightedName&) const = default;
};

/// A target as the model sees it: its own name, the category that stands in for it, its
/// location / usage texts (possibly refined by a free-form request: text/target.hpp,
/// llm/target.hpp) and its room and receptacle lists.
struct TargetQuery {
  std::string request;   ///< what the user asked ("the cup I left in the living room"), or the category
  std::string category;  ///< the knowledge-base key that stands in for the thing (relation same or kind_of),
                         ///< else the thing's own normalised name
  std::string name;      ///< the thing's own normalised name ("duct tape"); x_cat encodes it (empty: `category`)
  std::string location;  ///< location text (the KB's, refined by hints)
  std::string usage;     ///< usage text
  std::vector<std::string> room_hints;                             ///< canonical room types named by the request
  text::MatchKind matched_by = text::MatchKind::unknown;           ///< how the category was found
  text::CategoryRelation relation = text::CategoryRelation::none;  ///< what the matched category is to the thing
  double confidence = 0;        ///< 1 for a name or alias, the similarity otherwise (text/resolver.hpp)
  bool low_confidence = false;  ///< the match is a guess (confidence below the resolver's bar)
  std::string matched;          ///< the words of the request that matched ("cabinet" of "bottom cabinet")
  std::string entry;            ///< the knowledge-base key matched, whatever the relation (empty: none)
  std::string sense;            ///< the WordNet sense used, if any ("ramekin.n.02")
  bool known = false;           ///< a knowledge-base category stands in for the thing (relation same or kind_of)
  bool described = false;       ///< the thing has texts of its own: a category near it, a WordNet gloss or known words
  std::vector<WeightedName> rooms;        ///< room kinds (csg/room_kind.hpp) where it usually is
  std::vector<WeightedName> receptacles;  ///< knowledge-base keys of what it usually rests on / in
  bool operator==(const TargetQuery&) const = default;
};

}  // namespace csg
