#pragma once
// A finished (or interrupted) run directory read back from disk: the resolved
// case, the time series, the space-time diagram and the solver name. Used by
// `granrt analyze`, `granrt compare` and the calibration.
#include <string>

#include "granrt/case.hpp"
#include "granrt/diagnostics/spacetime.hpp"
#include "granrt/json.hpp"
#include "granrt/timeseries.hpp"

namespace granrt {

struct RunRecord {
  std::string dir;
  std::string solver;
  Case the_case;
  TimeSeries series;
  diag::SpaceTime spacetime;
  double wall_time_s = 0;  ///< last value of the `wall_s` column if present
};

/// Read RUN_DIR/case.resolved.toml, timeseries.csv and data.h5. Throws InputError
/// naming the missing or damaged file.
RunRecord load_run(const std::string& dir);

/// The run up to t_max_s: its time series and space-time rows at t <= t_max_s (compare: every
/// run over the common time span).
RunRecord up_to(const RunRecord& r, double t_max_s);

/// summary.json of a stored run, recomputed with the shared diagnostics (analyze, compare).
Json summarize(const RunRecord& r);

}  // namespace granrt
