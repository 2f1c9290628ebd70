#pragma once
/// @file pipeline/query.hpp
/// What a localization request becomes before it reaches a scorer: the target's category and
/// its commonsense texts.

#include <string>
#include <vector>

namespace csg {

/// A target as the model sees it: a category and its location / usage texts, possibly refined
/// by a free-form request (pipeline/target.hpp).
struct TargetQuery {
  std::string request;   ///< what the user asked ("the cup I left in the living room"), or the category
  std::string category;  ///< knowledge-base key, or the normalised name when the KB lacks it
  std::string location;  ///< location text (the KB's, refined by hints)
  std::string usage;     ///< usage text
  std::vector<std::string> room_hints;  ///< canonical room types named by the request
  std::string matched_by;  ///< "category", "alias", "phrase", "embedding", "llm" or "unknown"
  bool known = false;      ///< the category has a KB entry
};

}  // namespace csg
