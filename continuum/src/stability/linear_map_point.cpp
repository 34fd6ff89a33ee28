// Map point evaluator for method = linear (see linear_map_point.hpp).
#include "granrt/continuum/stability/linear_map_point.hpp"

#include "granrt/continuum/stability/stability_analysis.hpp"

namespace granrt::continuum::stability {

PointResult linear_map_point(const Case& c, const std::string&) {
  const StabilityResult r = analyse_stability(c, StabilitySettings::for_map(c));
  PointResult p;
  p.ok = true;
  p.unstable = r.unstable;
  p.onset_time_s = r.onset_time_s;
  p.wavelength_over_H = r.wavelength_over_H;
  p.growth_rate_max_per_s = r.growth_rate_max;
  return p;
}

PointEvaluator linear_map_evaluator() { return [](const Case& c, const std::string& dir) { return linear_map_point(c, dir); }; }

}  // namespace granrt::continuum::stability
