#pragma once
// Packing and density of the flowing mixture.
//
//   phi(c, I) = phi_s (1 - c) + phi_l c + 4 Delta c (1 - c) + phi_I I      (fitted)
//   phi(c)    = phi(c, I_ref)  written to the calibration file (closures/packing.hpp has no I):
//               phi_small = phi_s + phi_I I_ref, phi_large = phi_l + phi_I I_ref,
//               mix_excess = Delta, stderr by the covariance of the linear combination
//   rho*(c)   = rho / rho_small = phi(c) (1 - c + R_rho c)
//
// Why the common dilatancy slope phi_I: points come from flows at several slopes, so
// their I differs (phi falls with I, GDR MiDi 2004); fitting phi(c) alone would fold
// the slope range into the c dependence. I_ref is the inertial number of the flow the
// continuum will model (run_calibrate: I(tan theta_ref) of the fitted mu(I)); with a
// single I in the data phi_I is not fitted and I_ref is that I.
//
// Data: core layers of steady runs, time-averaged (c, I, phi) with the block-averaged
// stderr of phi; weighted linear least squares. phi_s and phi_l need layers near c = 0
// and c = 1 (pure runs or segregated layers): data at a single c are rejected as
// ill-conditioned.
#include <string>
#include <vector>

#include "granrt/calibration/least_squares.hpp"
#include "granrt/continuum/closures/packing.hpp"

namespace granrt::calibration {

struct PackingPoint {
  double c = 0, phi = 0, phi_err = 0;
  double I = 0;         ///< inertial number of the layer
  double rho_star = 0;  ///< measured bulk density / rho_small (0: not measured)
  double density_ratio = 1;
  std::string origin;
};

struct PackingFit {
  FitResult fit;  ///< phi_small, phi_large, mix_excess [, phi_I] (phi_small/large at I = 0)
  double c_min = 0, c_max = 0, I_min = 0, I_max = 0;
  bool dilatancy = false;  ///< phi_I fitted
  /// phi(c) at inertial number I.
  continuum::Packing packing(double I) const;
  /// Value and stderr of phi_small / phi_large / mix_excess at I ("phi_small", ...).
  std::pair<double, double> coefficient(const std::string& name, double I) const;
  /// rho*(c) = phi(c, I) (1 - c + R_rho c).
  double rho_star(double c, double density_ratio, double I) const;
  double rho_star_rms_residual = 0;  ///< against the measured rho* of the points
};

PackingFit fit_packing(const std::vector<PackingPoint>& points, const LeastSquaresOptions& opt = {});

}  // namespace granrt::calibration
