#include "common/run_files.hpp"

#include <sys/stat.h>

#include <filesystem>
#include <system_error>

#include "csg/error.hpp"

namespace csg::tools {

namespace fs = std::filesystem;

namespace {

bool is_regular(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

bool is_dir(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// Where a write to `path` lands when it does not exist yet: its symbolic links followed, then
// the absolute, normalised path (io::write_file_atomic follows links the same way).
std::string landing(const std::string& path) {
  std::error_code ec;
  fs::path p(path);
  for (int hops = 0; hops < 40 && fs::is_symlink(fs::symlink_status(p, ec)); ++hops) {
    const fs::path next = fs::read_symlink(p, ec);
    if (ec) break;
    p = next.is_absolute() ? next : p.parent_path() / next;
  }
  const fs::path c = fs::weakly_canonical(fs::absolute(p, ec), ec);
  return ec ? p.lexically_normal().string() : c.string();
}

}  // namespace

void RunFiles::add_file(const std::string& path) {
  if (const auto id = io::file_id(path)) inputs_.emplace_back(*id, path);
}

RunFiles& RunFiles::input(const std::string& path) {
  if (path.empty()) return *this;
  if (is_regular(path)) {
    add_file(path);
  } else if (is_dir(path)) {
    // A folder of scenes, a scan folder, WordNet's folder: the files in it, and in the folders
    // one level down (scan folders in a folder of scans).
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(path, ec)) {
      std::error_code tec;
      if (e.is_regular_file(tec)) {
        add_file(e.path().string());
      } else if (e.is_directory(tec)) {
        std::error_code sec;
        for (const auto& f : fs::directory_iterator(e.path(), sec)) {
          std::error_code fec;
          if (f.is_regular_file(fec)) add_file(f.path().string());
        }
      }
    }
  }
  return *this;
}

RunFiles& RunFiles::inputs(const std::vector<std::string>& paths) {
  for (const std::string& p : paths) input(p);
  return *this;
}

RunFiles& RunFiles::output(const std::string& option, const std::string& path) {
  if (!path.empty() && path != "-") outputs_.emplace_back(option, path);
  return *this;
}

void RunFiles::check() const {
  struct Out {
    std::string option, path, key;
    std::optional<io::FileId> id;
  };
  std::vector<Out> outs;
  for (const auto& [option, path] : outputs_) {
    struct stat st {};
    const bool exists = ::stat(path.c_str(), &st) == 0;
    if (exists && !S_ISREG(st.st_mode)) continue;  // a device or FIFO is written as a stream
    Out o{option, path, landing(path), io::file_id(path)};
    if (o.id)
      for (const auto& [id, input] : inputs_)
        if (id == *o.id)
          throw Error(ErrorCode::usage, path, option,
              "is also an input of this run" +
                  (input == path ? std::string() : " ('" + input + "', the same file through a link)") +
                  "; writing it would overwrite the input (choose another output)");
    for (const Out& before : outs)
      if ((o.id && before.id && *o.id == *before.id) || o.key == before.key)
        throw Error(ErrorCode::usage, path, option,
            "is also the output of " + before.option + " ('" + before.path +
                "'); two outputs would overwrite each other (give them different files)");
    outs.push_back(std::move(o));
  }
}

void RunFiles::check_distinct(const std::vector<std::string>& paths, const char* option) {
  std::vector<std::pair<io::FileId, std::string>> seen;
  for (const std::string& p : paths) {
    const auto id = io::file_id(p);
    if (!id) continue;
    for (const auto& [other, name] : seen)
      if (other == *id)
        throw Error(ErrorCode::usage, p, option,
            "is given twice" + (name == p ? std::string() : " (as '" + name + "', the same file through a link)") +
                "; each input is read once");
    seen.emplace_back(*id, p);
  }
}

}  // namespace csg::tools
