#pragma once
// Shared by the continuum tests that run the real `granrt continuum` binary:
// run it quietly (no figures) and read back the time series of a run directory.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "granrt/timeseries.hpp"

namespace continuum_cli {

/// `granrt SUBCOMMAND ARGS --quiet --force`, stderr to `stderr_path` (default: discarded); returns the
/// exit status (-1 if it did not exit).
inline int run_subcommand(const std::string& subcommand, const std::string& args, const std::string& stderr_path = "") {
  const std::string cmd = std::string("GRANRT_PLOT_SCRIPT=/nonexistent OMPI_ALLOW_RUN_AS_ROOT=1 "
                                      "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 '") +
                          GRANRT_BINARY + "' " + subcommand + " " + args + " --quiet --force > /dev/null 2>" +
                          (stderr_path.empty() ? std::string("/dev/null") : "'" + stderr_path + "'");
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/// `granrt continuum ARGS --quiet --force`; returns the exit status (-1 if it did not exit).
inline int run_granrt(const std::string& args) { return run_subcommand("continuum", args); }

/// A scratch path unique to this process (concurrent ctest runs must not share run directories).
inline std::filesystem::path scratch(const std::string& name) {
  return std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()));
}

/// RUN/timeseries.csv as a TimeSeries.
inline granrt::TimeSeries read_series(const std::filesystem::path& run) {
  std::ifstream in(run / "timeseries.csv");
  std::stringstream ss;
  ss << in.rdbuf();
  return granrt::TimeSeries::from_csv(ss.str());
}

}  // namespace continuum_cli
