#pragma once
// The run directory contract (README "Outputs"):
//   case.resolved.toml  summary.json  timeseries.csv  data.h5 + data.xdmf
//   figures/*.png  log.txt  checkpoints/
// Refuses a non-empty directory unless --force. All files are written atomically.
#include <fstream>
#include <string>

namespace granrt {

class Case;

class RunDirectory {
 public:
  /// Create (or, with force, reuse) `path`. Throws InputError if `path` is a
  /// non-empty directory and !force, or is a file, or cannot be created.
  /// writes = false: a rank of a distributed run other than the one that writes (launch.hpp):
  /// nothing is created, checked or written, and RunOutput and Checkpointer write nothing either.
  RunDirectory(const std::string& path, bool force, bool writes = true);
  bool writes() const { return writes_; }

  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const;  ///< path/name
  std::string figures_dir() const { return file("figures"); }
  std::string checkpoints_dir() const { return file("checkpoints"); }

  /// Atomically write a text file in the run directory.
  void write_text(const std::string& name, const std::string& content) const;
  /// Write case.resolved.toml.
  void write_case(const Case& c) const;

  /// Append a line to log.txt (and flush). Log lines are also echoed by the caller.
  void log(const std::string& line);

  /// Default output directory for a case: runs/<case name>-<solver>.
  static std::string default_path(const Case& c, const std::string& solver);

 private:
  std::string path_;
  bool writes_ = true;
  std::ofstream log_;
};

}  // namespace granrt
