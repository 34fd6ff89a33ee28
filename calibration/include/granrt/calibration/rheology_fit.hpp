#pragma once
// Rheology from steady uniform chute flows.
//
// mu(I):  mu(I) = mu_s + (mu_2 - mu_s) / (I_0 / I + 1)       (Jop, Forterre & Pouliquen 2006)
//   data: one point per core layer (away from base and free surface) of each steady run,
//   time-averaged over the steady window: I = |gammadot| d_bar / sqrt(p / rho_p) and
//   mu = tau / p of the mixture, with the block-averaged standard error of mu as sigma.
//   Weighted LM fit of (mu_s, mu_2, I_0), mu_s > 0 and I_0 > 0 kept positive, several
//   starts; stderr from the covariance scaled by chi2/dof. The I range covered is reported:
//   mu_2 and I_0 are only separately determined if the data reach I ~ I_0 (otherwise the
//   fit is rejected as ill-conditioned).
//
// phi(I, c): per concentration group (runs with the same nominal c),
//   phi = phi_0(c) + phi_1(c) I     (linear in I; phi_1 < 0 for dilatant flows)
//   so phi_0(c) is the solid fraction extrapolated to I -> 0.
#include <string>
#include <vector>

#include "granrt/calibration/least_squares.hpp"

namespace granrt::calibration {

struct RheologyPoint {
  double I = 0;        ///< inertial number (mixture d_bar and rho_p), -
  double mu = 0;       ///< tau / p, -
  double mu_err = 0;   ///< standard error of mu
  double phi = 0;      ///< solid fraction
  double phi_err = 0;  ///< standard error of phi
  double c = 0;        ///< local large-particle concentration
  double c_group = 0;  ///< nominal concentration of the run (groups of the phi(I, c) fit)
  std::string origin;  ///< run directory and layer, for reports
  bool shear_cell = false;  ///< from a plane-shear cell (dem.cell = "shear"), else a chute
};

struct MuOfIFit {
  FitResult fit;               ///< parameters mu_s, mu_2, I_0
  double I_min = 0, I_max = 0; ///< range of I covered by the data
  double mu(double I) const;
};

/// Fit mu(I). FitRejected: fewer than 4 points, I range without a finite I > 0, ill-conditioned.
MuOfIFit fit_mu_of_i(const std::vector<RheologyPoint>& points, const LeastSquaresOptions& opt = {});

struct PhiOfIGroup {
  double c_group = 0;
  FitResult fit;               ///< parameters phi_0, phi_1
  double I_min = 0, I_max = 0;
};

/// phi = phi_0 + phi_1 I for each c_group (groups with < 3 points or one I value are
/// rejected with FitRejected naming the group).
std::vector<PhiOfIGroup> fit_phi_of_i(const std::vector<RheologyPoint>& points, const LeastSquaresOptions& opt = {});

}  // namespace granrt::calibration
