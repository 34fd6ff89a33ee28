#pragma once
// Growth of the lateral Fourier modes of the depth-averaged concentration c_bar(x, t) — how the
// DEM, LAMMPS and continuum runs of one case are compared on the instability itself
// (granrt compare; docs/results.md).
//
//   A_m(t) = amplitude of c_bar(x, t) in cos(2 pi m x / W + phase)   (mode_amplitudes)
//   lambda_m = W / m
//
// Exponential growth A_m = A_0 e^(sigma t) is fitted by least squares of ln A_m on the first
// contiguous stretch of outputs with a_lo <= A_m <= a_hi: from the first output at or above a_lo
// (above the seed noise) to the last one before A_m first exceeds a_hi (before saturation).
// sigma_err is the standard error of the slope from the residual scatter (0 with 2 points).
// Cost O(n_t n_x^2) (direct DFT per row).
#include <vector>

#include "granrt/diagnostics/spacetime.hpp"

namespace granrt::diag {

struct ModeSeries {
  int m = 0;
  double wavelength = 0;  ///< W / m, units of W
  std::vector<double> t, amplitude;
};

/// A_m(t) for m = 1..m_max (m_max clipped to nx / 2).
std::vector<ModeSeries> mode_series(const SpaceTime& st, int m_max);

struct GrowthFit {
  bool ok = false;  ///< at least 2 outputs in the window
  double rate = 0, rate_err = 0;  ///< sigma and its standard error, 1/s
  double t_begin = 0, t_end = 0;  ///< the fitted window, s
  int points = 0;
};

GrowthFit exponential_growth(const std::vector<double>& t, const std::vector<double>& amplitude, double a_lo,
                             double a_hi);

/// The growth rate along the run: the least-squares slope of ln A_m over the outputs within
/// [t_c - T/2, t_c + T/2], at each centre t_c of `centres` (a window with fewer than 3 outputs
/// or a non-positive amplitude gives ok = false). Where A_m sits at a noise floor (a DEM run's
/// grain noise) the rate is ~0: compare runs where A_m stands above their seed.
std::vector<GrowthFit> windowed_growth(const std::vector<double>& t, const std::vector<double>& amplitude,
                                       const std::vector<double>& centres, double window_s);

}  // namespace granrt::diag
