#pragma once
// Where the tools find libcsg's shipped data (data/ in the source tree, share/csg when installed).

#include <string>
#include <vector>

namespace csg::tools {

/// The folders searched for shipped data, in order: $CSG_SHARE_DIR (if set), the source tree's
/// data/ folder this build came from, <prefix>/share/csg next to the running executable
/// (a relocated install), and the configured install data folder.
std::vector<std::string> data_search_dirs();

/// The first existing `dir/relative` over data_search_dirs(), e.g.
/// default_data_path("knowledge/categories.json"); empty if none exists.
std::string default_data_path(const std::string& relative);

/// The WordNet database folder for a tool's `--wordnet` option: `option` itself ("none": no
/// WordNet), else $CSG_WORDNET_DIR, else `wordnet/` in data_search_dirs(), /usr/share/wordnet
/// (Debian's wordnet-base) or /usr/local/share/wordnet (text::locate_wordnet); empty when none
/// is installed, in which case the resolver works without WordNet. Error(io) when `option` or
/// $CSG_WORDNET_DIR names a folder without the database.
std::string wordnet_dir(const std::string& option);

}  // namespace csg::tools
