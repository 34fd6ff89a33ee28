#pragma once
// Packing and density of the flowing mixture (issue 5, item 5).
//
//   phi(c)  = phi_s (1 - c) + phi_l c + 4 Delta c (1 - c)         (packing.hpp)
//   rho*(c) = rho / rho_small = phi(c) (1 - c + R_rho c)
//
// Data: core layers of steady runs, time-averaged (c, phi) with the block-averaged
// stderr of phi; linear weighted least squares in (phi_s, phi_l, Delta) (named
// phi_small, phi_large, mix_excess as in the calibration file). phi_s and phi_l need
// layers near c = 0 and c = 1 (pure runs or segregated layers): without data on both
// sides the fit is ill-conditioned and rejected.
#include <string>
#include <vector>

#include "granrt/calibration/least_squares.hpp"
#include "granrt/continuum/closures/packing.hpp"

namespace granrt::calibration {

struct PackingPoint {
  double c = 0, phi = 0, phi_err = 0;
  double rho_star = 0;  ///< measured bulk density / rho_small (for the rho*(c) plot)
  double density_ratio = 1;
  std::string origin;
};

struct PackingFit {
  FitResult fit;  ///< phi_small, phi_large, mix_excess
  double c_min = 0, c_max = 0;
  continuum::Packing packing() const;
  /// rho*(c) = phi(c) (1 - c + R_rho c) of the fit.
  double rho_star(double c, double density_ratio) const;
  double rho_star_rms_residual = 0;  ///< against the measured rho* of the points
};

PackingFit fit_packing(const std::vector<PackingPoint>& points, const LeastSquaresOptions& opt = {});

}  // namespace granrt::calibration
