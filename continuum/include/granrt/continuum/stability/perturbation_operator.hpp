#pragma once
// The linearised continuum model about a frozen base state, for one wavenumber k.
//
// Perturbations c' = c^(z) e^{ikx + sigma t}, stream function psi' = Psi(z) e^{ikx + sigma t}
// (u = d psi/dz, w = -d psi/dx, so W = -ik Psi), no base transverse flow.
//
// Stokes (instantaneous, no inertia), -grad p + div(eta (grad u + grad u^T)) + rho' g_z e_z = 0:
// the curl eliminates p; with eta0 = eta0(z) (the perturbation of eta multiplies the base transverse
// strain rate, which is zero, so it drops out at linear order)
//   (D^2 + k^2)[ eta0 (D^2 + k^2) Psi ] - 4 k^2 D[ eta0 D Psi ] = i k f^,   f^ = g_z rho_c c^
// (D = d/dz, rho_c = drho/dc at c0, g_z = -g cos theta), i.e. for W = -ik Psi
//   (D^2 + k^2)[ eta0 (D^2 + k^2) W ] - 4 k^2 D[ eta0 D W ] = k^2 g_z rho_c c^.
// For constant eta it is eta (D^2 - k^2)^2 W = k^2 f^. Solved as two second-order equations
// (condition number ~N^4 instead of ~N^8 for the 4th-order collocation matrix):
//   eta0 (D^2 + k^2) W - V = 0,     (D^2 + k^2) V - 4 k^2 D(eta0 D W) = k^2 g_z rho_c c^
// V = eta0 (W'' + k^2 W) is the shear-stress amplitude (sigma_xz = ... V e^{ikx} / (ik)).
// Walls: W = 0; no_slip u = 0 -> DW = 0; free_slip sigma_xz = 0 -> V = 0.
//
// Concentration, linearised dc/dt + u.grad c + d/dz(w_s c(1-c)) = d/dx(D_x dc/dx) + d/dz(D_z dc/dz):
//   sigma c^ = -W dc0/dz - D Q[c^] - k^2 D_x0 c^
//   Q[c^] = (w_s0 (1 - 2 c0)) c^ + c0 (1 - c0) w_s'  - D_z0 D c^ - D_z' dc0/dz       (flux amplitude)
//   w_s' = dws/dc c^ + dws/dgammadot gammadot' + dws/dp p',   D_z' = dD/dc c^ + dD/dgammadot gammadot'
//   gammadot' = G c^,  p' = P c^   (FrozenProfiles: the base flow's own response, non-local)
// No-flux walls: Q = 0 at z = 0 and z = H (W = 0 there already). Where D_z0 vanishes at a wall
// (gammadot -> 0 at the free surface) the flux condition degenerates (every coefficient of Q is
// zero there); the equation is then collocated at that wall (regularity of the polynomial
// solution selects the zero-flux branch). Without diffusion there is no boundary condition.
//
// Eigenproblem: Stokes is instantaneous, so the generalised problem A q = sigma B q has B singular
// on the velocity rows. We eliminate W exactly instead: W = S(k) c^ with S = [M(k)^{-1} R(k)]_W
// (one LU of the 2(N+1) Stokes system, N+1 right-hand sides), and the boundary values of c^ from
// the two flux rows, leaving a standard, well-conditioned eigenproblem sigma c = A(k) c of size
// N - 1 (N + 1 without diffusion). Eigen::EigenSolver (real Schur) gives every eigenvalue; the
// most unstable finite one (largest real part) is kept.
// Cost per k: O(N^3): LU of 2(N+1) + N+1 solves + Hessenberg/QR of N-1 (~1-2 ms at N = 64).
#include <Eigen/Dense>
#include <complex>

#include "granrt/continuum/stability/frozen_profiles.hpp"

namespace granrt::continuum::stability {

struct Mode {
  double k = 0;                       ///< 1/m
  std::complex<double> sigma;         ///< 1/s
  Eigen::VectorXcd c_hat;             ///< concentration amplitude at the nodes, max |c^| = 1, real at its max
  Eigen::VectorXcd w_hat;             ///< W (m/s per unit c^)
  Eigen::VectorXcd psi_hat;           ///< Psi = i W / k (m^2/s)
};

class PerturbationOperator {
 public:
  explicit PerturbationOperator(const FrozenProfiles& base);

  /// Stokes response W = S(k) c^ at all nodes ((N+1) x (N+1)).
  Eigen::MatrixXd stokes_response(double k) const;
  /// Reduced real matrix A(k) of d c_red/dt = A c_red (unknowns: the non-boundary nodes).
  Eigen::MatrixXd matrix(double k) const;
  /// Largest-real-part eigenvalue at k (1/s).
  std::complex<double> leading_growth_rate(double k) const;
  /// Leading eigenvalue with its eigenfunctions.
  Mode leading_mode(double k) const;

  const FrozenProfiles& base() const { return base_; }
  /// The k-independent column part -D Q at all nodes ((N+1) x (N+1)): dc^/dt of the 1D
  /// (k = 0, no flow) linearised segregation–diffusion column, before the boundary rows.
  const Eigen::MatrixXd& column_operator() const { return A0_; }
  /// Full nodal c^ from the reduced unknowns ((N+1) x n_red).
  const Eigen::MatrixXd& boundary_extension() const { return E_; }

 private:
  const FrozenProfiles& base_;
  Eigen::MatrixXd A0_;   // -D Q (k-independent part), (N+1) x (N+1)
  Eigen::MatrixXd E_;    // c_full = E c_red
  Eigen::VectorXi red_;  // indices of the reduced unknowns
  Eigen::MatrixXd D1eta_D1_;  // D diag(eta) D
};

}  // namespace granrt::continuum::stability
