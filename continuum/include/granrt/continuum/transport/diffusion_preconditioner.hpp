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
//
// Column window (the distributed transport, transport/column_slab.hpp): a rank preconditions only
// its own columns [first, first + columns) of a grid that holds them (its extended grid). The
// z-lines are whole columns, so they stay exact; the x-lines are cut at the rank boundaries: each
// rank solves its part of the row with the coupling to the neighbouring rank's cells dropped (the
// diagonal keeps both faces' D, so the block stays a non-singular M-matrix). That is block Jacobi
// across ranks on the x-part: cheap and communication-free, at the price of a few more GMRES
// iterations (the Krylov solve and its tolerance, hence the result, are those of the serial run).
#include <vector>

#include "granrt/diagnostics/field.hpp"

namespace granrt::continuum {

class DiffusionPreconditioner {
 public:
  /// All columns of g, periodic x-lines.
  explicit DiffusionPreconditioner(const diag::Grid& g);
  /// Only columns [first, first + columns) of g, x-lines cut at the window's ends (block Jacobi).
  DiffusionPreconditioner(const diag::Grid& g, int first, int columns);
  /// Freeze the face diffusivities (m^2/s; layout of TransportCoefficients) and the per-cell
  /// rate weight (empty = 1).
  void setup(const std::vector<double>& Dx, const std::vector<double>& Dz, const std::vector<double>& weight = {});
  /// x = P^{-1} r for the step-size factor gamma (s); x and r may alias. r and x hold the window's
  /// cells, index (i - first) + columns k (the whole grid: i + nx k).
  void solve(const double* r, double* x, double gamma) const;

 private:
  diag::Grid g_;
  int first_ = 0, columns_ = 0;
  bool periodic_x_ = true;  // the window is the whole periodic row
  std::vector<double> Dx_, Dz_, weight_;
  mutable std::vector<double> a_, b_, cc_, d_, tmp_, u_, y_;
};

}  // namespace granrt::continuum
