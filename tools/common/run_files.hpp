#pragma once
// The files a run reads and the files it writes, compared by identity (device and inode, links
// followed) before anything is written: an output that is one of the run's inputs — given by the
// same name, through a symbolic link or as a hard link — is a usage error, and so are two
// outputs that name one file, or one input given twice. Every tool checks its outputs this way
// (docs/reliability.md, "An output is never an input").

#include <optional>
#include <string>
#include <vector>

#include "csg/io/files.hpp"

namespace csg::tools {

/// The inputs and outputs of one run.
class RunFiles {
 public:
  /// Records `path` as read by the run: a file, or every regular file of a folder (and of the
  /// scan folders inside it). Empty paths and paths that do not exist are ignored (their own
  /// reader reports them).
  RunFiles& input(const std::string& path);
  RunFiles& inputs(const std::vector<std::string>& paths);
  /// Records the output of `option` ("-o", "--out", ...); empty and "-" (stdout) are ignored.
  RunFiles& output(const std::string& option, const std::string& path);

  /// Throws Error(usage) naming the option and the file when an output is an input of the run
  /// (the input is left as it was) or two outputs are one file. Devices and FIFOs given as
  /// outputs (/dev/null for two options) are streams, not files, and never collide.
  void check() const;

  /// Throws Error(usage) naming `option` when two of `paths` are one file (the same input given
  /// twice would be counted twice).
  static void check_distinct(const std::vector<std::string>& paths, const char* option);

  /// The identities of the inputs recorded so far.
  const std::vector<std::pair<io::FileId, std::string>>& input_ids() const noexcept { return inputs_; }

 private:
  void add_file(const std::string& path);
  std::vector<std::pair<io::FileId, std::string>> inputs_;
  std::vector<std::pair<std::string, std::string>> outputs_;  // option, path
};

}  // namespace csg::tools
