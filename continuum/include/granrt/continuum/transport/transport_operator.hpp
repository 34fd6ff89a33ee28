#pragma once
// Conservative finite-volume operators of the concentration equation on the
// cell-centred x-z grid (periodic in x, walls at z = 0 and z = H):
//
//   dc/dt = E(c) + I(c)
//   E(c) = -div(c u) - d/dz F_seg              explicit part (advection + segregation)
//   I(c) =  d/dx(D_x dc/dx) + d/dz(D_z dc/dz)  implicit part (diffusion)
//
// Every term is a difference of face fluxes, zero at the walls, so the sum of
// c dx dz (large-grain volume) and of (1 - c) dx dz is conserved to round-off.
//
// Advection: u_f c_f with c_f the MUSCL value from the upwind cell (transport/limiter.hpp).
// Segregation at a z-face, with c- (reconstructed from the cell below) and c+
// (from the cell above):
//   F = w_s c- (1 - c+)  if w_s >= 0   (large grains come up from below, small come down from above)
//   F = w_s c+ (1 - c-)  if w_s <  0
// a monotone two-point flux (dF/dc- >= 0, dF/dc+ <= 0, F(c, c) = w_s c (1 - c)).
// It vanishes when the receiving cell is full of large grains (c = 1) or the
// sending cell has none (c = 0), so the flux can never push c above 1 or below 0.
// Diffusion: D_f (c_j - c_i) / h, second-order central.
//
// Walls: reconstruction uses mirror ghosts (c_{-1} = c_0, c_nz = c_{nz-1}), i.e. zero
// slope in the wall cells (first-order reconstruction there; w = 0 and F = 0 at the
// wall itself).
//
// Bounds (CFL): with forward Euler and
//   dt * max_cells[ max(|u_l|, |u_r|)/dx + max(|w_b|, |w_t|)/dz + max(|ws_b|, |ws_t|)/dz ] <= 1/2
// 0 <= c <= 1 is kept: in 1D this is Sweby's TVD condition nu <= 1/2 for a limiter with
// psi <= 2 and psi/r <= 2 (the update is then a convex combination of neighbours);
// in 2D the directional rates add. |ws| bounds both Lipschitz constants of the
// segregation flux (|dF/dc-| = |ws| (1 - c+), |dF/dc+| = |ws| c-); for a c-dependent
// w_s (duan, asymmetric laws) |dF/dc| <= |ws| + |dws/dc|/4, which the closure coefficients
// pass as ws_rate (transport/transport_coefficients.hpp). explicit_stable_dt() returns cfl / rate.
// With a per-cell rate weight omega (dc/dtau = omega (E + I), e.g. the channel's tau = y and
// omega = 1/v: channel/channel_carrier.hpp) the forward-Euler update of cell j is a convex combination
// when dtau omega_j rate_j <= 1/2, so the bound uses max_cells(omega_j rate_j).
#include <vector>

#include "granrt/continuum/transport/face_velocity.hpp"
#include "granrt/continuum/transport/limiter.hpp"
#include "granrt/continuum/transport/transport_coefficients.hpp"
#include "granrt/diagnostics/field.hpp"

namespace granrt::continuum {

class TransportOperator {
 public:
  /// nx must be 1 (a single column) or >= 3; nz >= 2. InputError otherwise.
  explicit TransportOperator(const diag::Grid& g, Limiter limiter = Limiter::koren);

  const diag::Grid& grid() const { return g_; }
  Limiter limiter() const { return lim_; }

  /// dcdt = -div(c u) - d/dz(F_seg) (1/s). ws on z-faces.
  void explicit_rhs(const std::vector<double>& c, const FaceVelocity& uw, const std::vector<double>& ws,
                    std::vector<double>& dcdt) const;
  /// dcdt = div(D grad c) (1/s). Dx on x-faces, Dz on z-faces.
  void diffusion_rhs(const std::vector<double>& c, const std::vector<double>& Dx, const std::vector<double>& Dz,
                     std::vector<double>& dcdt) const;
  /// cfl / max_cells(rate) (s), rate as in the condition above; cfl = 1/2 is the forward-Euler
  /// bound limit, smaller values leave a margin. +inf with no motion.
  /// ws: the per-face segregation rate bound (TransportCoefficients::segregation_rate()).
  /// weight: per-cell rate weight omega (cells; empty = 1), the step is then in tau units.
  /// Columns [first_column, first_column + columns) only (columns < 0: all): a rank's own columns
  /// of its extended grid (transport/column_slab.hpp), the bound over all ranks being the minimum.
  double explicit_stable_dt(const FaceVelocity& uw, const std::vector<double>& ws, double cfl = 0.5,
                            const std::vector<double>& weight = {}, int first_column = 0, int columns = -1) const;

  /// Segregation face flux (m/s) for w_s and the reconstructed states c- (below) and c+ (above).
  static double segregation_flux(double ws, double c_minus, double c_plus) {
    return ws >= 0.0 ? ws * c_minus * (1.0 - c_plus) : ws * c_plus * (1.0 - c_minus);
  }
  /// Volume of large grains per unit length in y: sum c dx dz (m^2).
  double large_volume(const std::vector<double>& c) const;

 private:
  diag::Grid g_;
  Limiter lim_;
  int xm(int i) const { return i == 0 ? g_.nx - 1 : i - 1; }
  int xp(int i) const { return i == g_.nx - 1 ? 0 : i + 1; }
};

}  // namespace granrt::continuum
