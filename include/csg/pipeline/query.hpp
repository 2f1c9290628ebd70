#pragma once
/// @file pipeline/query.hpp
/// What a localization request becomes before it reaches a scorer: the target's category and
/// its commonsense texts.

#include <string>
#include <vector>

#include "csg/text/resolver.hpp"

namespace csg {

/// A target as the model sees it: a category and its location / usage texts, possibly refined
/// by a free-form request (text/target.hpp, llm/target.hpp).
struct TargetQuery {
  std::string request;                  ///< what the user asked ("the cup I left in the living room"), or the category
  std::string category;                 ///< knowledge-base key, or the normalised name when the KB lacks it
  std::string location;                 ///< location text (the KB's, refined by hints)
  std::string usage;                    ///< usage text
  std::vector<std::string> room_hints;  ///< canonical room types named by the request
  text::MatchKind matched_by = text::MatchKind::unknown;  ///< how the category was found
  double confidence = 0;        ///< 1 for a name or alias, the similarity otherwise (text/resolver.hpp)
  bool low_confidence = false;  ///< the match is a guess (confidence below the resolver's bar)
  std::string matched;          ///< the words of the request that matched ("cabinet" of "bottom cabinet")
  std::string sense;            ///< the WordNet sense used, if any ("ramekin.n.02")
  bool known = false;           ///< a knowledge-base category was found
};

}  // namespace csg
