#pragma once
// The vertical flux balance of large grains, horizontally averaged (model.md §1, item 3: steady
// rolls sustained by segregation against buoyancy). At the interior z-faces z_f (k = 1..nz-1),
// with c_f the mean of the two cells:
//     F_adv(z_f) = <w c_f>_x                 advection by the transverse flow   (m/s)
//     F_seg(z_f) = <w_s c_f (1 - c_f)>_x     segregation (upward for large grains)
//     F_dif(z_f) = -<D_z dc/dz>_x            diffusion
// and d<c>_x/dt = -d/dz (F_adv + F_seg + F_dif). Depth integrals Q = sum_f F(z_f) dz (m^2/s).
// The convective fraction
//     N = -Q_adv / Q_seg
// is the part of the segregation flux that the rolls carry back down: 0 without convection (a
// stratified column, where diffusion alone balances segregation), and in a steady roll state
// N + (-Q_dif / Q_seg) = 1 (the Nusselt-like number of a convection sustained by segregation).
// Second order in dz (the discrete transport flux uses limited face values); the shared
// diagnostic diagnostics/convective_flux.hpp measures the advective part the same way, from
// cell-centred fields, for DEM, LAMMPS and continuum alike.
#include "granrt/continuum/transport/face_velocity.hpp"
#include "granrt/continuum/transport/transport_coefficients.hpp"
#include "granrt/diagnostics/field.hpp"

namespace granrt::continuum {

struct FluxBalance {
  std::vector<double> advective_m_s, segregation_m_s, diffusive_m_s;  ///< F at the interior z-faces (nz - 1)
  double advective_m2_s = 0, segregation_m2_s = 0, diffusive_m2_s = 0;  ///< depth integrals Q
  /// -Q_adv / Q_seg; 0 when Q_seg = 0 (no segregation).
  double convective_fraction() const { return segregation_m2_s != 0 ? -advective_m2_s / segregation_m2_s : 0.0; }
};

/// The sums over x of the three fluxes at each interior z-face (nz - 1 each): additive over
/// blocks of columns (the column slabs of a distributed run).
struct FluxRowSums {
  std::vector<double> advective, segregation, diffusive;
};

/// The row sums over the columns [first, first + columns) of g (c, uw, k on g).
FluxRowSums flux_row_sums(const diag::Grid& g, const std::vector<double>& c, const FaceVelocity& uw,
                          const TransportCoefficients& k, int first, int columns);

/// The balance from the row sums over all nx columns of a grid of cell height dz.
FluxBalance flux_balance_of_rows(const FluxRowSums& rows, int nx, double dz);

/// The balance of c (cell-centred, nx nz) with the flow uw and the face coefficients k.
FluxBalance flux_balance(const diag::Grid& g, const std::vector<double>& c, const FaceVelocity& uw,
                         const TransportCoefficients& k);

}  // namespace granrt::continuum
