#pragma once
/// @file error.hpp
/// The one exception type libcsg throws, and the exit codes the tools map it to.
///
/// Every check on input data that can fail at run time throws csg::Error; its message always
/// names the file, the field and the problem, so a user knows what to fix. Programming errors
/// (violated preconditions inside the library) are CSG_ASSERTs, compiled out with NDEBUG.

#include <cassert>
#include <stdexcept>
#include <string>

namespace csg {

/// What kind of failure an Error reports. The numeric value is the tools' exit code
/// (documented in docs/tools.md, "Exit codes").
enum class ErrorCode : int {
  usage = 2,         ///< bad command line
  io = 3,            ///< a file cannot be opened, read or written
  parse = 4,         ///< a file is not well-formed (truncated JSON, wrong type, bad PLY header)
  invalid = 5,       ///< well-formed but wrong content (NaN, duplicate id, missing parent, cycle)
  version = 6,       ///< a file of another format or format version
  limit = 7,         ///< a size limit (nodes, edges, cells, text length) was exceeded
  verify = 8,        ///< a self-check failed (model test cases, hash)
  network = 9,       ///< an HTTP request failed or its reply was unusable
  unsupported = 10,  ///< a feature that this build or input format does not provide
};

/// Returns a short lower-case name of the code ("parse", "invalid", ...).
const char* to_string(ErrorCode code) noexcept;

/// The library's exception: `file: field: problem`.
class Error : public std::runtime_error {
 public:
  /// @param code   kind of failure (also the tools' exit code)
  /// @param file   the file (or other input name) the problem is in; may be empty
  /// @param field  the field inside it, as a JSON-pointer-like path ("objects[3].box.size"); may be empty
  /// @param problem what is wrong and, where possible, how to fix it
  Error(ErrorCode code, std::string file, std::string field, std::string problem);

  ErrorCode code() const noexcept { return code_; }
  const std::string& file() const noexcept { return file_; }
  const std::string& field() const noexcept { return field_; }
  const std::string& problem() const noexcept { return problem_; }

  /// The same error attributed to another file (used when a parser that only saw a buffer
  /// learns which file the buffer came from).
  Error with_file(std::string file) const;

 private:
  ErrorCode code_;
  std::string file_;
  std::string field_;
  std::string problem_;
};

}  // namespace csg

/// Internal invariant check; compiled out with NDEBUG. Never used for input validation.
#define CSG_ASSERT(cond) assert(cond)
