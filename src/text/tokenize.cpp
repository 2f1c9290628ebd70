#include "csg/text/tokenize.hpp"

#include "csg/words.hpp"

namespace csg::text {

// The rule lives in core (csg/words.hpp) so that importers spell categories as the knowledge
// base does; the text component keeps its own names for it.
std::vector<std::string> tokenize(std::string_view text) { return split_words(text); }

std::string normalize_name(std::string_view name) { return words_of(name); }

}  // namespace csg::text
