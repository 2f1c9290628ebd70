#include "csg/error.hpp"

#include <utility>

namespace csg {

const char* to_string(ErrorCode code) noexcept {
  switch (code) {
    case ErrorCode::usage: return "usage";
    case ErrorCode::io: return "io";
    case ErrorCode::parse: return "parse";
    case ErrorCode::invalid: return "invalid";
    case ErrorCode::version: return "version";
    case ErrorCode::limit: return "limit";
    case ErrorCode::verify: return "verify";
    case ErrorCode::network: return "network";
    case ErrorCode::unsupported: return "unsupported";
  }
  return "error";
}

namespace {
std::string compose(const std::string& file, const std::string& field, const std::string& problem) {
  std::string msg;
  if (!file.empty()) msg += file + ": ";
  if (!field.empty()) msg += field + ": ";
  msg += problem;
  return msg;
}
}  // namespace

Error::Error(ErrorCode code, std::string file, std::string field, std::string problem)
    : std::runtime_error(compose(file, field, problem)),
      code_(code),
      file_(std::move(file)),
      field_(std::move(field)),
      problem_(std::move(problem)) {}

Error Error::with_file(std::string file) const { return Error(code_, std::move(file), field_, problem_); }

}  // namespace csg
