#pragma once
// Effective viscosity seen by the transverse (x-z) Stokes flow.
//
//   eta_t = factor * eta_secant,   eta_secant = mu(I) p / gammadot          (Pa s)
//
// eta_secant is computed by the base flow (base_flow/base_flow.hpp), regularised near the
// free surface over `surface_layer` grain diameters. `factor` = 1 is the plain
// secant viscosity; a DEM transverse-forcing measurement (docs/calibration.md) may set
// another value.
namespace granrt::continuum {

struct TransverseViscosity {
  double factor = 1.0;         ///< eta_t / eta_secant, -
  double surface_layer = 0.5;  ///< regularisation depth in units of d_bar, -
};

}  // namespace granrt::continuum
