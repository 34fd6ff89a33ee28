#pragma once
// Progress line for long runs: simulated time, percent, ETA and a work rate
// (particle-steps/s for the DEM, unknowns/s or steps/s for the continuum),
// printed at most every `interval_s` of wall time.
//
// A restarted run is one segment [t_start, t_end] of the whole run [run_start, t_end]
// (run_start = 0 unless set): the percent is of the whole run, so a run restarted at
// t = 12 s of 60 s starts at 20 %; the ETA comes from the segment's own progress and the
// wall time of this process (the rate is this process's work per wall second).
#include <chrono>
#include <string>

namespace granrt {

class Progress {
 public:
  Progress(std::string label, double t_start, double t_end, double interval_s, bool quiet,
           std::string rate_unit = "steps/s", std::string quantity = "t = %.4g s / %.4g s");
  /// Report simulated time t and the cumulative work done (e.g. particle-steps). Prints if due.
  /// Returns the line printed ("" if none).
  std::string update(double t, double work_done, const std::string& extra = "");
  /// The line for simulated time t after `elapsed_s` wall seconds of this segment, at `rate`
  /// (in the rate unit): what update() prints, without the clock.
  std::string format(double t, double elapsed_s, double rate, const std::string& extra = "") const;
  /// Start of the whole run (default 0): the origin of the percent.
  void set_run_start(double t) { run0_ = t; }
  /// Wall seconds since construction.
  double elapsed_s() const;
  /// Format a duration as e.g. "1h02m", "3m12s", "4.2s".
  static std::string format_duration(double s);

 private:
  std::string label_, unit_, quantity_;
  double t0_, t1_, interval_;
  double run0_ = 0;
  bool quiet_;
  std::chrono::steady_clock::time_point start_, last_;
  double last_work_ = 0;
};

}  // namespace granrt
