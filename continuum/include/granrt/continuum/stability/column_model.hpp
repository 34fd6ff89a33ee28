#pragma once
// The closures of one case as the stability analysis needs them: the continuum's own
// closure objects (calibration file, Material, ColumnBaseFlow) plus the [continuum.model]
// switches, gathered once so that every frozen time and wavenumber uses the same physics
// as `granrt continuum`.
//
//   bulk density   calibrated: rho(c) = phi(c) rho_p(c)            (Packing::bulk_density)
//                  linear:     rho(c) = density_small (1 - c) + density_large c
//                  drho/dc by the product rule on the closure's phi, dphi/dc and rho_p  (kg/m^3)
//   viscosity      mu_I:       eta_t = factor * eta_secant(regularised) of the base flow (Pa s)
//                  constant:   eta_t = viscosity_value
//   base flow      ColumnBaseFlow of the transport code (lithostatic p, gammadot = I sqrt(p/rho_p)/d_bar);
//                  for an x-uniform base state the "full" 2D y-momentum balance reduces to it.
//   walls          continuum.bottom_bc / continuum.top_bc (w = 0 at both).
//
// The base flow is built only when something needs it (segregation, the kappa law of D,
// or the mu(I) viscosity): then mu_s < tan(theta) < mu_2 is required (InputError otherwise).
// The plain compositional RT set-up (constant viscosity, no segregation, no diffusion,
// linear density) runs at any slope, including theta = 0.
#include <memory>
#include <optional>
#include <string>

#include "granrt/continuum/base_flow/base_flow.hpp"
#include "granrt/continuum/closures/calibration_file.hpp"
#include "granrt/continuum/closures/material.hpp"
#include "granrt/continuum/stokes/staggered_grid.hpp"
#include "granrt/continuum/transport/transport_coefficients.hpp"

namespace granrt {
class Case;
}

namespace granrt::continuum::stability {

struct ColumnModel {
  Material material;
  CalibrationFile calibration;
  ClosureCoefficients::Switches switches;  ///< segregation, diffusion, diffusivity_value
  bool viscosity_mu_I = true;
  double viscosity_value = 1.0;            ///< Pa s (viscosity = "constant")
  bool density_linear = false;
  double density_small = 0, density_large = 0;  ///< kg/m^3 (density = "linear")
  WallBc bottom = WallBc::no_slip, top = WallBc::free_slip;
  double H = 0;                            ///< m

  /// From a resolved case: loads continuum.calibration, reads the switches. InputError
  /// (calibration problems; theta outside the steady-flow range when the base flow is needed).
  static ColumnModel from_case(const Case& c);

  bool needs_base_flow() const {
    return switches.segregation || (switches.diffusion && !switches.diffusivity_value) || viscosity_mu_I;
  }
  /// The column base flow on a single column of nz uniform cells (nullptr if not needed).
  std::shared_ptr<const ColumnBaseFlow> base_flow(int nz) const;

  double bulk_density(double c) const;
  double bulk_density_dc(double c) const;
};

}  // namespace granrt::continuum::stability
