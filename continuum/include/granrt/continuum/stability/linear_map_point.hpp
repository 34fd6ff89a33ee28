#pragma once
// The per-point evaluator of `granrt map --method linear` (maps/instability_map.hpp): the frozen-time
// stability analysis of the point's case at the map resolution (stability.map_n_cheb, map_n_k,
// map_n_times, map_base_nz), no files written.
//   unstable              predicted onset within run.t_end (stability_analysis.hpp)
//   onset_time_s          predicted onset (none if stable)
//   wavelength_over_H     lambda_max / H at the predicted onset (none if stable)
//   growth_rate_max_per_s max over frozen times of sigma_max (may be negative)
// An unphysical point (e.g. theta with tan(theta) outside (mu_s, mu_2)) throws InputError, which
// the map framework records as a failed point with that message. Thread-safe (no shared state).
#include <string>

#include "granrt/case.hpp"
#include "granrt/continuum/maps/instability_map.hpp"

namespace granrt::continuum::stability {

PointResult linear_map_point(const Case& c, const std::string& point_dir);
/// linear_map_point as a PointEvaluator (MapOptions::thread_safe may stay true).
PointEvaluator linear_map_evaluator();

}  // namespace granrt::continuum::stability
