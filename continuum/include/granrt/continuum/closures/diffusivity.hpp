#pragma once
// Shear-induced diffusivity of the mixture (Lueptow group; model.md §4):
//
//   D_x = kappa_x gammadot d_bar^2,   D_z = kappa_z gammadot d_bar^2      (m^2/s)
//   d_bar = c d_l + (1 - c) d
//
// kappa_x (across the flow) and kappa_z (normal to the bed) may differ; the DEM
// measures both (docs/calibration.md). Default kappa = 0.04 for both.
#include "granrt/continuum/closures/material.hpp"

namespace granrt::continuum {

struct Diffusivity {
  double kappa_x = 0.04;  ///< -
  double kappa_z = 0.04;  ///< -
  double D_x(double c, double gammadot, const Material& m) const;
  double D_z(double c, double gammadot, const Material& m) const;
};

}  // namespace granrt::continuum
