#pragma once
// Preconditioner for the implicit diffusion stages of the IMEX integrator.
//
// Each implicit stage solves (I - gamma J) x = r with J ~ L = L_x + L_z, the
// five-point diffusion operator with the face diffusivities frozen at setup.
// Approximate factorisation (why: O(N) with two tridiagonal sweeps, exact in 1D,
// error gamma^2 L_x L_z that GMRES removes in a few iterations):
//   P = (I - gamma L_z)(I - gamma L_x)  ->  x = (I - gamma L_x)^{-1} (I - gamma L_z)^{-1} r
// L_z: one tridiagonal system per column (zero-flux walls, Thomas algorithm);
// L_x: one periodic tridiagonal system per row (Thomas + Sherman-Morrison).
// Both factors are symmetric M-matrices, so P is non-singular for any gamma >= 0.
// With a per-cell rate weight omega > 0 (J ~ diag(omega) L, transport/imex_integrator.hpp) each row of
// L_x and L_z is scaled by omega of its cell: the factors stay M-matrices (rows diagonally
// dominant), no longer symmetric.
#include <vector>

#include "granrt/diagnostics/field.hpp"

namespace granrt::continuum {

class DiffusionPreconditioner {
 public:
  explicit DiffusionPreconditioner(const diag::Grid& g);
  /// Freeze the face diffusivities (m^2/s; layout of TransportCoefficients) and the per-cell
  /// rate weight (empty = 1).
  void setup(const std::vector<double>& Dx, const std::vector<double>& Dz, const std::vector<double>& weight = {});
  /// x = P^{-1} r for the step-size factor gamma (s); x and r may alias.
  void solve(const double* r, double* x, double gamma) const;

 private:
  diag::Grid g_;
  std::vector<double> Dx_, Dz_, weight_;
  mutable std::vector<double> a_, b_, cc_, d_, tmp_, u_, y_;
};

}  // namespace granrt::continuum
