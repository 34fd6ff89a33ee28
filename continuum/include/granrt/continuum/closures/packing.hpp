#pragma once
// Solid fraction of the flowing mixture and its bulk density.
//
//   phi(c)   = phi_s (1 - c) + phi_l c + 4 Delta c (1 - c)         (-)
//   rho(c)   = phi(c) (rho_s (1 - c) + rho_l c) = phi(c) rho_p(c)  (kg/m^3)
//
// Linear mixing between the pure phases plus a symmetric quadratic excess
// Delta (the value of the excess at c = 1/2). Why the excess: a bidisperse
// packing is denser than either pure phase because small grains fill the
// voids between large ones (binary random packings, e.g. Yerazunis, Cornell &
// Wintner 1965, Nature 207, 835: a few per cent at R_d ~ 2); model.md §4 asks
// that rho(c) carry phi(c). The DEM measures phi(c) (docs/calibration.md).
#include <string>

#include "granrt/continuum/closures/material.hpp"

namespace granrt::continuum {

struct Packing {
  double phi_small = 0.60;  ///< solid fraction of the pure small phase in flow, -
  double phi_large = 0.60;  ///< solid fraction of the pure large phase in flow, -
  double mix_excess = 0.0;  ///< Delta: phi(1/2) - (phi_s + phi_l)/2, -

  double phi(double c) const { return phi_small * (1.0 - c) + phi_large * c + 4.0 * mix_excess * c * (1.0 - c); }
  double dphi_dc(double c) const { return phi_large - phi_small + 4.0 * mix_excess * (1.0 - 2.0 * c); }
  /// Bulk density rho(c) = phi(c) rho_p(c), kg/m^3.
  double bulk_density(double c, const Material& m) const;
  /// Throws InputError (naming `origin`) unless 0.3 < phi(c) < 0.74 for all c in [0, 1].
  void validate(const std::string& origin) const;
};

}  // namespace granrt::continuum
