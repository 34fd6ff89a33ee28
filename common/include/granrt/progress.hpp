#pragma once
// Progress line for long runs: simulated time, percent, ETA and a work rate
// (particle-steps/s for the DEM, unknowns/s or steps/s for the continuum),
// printed at most every `interval_s` of wall time.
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
  /// Wall seconds since construction.
  double elapsed_s() const;
  /// Format a duration as e.g. "1h02m", "3m12s", "4.2s".
  static std::string format_duration(double s);

 private:
  std::string label_, unit_, quantity_;
  double t0_, t1_, interval_;
  bool quiet_;
  std::chrono::steady_clock::time_point start_, last_;
  double last_work_ = 0;
};

}  // namespace granrt
