// Nonlinear map points: a continuum run per point (see maps/nonlinear_map_point.hpp).
#include "granrt/continuum/maps/nonlinear_map_point.hpp"

#include <cmath>

#include "granrt/continuum/drivers/continuum_run.hpp"
#include "granrt/diagnostics/onset.hpp"
#include "granrt/diagnostics/spectrum.hpp"
#include "granrt/run_record.hpp"

namespace granrt::continuum {

std::optional<double> max_growth_rate(const std::vector<double>& t, const std::vector<double>& A, size_t until) {
  until = std::min(until, A.size());
  std::optional<double> best;
  for (size_t j = 2; j < until; ++j) {
    if (A[j - 2] <= 0 || A[j] <= 0 || t[j] <= t[j - 2]) continue;
    const double rate = (std::log(A[j]) - std::log(A[j - 2])) / (t[j] - t[j - 2]);
    if (!best || rate > *best) best = rate;
  }
  return best;
}

PointResult nonlinear_map_point(const Case& c_in, const std::string& point_dir) {
  Case c = c_in;
  RunOptions opt;
  opt.out_dir = point_dir;
  opt.force = true;  // a point directory left by an interrupted map is recomputed
  opt.quiet = true;
  run_continuum(c, opt);
  const RunRecord r = load_run(point_dir);
  const auto t = r.series.column("t");
  const auto A = r.series.column("lateral_rms");
  PointResult p;
  const auto onset = diag::detect_onset(t, A, c.real("diagnostics.onset_threshold"));
  p.unstable = onset.has_value();
  if (onset) {
    p.onset_time_s = onset->time;
    const auto& st = r.spacetime;
    if (!st.rows().empty()) {
      size_t best = 0;
      for (size_t j = 0; j < st.times().size(); ++j)
        if (std::abs(st.times()[j] - t[onset->index]) < std::abs(st.times()[best] - t[onset->index])) best = j;
      const auto m = diag::dominant_mode(st.rows()[best], st.W());
      if (m.mode > 0) p.wavelength_over_H = m.wavelength / c.length_m("geometry.H");
    }
  }
  p.growth_rate_max_per_s = max_growth_rate(t, A, onset ? onset->index + 1 : A.size());
  return p;
}

}  // namespace granrt::continuum
