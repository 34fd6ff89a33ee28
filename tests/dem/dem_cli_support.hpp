#pragma once
// Running `granrt dem` as a real process for the DEM driver tests (exit status and
// captured output), and the tiny case they share: W = L = 8d, H = 3d (~120 moving
// particles on ~100 base grains), theta = 25 deg, softer contacts (t_c = 3e-4 s,
// dt = 6e-6 s) so that a few thousand steps take seconds. The contracts under test
// (files, restart bit-identity, exit codes) do not depend on the stiffness.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "../common/test_support.hpp"

namespace demtest {

namespace fs = std::filesystem;

struct Result {
  int status = -1;  ///< exit status (-1 if killed by a signal)
  int signal = 0;
  std::string out, err;
};

inline std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += "'\\''";
    else q += c;
  }
  return q + "'";
}

/// Run `granrt ARGS...` in `cwd` (figures disabled: they need Python and are not under test).
inline Result run_granrt(const std::string& cwd, const std::vector<std::string>& args) {
  const std::string out = (fs::path(cwd) / ".stdout").string(), err = (fs::path(cwd) / ".stderr").string();
  std::string cmd = "cd " + quote(cwd) + " && GRANRT_PLOT_SCRIPT=/nonexistent/plot_run.py " + quote(GRANRT_BINARY);
  for (const auto& a : args) cmd += " " + quote(a);
  cmd += " > " + quote(out) + " 2> " + quote(err) + " < /dev/null";
  const int st = std::system(cmd.c_str());
  Result r;
  if (WIFEXITED(st)) r.status = WEXITSTATUS(st);
  if (WIFSIGNALED(st)) r.signal = WTERMSIG(st);
  r.out = testsupport::slurp(out);
  r.err = testsupport::slurp(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

/// The tiny case (t_end and output_interval as given, in s).
inline std::string tiny_case(double t_end, double output_interval) {
  std::ostringstream s;
  s.precision(17);
  s << "title = \"dem_tiny\"\n"
    << "[geometry]\nH = 3\nW = 8\nL = 8\ntheta_deg = 25.0\n"
    << "[initial]\nkind = \"homogeneous\"\nseed = 42\n"
    << "[run]\nt_end = " << t_end << "\noutput_interval = " << output_interval
    << "\ncheckpoint_wall_s = 0\nprogress_interval_s = 1000\n"
    << "[dem]\ncontact_time = 3e-4\nplacement_fraction = 0.45\nsettle_ke_threshold = 1e-6\nthreads = 1\n"
    << "sort_interval = 500\n";
  return s.str();
}

/// CSV text -> rows of cells (header included), split on ','.
inline std::vector<std::vector<std::string>> csv_cells(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream is(text);
  for (std::string line; std::getline(is, line);) {
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::istringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

/// The newest checkpoint file of a run directory ("" if none).
inline std::string newest_checkpoint(const std::string& run_dir) {
  std::string best;
  for (const auto& e : fs::directory_iterator(fs::path(run_dir) / "checkpoints")) {
    const std::string p = e.path().string();
    if (e.path().extension() == ".h5" && p > best) best = p;
  }
  return best;
}

}  // namespace demtest
