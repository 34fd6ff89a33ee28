#pragma once
// Full 2D downslope base flow ("full", model.md §4): the steady y-momentum balance on the x-z grid,
// solved with PETSc SNES. Same interface and field definitions as ColumnBaseFlow (base_flow/base_flow.hpp).
//
// Equations
//   d/dx(eta dv/dx) + d/dz(eta dv/dz) + rho(c) g sin(theta) = 0,      0 < z < H, periodic in x
//   v = 0 at z = 0 (no slip),  dv/dz = 0 at z = H (stress-free)
//   eta = mu(I) p / G,  I = G d_bar / sqrt(p / rho_p),  G = sqrt(|grad v|^2 + gammadot_min^2)
// Pressure stays lithostatic column by column, p(x, z) = int_z^H rho(c(x, z')) g cos(theta) dz'
// (exactly the column model's p). Lateral density differences drive the transverse Stokes flow; its
// dynamic pressure p' is not fed back into the base flow (a simplification kept from the column model).
//
// Regularisation
//  * gammadot -> 0: eta = mu(I) p / |gammadot| is unbounded (mu(0) = mu_s > 0: a yield stress).
//    |gammadot| is replaced by G = sqrt(|grad v|^2 + gammadot_min^2) in eta and in I, so that eta is a
//    smooth function of |grad v|^2 (an analytic Newton Jacobian exists everywhere) and the stress
//    magnitude eta |grad v| = mu(I) p |grad v| / G goes to 0 linearly (Newtonian, viscosity mu_s p /
//    gammadot_min) instead of jumping to mu_s p. gammadot_min = gammadot_min_factor sqrt(g / d_small),
//    factor 1e-5 by default (4e-4 1/s in the study, where the smallest resolved shear rate, at the top
//    cell of a 128 x 32 grid, is ~0.5 1/s). Effect: where |grad v| >> gammadot_min the stress at a
//    given rate is lowered by a factor 1 - gammadot_min^2 / (2 |grad v|^2); mu(I) is so flat
//    (d ln mu / d ln I = 0.08 at I_theta) that this raises the local shear rate ~12x as much, so the
//    layer is slightly softer. v(H) of a uniform layer grows by ~6 gammadot_min^2 int dz / gammadot:
//    measured 5.0e-6 of v(H) at factor 1e-4 and 5.0e-4 at 1e-3 (quadratic), so ~5e-8 at the default
//    (tests/continuum/test_full_base_flow.cpp, docs/base-flow.md).
//  * p -> 0 at the free surface: the momentum balance needs no pressure regularisation, because the
//    top face carries no flux (stress-free) and every face that does has p >= rho g cos(theta) dz / 2
//    > 0. The viscosity handed to the Stokes solver is regularised exactly as in the column model,
//    p -> p_eff = sqrt(p^2 + p_min^2), p_min = rho g cos(theta) surface_layer d_bar:
//      eta_out = mu(I) d_bar sqrt(rho_p p_eff) / I,   I = G d_bar / sqrt(p / rho_p)   (cells)
//    which for the column solution (I = I_theta) is the column model's eta_reg. Using p_eff inside
//    the momentum balance would change v by an error that does not vanish under refinement and v
//    would no longer reduce to the column model's, which never uses p_eff.
//
// Discretisation: cell-centred finite volume on diag::Grid, unknown v at cell centres. Each face
// carries the flux eta_f g_n of the face gradient g = (g_x, g_z): z-faces g_z = (v_T - v_P)/dz, g_x the
// mean of the central x-differences of the two cells; x-faces g_x = (v_E - v_P)/dx, g_z the mean of
// the two cells' dv/dz; the base face g_z = v_P / (dz/2), g_x = 0 (v = 0 along the wall).
// Face viscosity: eta_f = mu(I_f) p_f / G_f with the face pressure p_f (z-faces: the lithostatic face
// value, so the flux balance of a column is exact; x-faces: mean of the two columns) and the face
// inertial number I_f = G_f / K_f, where K_f = < sqrt(p) / m >, m = d_bar sqrt(rho_p), is the mean over
// the centre-to-centre path of the face. In the column solution gammadot = I sqrt(p) / m, so K_f is
// exactly the factor that turns I into the mean shear rate over that path: a z-face integrates
// sqrt(p) / m exactly over its two half cells (p linear, c uniform in each), x-faces average the two
// cells' values. This is the harmonic ("series") average of the material's resistance m / sqrt(p):
// across a material interface both half cells carry the same stress, and the face gradient must be
// the mean of the one-sided rates, not the rate at a mean material. With it the column solution
// (exact for piecewise-constant c, c jumps included) solves the discrete problem for x-uniform c:
// the two models then agree to the gammadot_min regularisation error (~1e-7), and the 2D operator
// converges at second order under refinement (measured 1.85-1.88 on a smooth c(x, z)).
// Cell dv/dz = (sqrt(p_c) / m_P) mean_f (g_z,f / K_f) over its flux-carrying z-faces (top cell: the
// lower one): the face inertial numbers interpolated to the centre, exact for the column solution,
// where interpolating gammadot ~ sqrt(H - z) itself would be poor in the top cells.
// The 9-point Jacobian is analytic; Newton (line search) with a direct LU solve, options prefix
// -base_ (private options database, set with petsc_args; e.g. -base_snes_monitor, -base_snes_rtol).
//
// Output (BaseFlowState, same meaning as for ColumnBaseFlow): p, p_face, rho, phi as the column
// model; v the solution; gammadot = |grad v| at cells (x: central difference; z: as above);
// gammadot_face = I_f sqrt(p_f) <1/m>, I_f = |g| / K_f (the column model's mean of the one-sided
// rates for x-uniform c; top face: |dv/dx| of the top row); v_face = v_below + (dz/2) g_z k_lo / K_f
// (the lower half-interval integral), 0 at the base, v_top = v_P + (dz/3) dv/dz (the sqrt(H - z)
// profile of the top half cell); eta as eta_out above; I = I_theta (the uniform column value).
// Cost: compute() warm-starts Newton from the previous solution (the first call starts from the
// column solution) and returns a cached state when c is bitwise unchanged. A failed solve is retried
// from the column solution, then by continuation from the laterally averaged c to c in 4 steps
// (a strongly heterogeneous c can stall Newton from the column guess); failing again is a
// RunError (never a NaN field).
// Calls on one object are serialised by an internal mutex (the cache and warm start are shared state).
#include <memory>
#include <string>
#include <vector>

#include "granrt/continuum/base_flow/base_flow.hpp"

namespace granrt::continuum {

struct FullBaseFlowOptions {
  double gammadot_min_factor = 1e-5;  ///< gammadot_min = factor sqrt(g / d_small), -
  double atol = 1e-10;                ///< Newton: ||R||_2 / sqrt(N) below atol, R scaled by rho_s g sin(theta)
  int max_iterations = 50;            ///< Newton iterations per solve
  std::vector<std::string> petsc_args;  ///< PETSc options (prefix -base_) into a private database
};

/// Statistics of the last compute() and totals.
struct FullBaseFlowReport {
  int newton_iterations = 0;     ///< last solve
  double residual = 0.0;         ///< last solve: ||R||_2 / sqrt(N), scaled residual
  double seconds = 0.0;          ///< last solve, wall
  bool retried = false;          ///< last solve needed the restart from the column solution or the continuation
  long solves = 0;               ///< total SNES solves
  long cached = 0;               ///< total compute() calls answered from the cache
  long total_newton_iterations = 0;
  double total_seconds = 0.0;
};

class FullBaseFlow final : public BaseFlow {
 public:
  /// Throws InputError unless mu_s < tan(theta) < mu_2, or for a non-positive gammadot_min_factor.
  FullBaseFlow(const diag::Grid& grid, const Material& m, const MuOfI& rheology, const Packing& packing,
               double surface_layer = 0.5, FullBaseFlowOptions options = {});
  ~FullBaseFlow() override;
  FullBaseFlow(const FullBaseFlow&) = delete;
  FullBaseFlow& operator=(const FullBaseFlow&) = delete;

  /// Solves the y-momentum balance for c. RunError if Newton fails (twice) or c is not finite.
  void compute(const std::vector<double>& c, BaseFlowState& out) const override;
  const diag::Grid& grid() const override;
  std::string name() const override { return "full"; }
  double I_theta() const;
  double gammadot_min() const;  ///< 1/s
  FullBaseFlowReport report() const;
  /// Shear stress eta dv/dz on the base face of each column (i = 0..nx-1) of the last solve, Pa.
  std::vector<double> base_shear_stress() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace granrt::continuum
