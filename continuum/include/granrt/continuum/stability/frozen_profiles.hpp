#pragma once
// Frozen-time base-state profiles on the Chebyshev grid, and their linear response to a
// concentration perturbation (model.md §5).
//
// Given c0(z) at one time t, on the nodes z_j of a ChebyshevGrid (plain, or sinh-clustered
// at the steepest front of c0 when it is thinner than H/8 and clustering is on):
//   c0, dc0/dz                  from the profile (PCHIP of the column cells: monotone, C^1)
//   rho0 = rho(c0), drho/dc     ColumnModel (calibrated phi(c) rho_p(c), or linear)       kg/m^3
//   p0, gammadot0               ColumnBaseFlow on the uniform column, interpolated (cubic
//                               Lagrange on the z-faces, where p(H) = 0, gammadot(H) = 0)
//   eta0                        factor * regularised secant viscosity (cell centres, cubic),
//                               or the constant viscosity_value                             Pa s
//   w_s0, dw_s/dc|_{gd,p}       SegregationVelocity::w_s, ::dws_dc                          m/s
//                               (+ the column term column_drift(SI0) when C_SI != 0)
//   dw_s/dgammadot, dw_s/dp     central differences of SegregationVelocity::w_s (exact to
//                               round-off for the linear-in-gammadot laws)
//   D_z0, D_x0, dD_z/dc, dD_z/dgammadot   Diffusivity (or the constant diffusivity_value)   m^2/s
// Linear response of the column base flow to c' (the continuum recomputes gammadot and p from
// the local column, so a concentration perturbation changes the shear rate and the overburden:
// p' = g cos(theta) int_z^H rho_c c' dz' is non-local):
//   gammadot' = G c',   p' = P c'     (nodes x nodes matrices)
//   SI_col' = S c'                    (1 x nodes: the column's segregation index, which the
//                                      column term of w_s reads, is an integral over the column)
// obtained from the base-flow code itself: a one-sided finite-difference Jacobian of
// ColumnBaseFlow::compute with respect to each cell (relative accuracy ~1e-7), sandwiched
// between the interpolation node -> cell centre (barycentric) and face -> node (cubic).
// No law of the base flow is re-implemented here.
// Cost: Jacobian O(nz^2) (nz base-flow evaluations), matrices O(N^2 nz).
#include <Eigen/Dense>
#include <functional>
#include <vector>

#include "granrt/continuum/stability/chebyshev.hpp"
#include "granrt/continuum/stability/column_model.hpp"
#include "granrt/diagnostics/field.hpp"

namespace granrt::continuum::stability {

/// A base concentration profile c0(z) with its derivative (z in m).
struct ColumnProfile {
  std::function<double(double)> c;
  std::function<double(double)> dcdz;
};

/// Monotone C^1 (Fritsch–Carlson PCHIP) interpolant of a column's cell values, with zero
/// slope at the walls (the continuum's mirror ghosts).
ColumnProfile profile_from_cells(const diag::Grid& g, const std::vector<double>& c);

struct FreezeOptions {
  int n_cheb = 64;      ///< polynomial degree N
  bool cluster = true;  ///< sinh-cluster the nodes at a thin front
  int flow_nz = 200;    ///< cells of the uniform column for the base flow (when not given)
};

struct FrozenProfiles {
  double t = 0;         ///< s
  ChebyshevGrid grid{4, 1.0};
  Eigen::VectorXd c, dcdz, rho, drho_dc, eta, gammadot, p;
  Eigen::VectorXd ws, dws_dc, dws_dgd, dws_dp, Dz, dDz_dc, dDz_dgd, Dx;
  Eigen::MatrixXd G;    ///< gammadot' = G c'   (1/s per unit c)
  Eigen::MatrixXd P;    ///< p' = P c'          (Pa per unit c)
  double si = 0;        ///< the column's segregation index SI0 (solid-volume weighted)
  double dws_dsi = 0;   ///< d w_s / d SI_col of the column term (m/s; 0 without it)
  Eigen::RowVectorXd S; ///< SI_col' = S c' (per unit c; empty without the column term)
  double g_z = 0;       ///< -g cos(theta), m/s^2
  WallBc bottom = WallBc::no_slip, top = WallBc::free_slip;
  bool segregation = false, diffusion = false;
};

/// Profiles at time t. `cells` (optional) are the column cells the profile came from: the
/// base flow is then evaluated on them; otherwise on flow_nz cells sampled from the profile.
FrozenProfiles freeze_profiles(const ColumnModel& model, const ColumnProfile& profile, double t,
                               const FreezeOptions& opt, const std::vector<double>* cells = nullptr);

}  // namespace granrt::continuum::stability
