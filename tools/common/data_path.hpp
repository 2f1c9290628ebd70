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

}  // namespace csg::tools
