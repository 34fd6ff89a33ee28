#pragma once
// mu(I) rheology (Jop, Forterre & Pouliquen 2006, Nature 441, 727):
//
//   mu(I) = mu_s + (mu_2 - mu_s) / (I_0 / I + 1) = mu_s + (mu_2 - mu_s) I / (I_0 + I)
//   I     = gammadot d_bar / sqrt(p / rho_p)                 (inertial number, -)
//   inverse: I(mu) = I_0 (mu - mu_s) / (mu_2 - mu),   defined for mu_s < mu < mu_2
//
// Steady uniform chute flow has mu = tan(theta) everywhere (shear/normal stress
// of the overburden), so it exists only for mu_s < tan(theta) < mu_2.
#include <string>

namespace granrt::continuum {

struct MuOfI {
  double mu_s = 0.383;  ///< static friction coefficient, -
  double mu_2 = 0.643;  ///< limiting friction at large I, -
  double I_0 = 0.279;   ///< inertial-number scale, -

  /// mu at inertial number I >= 0 (mu(0) = mu_s).
  double mu(double I) const { return mu_s + (mu_2 - mu_s) * I / (I_0 + I); }
  /// d mu / d I.
  double dmu_dI(double I) const { return (mu_2 - mu_s) * I_0 / ((I_0 + I) * (I_0 + I)); }
  /// The inverse I(mu). Throws InputError unless mu_s < mu < mu_2 (no steady flow otherwise).
  double inverse(double mu) const;
  /// I_theta = I(tan theta) for a slope theta (rad); InputError with the admissible
  /// range of theta in degrees when mu_s < tan(theta) < mu_2 fails.
  double I_of_slope(double theta_rad) const;
  /// Throws InputError (naming `origin`) unless 0 < mu_s < mu_2 and I_0 > 0.
  void validate(const std::string& origin) const;
};

}  // namespace granrt::continuum
