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
// Distributed (transport/column_slab.hpp): a rank holds its own columns only. The z-lines are whole
// columns and stay local. The x-lines are periodic rows across all ranks: the field is transposed
// (one all-to-all) so that each rank holds whole rows, solved there exactly as in one process, and
// transposed back. The preconditioner is therefore the serial one, bit for bit per line, and the
// GMRES iterations of the implicit stages are those of the serial run (cutting the rows at the rank
// boundaries instead, block Jacobi, would save the two transposes per application but change the
// iterates, hence the result, at the Krylov tolerance). Cost per application: 2 N / P values
// exchanged per rank.
#include <memory>
#include <vector>

#include "granrt/continuum/transport/column_slab.hpp"
#include "granrt/diagnostics/field.hpp"

namespace granrt::continuum {

class DiffusionPreconditioner {
 public:
  explicit DiffusionPreconditioner(const diag::Grid& g);
  /// Distributed: this rank's own columns of the slab; setup and solve are then collective.
  explicit DiffusionPreconditioner(std::shared_ptr<const ColumnSlab> slab);
  /// Freeze the face diffusivities (m^2/s; layout of TransportCoefficients, on the slab's extended
  /// grid when distributed) and the per-cell rate weight (empty = 1; one process only).
  void setup(const std::vector<double>& Dx, const std::vector<double>& Dz, const std::vector<double>& weight = {});
  /// x = P^{-1} r for the step-size factor gamma (s); x and r may alias. Distributed: r and x hold
  /// the own cells, index (i - first) + columns k.
  void solve(const double* r, double* x, double gamma) const;

 private:
  /// (I - gamma L_x)^{-1} on `count` whole periodic rows of the grid starting at row k0, in place
  /// (index i + nx (k - k0)); Dx of those rows in the same layout.
  void solve_x_lines(double* rows, const double* Dx_rows, int k0, int count, double sx) const;

  diag::Grid g_;                            // the whole grid
  std::shared_ptr<const ColumnSlab> slab_;  // set when distributed
  std::vector<double> Dx_, Dz_, weight_;    // distributed: Dx_ of this rank's whole rows, Dz_ of the extended grid
  mutable std::vector<double> a_, b_, cc_, d_, tmp_, u_, y_, rows_;
};

}  // namespace granrt::continuum
