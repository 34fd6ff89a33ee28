// Progress line: "[dem] t = 1.20 s / 180 s (0.7%)  ETA 1h02m  4.1e6 particle-steps/s".
#include "granrt/progress.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

namespace granrt {

Progress::Progress(std::string label, double t_start, double t_end, double interval_s, bool quiet, std::string unit,
                   std::string quantity)
    : label_(std::move(label)), unit_(std::move(unit)), quantity_(std::move(quantity)), t0_(t_start), t1_(t_end), interval_(interval_s), quiet_(quiet) {
  start_ = last_ = std::chrono::steady_clock::now();
}

double Progress::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

std::string Progress::format_duration(double s) {
  char buf[32];
  if (!std::isfinite(s) || s < 0) return "?";
  if (s < 60) std::snprintf(buf, sizeof buf, "%.1fs", s);
  else if (s < 3600) std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  else std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s / 3600), (static_cast<int>(s) % 3600) / 60);
  return buf;
}

std::string Progress::format(double t, double el, double rate, const std::string& extra) const {
  // Percent of the whole run; ETA from this segment's progress over this segment's wall time.
  const double run_frac = t1_ > run0_ ? std::clamp((t - run0_) / (t1_ - run0_), 0.0, 1.0) : 1.0;
  const double seg_frac = t1_ > t0_ ? std::clamp((t - t0_) / (t1_ - t0_), 0.0, 1.0) : 1.0;
  const double eta = seg_frac > 0 ? el * (1 - seg_frac) / seg_frac : NAN;
  char q[128], buf[320];
  std::snprintf(q, sizeof q, quantity_.c_str(), t, t1_);
  std::snprintf(buf, sizeof buf, "[%s] %s (%.1f%%)  ETA %s  %.3g %s", label_.c_str(), q, 100 * run_frac,
                format_duration(eta).c_str(), rate, unit_.c_str());
  std::string line = buf;
  if (!extra.empty()) line += "  " + extra;
  return line;
}

std::string Progress::update(double t, double work, const std::string& extra) {
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (since < interval_ && t < t1_) return "";
  const double el = std::chrono::duration<double>(now - start_).count();
  const double rate = since > 0 ? (work - last_work_) / since : 0.0;
  const std::string line = format(t, el, rate, extra);
  if (!quiet_) std::cout << line << std::endl;
  last_ = now;
  last_work_ = work;
  return line;
}

}  // namespace granrt
