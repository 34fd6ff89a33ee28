#pragma once
// Map point evaluator for `granrt map --method nonlinear`: one continuum run per
// point, at a cheap resolution unless the user set one, reduced with the shared
// diagnostics (onset of the lateral rms A(t), wavelength at onset, and the largest
// exponential growth rate d ln A / dt seen before onset).
#include "granrt/continuum/maps/instability_map.hpp"

namespace granrt::continuum {

/// Resolution used for map points when the user did not --set continuum.nx / nz.
inline constexpr long long kMapNx = 64, kMapNz = 16;

PointResult nonlinear_map_point(const Case& c, const std::string& point_dir);

/// Largest growth rate (1/s) of A(t) over consecutive samples before index `until` (exclusive),
/// from d ln A / dt over a 3-sample window; nullopt if A has fewer than 3 positive samples.
std::optional<double> max_growth_rate(const std::vector<double>& t, const std::vector<double>& A, size_t until);

}  // namespace granrt::continuum
