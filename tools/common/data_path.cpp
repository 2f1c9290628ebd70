#include "common/data_path.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "csg/text/wordnet.hpp"

namespace fs = std::filesystem;

#ifndef CSG_SOURCE_DATA_DIR
#define CSG_SOURCE_DATA_DIR ""
#endif
#ifndef CSG_INSTALL_DATA_DIR
#define CSG_INSTALL_DATA_DIR ""
#endif

namespace csg::tools {

std::vector<std::string> data_search_dirs() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("CSG_SHARE_DIR"); env != nullptr && *env != '\0') dirs.emplace_back(env);
  if (*CSG_SOURCE_DATA_DIR != '\0') dirs.emplace_back(CSG_SOURCE_DATA_DIR);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);  // Linux; elsewhere this step is skipped
  if (!ec && exe.has_parent_path()) dirs.push_back((exe.parent_path().parent_path() / "share" / "csg").string());
  if (*CSG_INSTALL_DATA_DIR != '\0') dirs.emplace_back(CSG_INSTALL_DATA_DIR);
  return dirs;
}

std::string default_data_path(const std::string& relative) {
  for (const std::string& d : data_search_dirs()) {
    std::error_code ec;
    const fs::path p = fs::path(d) / relative;
    if (fs::is_regular_file(p, ec)) return p.string();
  }
  return {};
}

std::string wordnet_dir(const std::string& option) {
  if (option == "none") return {};
  return text::locate_wordnet(option, data_search_dirs()).value_or("");
}

}  // namespace csg::tools
