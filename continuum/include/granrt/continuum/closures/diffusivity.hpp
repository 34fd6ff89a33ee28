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
// kappa_collective: in the segregating DEM columns the grains' mean drift (their Lagrangian
// displacement, which carries no Fickian part) also runs down the concentration gradient,
//   w_l - w_small = w_s - kappa_collective gammadot d_bar^2 dc/dz,
// a drift that is largest far from the balance, from either side (docs/calibration.md §14-§15).
// In the flux F = c (1 - c)(w_l - w_small) - D_self dc/dz it is a diffusivity beyond the
// self-diffusivity, vanishing in either pure phase. Measured only along z; default 0 (absent
// from older calibration files).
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
