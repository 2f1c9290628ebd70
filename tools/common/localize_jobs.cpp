#include "common/localize_jobs.hpp"

#include <sstream>

#include "csg/error.hpp"
#include "csg/io/json.hpp"
#include "csg/io/lines.hpp"
#include "csg/io/load.hpp"

namespace csg::io {

bool is_localize_job_list(const std::string& path, const Limits& limits) {
  LineReader in(path, limits);
  std::string line;
  for (int tried = 0; tried < 16 && in.next(line);) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    ++tried;
    json j;
    if (try_parse_json(line, path, limits, j)) continue;  // a broken line decides nothing
    return j.is_object() && j.contains("scene") && detect_document(j) == nullptr;
  }
  return false;
}

std::vector<LocalizeJob> read_localize_jobs(const std::string& path, const std::vector<std::string>& default_targets,
    const std::optional<Vec2>& default_robot) {
  std::istringstream in(read_file(path));
  std::vector<LocalizeJob> jobs;
  std::string line;
  const std::string dir = path.find('/') == std::string::npos ? "." : path.substr(0, path.find_last_of('/'));
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string field = "line " + std::to_string(n);
    const nlohmann::json j = parse_json(line, path);
    if (!j.is_object() || !j.contains("scene") || !j["scene"].is_string())
      throw Error(ErrorCode::parse, path, field + ".scene", "expected an object with a string \"scene\"");
    LocalizeJob job;
    job.scene = j["scene"].get<std::string>();
    if (!job.scene.starts_with('/')) job.scene = dir + "/" + job.scene;
    if (j.contains("targets")) {
      if (!j["targets"].is_array())
        throw Error(ErrorCode::parse, path, field + ".targets", "expected an array of strings");
      for (std::size_t k = 0; k < j["targets"].size(); ++k) {
        if (!j["targets"][k].is_string())
          throw Error(ErrorCode::parse, path, field + ".targets[" + std::to_string(k) + "]", "expected a string");
        job.targets.push_back(j["targets"][k].get<std::string>());
      }
    } else {
      job.targets = default_targets;
    }
    job.robot = default_robot;
    if (j.contains("robot")) {
      const auto& r = j["robot"];
      if (!r.is_array() || r.size() != 2 || !r[0].is_number() || !r[1].is_number())
        throw Error(ErrorCode::parse, path, field + ".robot", "expected [x, y] in metres");
      job.robot = Vec2(r[0].get<double>(), r[1].get<double>());
    }
    if (job.targets.empty()) throw Error(ErrorCode::usage, path, field + ".targets", "no target (and no --target)");
    jobs.push_back(std::move(job));
  }
  if (jobs.empty()) throw Error(ErrorCode::parse, path, "", "the job list is empty: no {\"scene\": ...} line");
  return jobs;
}

}  // namespace csg::io
