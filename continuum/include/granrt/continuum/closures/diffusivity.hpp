#pragma once
// Diffusivity of the mixture (Lueptow group; model.md §4), with a collective part normal to the bed:
//
//   D_x = kappa_x gammadot d_bar^2
//   D_z = (kappa_z + kappa_collective c (1 - c)) gammadot d_bar^2      (m^2/s)
//   d_bar = c d_l + (1 - c) d
//
// kappa_x (across the flow) and kappa_z (normal to the bed) are the species' self-diffusion,
// measured from their mean-square displacements (docs/calibration.md); default 0.04 for both.
//
// kappa_collective: a part of the grains' mean drift (their Lagrangian displacement, which
// carries no Fickian part) that runs down the concentration gradient,
//   w_l - w_small = w_s - kappa_collective gammadot d_bar^2 dc/dz,
// is, in the flux F = c (1 - c)(w_l - w_small) - D_self dc/dz, a diffusivity beyond the
// self-diffusivity that vanishes in either pure phase. Fitted with the segregation law
// (granrt calibrate --collective); along z only. In the DEM columns it comes out small and
// uphill and changes nothing the columns show (docs/calibration.md §15): default 0, absent
// from the shipped calibrations.
#include "granrt/continuum/closures/material.hpp"

namespace granrt::continuum {

struct Diffusivity {
  double kappa_x = 0.04;           ///< -
  double kappa_z = 0.04;           ///< -
  double kappa_collective = 0.0;   ///< collective part of D_z, weighted by c (1 - c), -
  double D_x(double c, double gammadot, const Material& m) const;
  double D_z(double c, double gammadot, const Material& m) const;
  /// dD_z/dc at fixed gammadot (m^2/s), for the linear stability analysis.
  double dDz_dc(double c, double gammadot, const Material& m) const;
};

}  // namespace granrt::continuum
