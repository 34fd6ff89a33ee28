#pragma once
// Analytic linear Stokes response of a stack of uniform viscous layers to a sinusoidal interface
// force, and from it the Rayleigh–Taylor growth rate of two layers (the dispersion relation).
//
// Derivation. Layers l = 0..N-1 (bottom to top) of viscosity eta_l between walls z = 0 and z = H,
// periodic in x. A force per unit area F_i cos(kx) acts along z on interface i (the linearised
// buoyancy of an interface displaced by zeta = A cos(kx): F = (rho_above - rho_below) g A, with
// g = g cos(theta) the gravity normal to the incline). Inside a layer Stokes flow with constant eta,
// w = W(z) cos(kx), u = U(z) sin(kx), p = P(z) cos(kx), continuity k U + W' = 0, and eliminating p,
//     (D^2 - k^2)^2 W = 0,   W = a cosh(kz) + b sinh(kz) + c kz cosh(kz) + d kz sinh(kz)
// (z measured from the layer's mid-plane, basis scaled by cosh(k h_l / 2) against overflow). From the
// x-momentum balance P = eta (W''' - k^2 W') / k^2, so
//     shear stress   sigma_xz = -(eta / k) (W'' + k^2 W) sin(kx),
//     normal stress  sigma_zz = -P + 2 eta W' = -(eta / k^2) (W''' - 3 k^2 W') cos(kx).
// Conditions (4 per layer, 4N unknowns — the 8x8 system for two layers, solved with Eigen):
//     walls:      W = 0 (impermeable); no_slip W' = 0; free_slip sigma_xz = 0 -> W'' = 0;
//     interfaces: W, W' (velocity), eta (W'' + k^2 W) (shear stress) continuous,
//                 [sigma_zz] = -F_i  (z-momentum integrated across the interface).
// For equal viscosities the last condition is [W'''] = k^2 F / eta.
// Growth rate: the interface moves with the fluid, d zeta/dt = w(z_i), so zeta ~ exp(sigma t) with
//     sigma = W(z_i) / A.
// Checks: for kh >> 1 the walls do not matter and sigma -> (rho_t - rho_b) g / (2 k (eta_b + eta_t))
// (Chandrasekhar 1961, viscous limit); for equal layers of thickness b between no-slip walls the
// fastest-growing wavelength is 2.567 b (Turcotte & Schubert, Geodynamics §6-12).
#include <vector>

#include "granrt/continuum/stokes/staggered_grid.hpp"

namespace granrt::continuum::rt {

struct Layer {
  double thickness = 1.0;
  double viscosity = 1.0;
};

/// The Fourier mode cos(kx) of the Stokes flow in a layered column driven by interface forces.
class LayeredStokesMode {
 public:
  /// interface_force[i] = F_i on the interface between layers i and i+1 (size layers.size() - 1).
  /// Throws granrt::InputError for k <= 0, no layers, non-positive thickness/viscosity, wrong sizes.
  LayeredStokesMode(std::vector<Layer> layers, WallBc bottom, WallBc top, double k,
                    std::vector<double> interface_force);

  double W(double z) const;    ///< w = W(z) cos(kx)
  double dW(double z) const;   ///< W'
  double d2W(double z) const;  ///< W''
  double d3W(double z) const;  ///< W'''
  double U(double z) const;    ///< u = U(z) sin(kx), U = -W'/k
  double pressure(double z) const;      ///< p = P(z) cos(kx), P = eta (W''' - k^2 W') / k^2
  double normal_stress(double z) const; ///< sigma_zz = S(z) cos(kx), S = -P + 2 eta W'
  double interface_height(int i) const; ///< z of interface i
  double depth() const;                 ///< H
  double wavenumber() const { return k_; }

 private:
  int layer_of(double z) const;
  double derivative(double z, int order) const;
  std::vector<Layer> layers_;
  std::vector<double> z0_;      // bottom of each layer
  std::vector<double> coeff_;   // 4 per layer
  double k_;
};

/// Two layers, the heavier usually on top.
struct TwoLayerSetup {
  double thickness_bottom = 1.0, thickness_top = 1.0;
  double viscosity_bottom = 1.0, viscosity_top = 1.0;
  double density_bottom = 0.0, density_top = 1.0;
  double gravity = 1.0;  ///< g cos(theta): the component normal to the layers
  WallBc bottom = WallBc::no_slip, top = WallBc::no_slip;
};

/// Growth rate sigma(k) of an interface perturbation A cos(kx) (negative: stable).
double growth_rate(const TwoLayerSetup& s, double k);

struct FastestGrowingMode {
  double wavenumber = 0, wavelength = 0, growth_rate = 0;
  double wavenumber_step = 0;  ///< spacing of the scan (0 after refinement)
};

/// Sample sigma(k) at `samples` equally spaced k in [k_min, k_max] and return the largest sample.
FastestGrowingMode fastest_growing_mode_scan(const TwoLayerSetup& s, double k_min, double k_max, int samples);
/// The scan, then golden-section refinement of the maximum to |dk| < tol_k.
FastestGrowingMode fastest_growing_mode(const TwoLayerSetup& s, double k_min, double k_max, double tol_k = 1e-8);

}  // namespace granrt::continuum::rt
