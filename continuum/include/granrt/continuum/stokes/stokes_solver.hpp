#pragma once
// Solver for the transverse-flow Stokes problem of the continuum model
//   -grad p + div( eta (grad u + grad u^T) ) + f = 0,   div u = 0     in [0,W] x [0,H], periodic in x,
// w = 0 on both walls, no_slip or free_slip tangential condition on each (discretisation:
// stokes/stokes_operator.hpp). Built once per grid and wall conditions; the time integrator calls solve()
// every stage with the current viscosity and buoyancy:
//
//   StokesSolver stokes(grid, {.bottom = WallBc::no_slip, .top = WallBc::free_slip});
//   StokesFlow flow = stokes.solve(eta_centre, buoyancy_centre);   // u, w, p on the MAC grid
//   stokes.last_report().iterations, .seconds
//
// buoyancy_centre is the body-force density (rho(c) - rho_ref) g_z at cell centres (g_z = -g cos(theta)),
// averaged to the z-faces. The result is normalised: mean p = 0 over the cells and, with free_slip on
// both walls, mean u = 0 over the x-faces (the constant pressure and the uniform translation are the
// null space; see stokes/stokes_operator.hpp for how each solver handles them).
//
// Solvers:
//   direct    — KSPPREONLY + PCLU with MUMPS (fallback SuperLU, then PETSc's LU reordered for a non-zero
//               diagonal); pressure (and translation) pinned, then normalised. A direct solve whose true
//               residual exceeds 1e-6 is a RunError.
//   iterative — FGMRES(100) on the full system, PCFIELDSPLIT Schur (upper factorisation): velocity block
//               one BoomerAMG V-cycle (hypre; GAMG if hypre is missing) built on the decoupled velocity
//               operator (StokesOperator::preconditioning_matrix()), Schur complement replaced by the
//               lumped viscosity-scaled pressure mass matrix -1/(2 eta) (exact for constant eta); constant
//               pressure attached as MatNullSpace, translation (free_slip/free_slip) pinned. Measured:
//               18-31 iterations from 32^2 to 256^2 for smooth viscosity contrasts 1-1e4
//               (docs/verification-stokes.md).
//   automatic — direct up to auto_direct_max_cells cells, iterative above.
// Reuse across solves (the viscosity changes slowly in time): while max |eta / eta_setup - 1| <=
// reuse_preconditioner_max_change, the direct path keeps its LU factorisation and uses it to precondition
// FGMRES on the current operator (refactor when that needs > reuse_direct_max_iterations), the iterative
// path keeps its AMG/Schur set-up (re-set-up when the iterations grow by reuse_max_iteration_growth);
// both start from the previous solution (warm_start). The convergence test is always ||r|| <= rtol ||b||
// on the current operator, so reuse changes the cost, not the accuracy. reset() forgets all of it.
// PETSc options in StokesSolverOptions::petsc_args (argv style, e.g. {"-stokes_ksp_monitor",
// "-stokes_fieldsplit_v_pc_type", "gamg"}) use the prefix "stokes_" and override every default. They
// live in a private options database, so two solvers in one process never see each other's options.
#include <mpi.h>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "granrt/continuum/stokes/staggered_grid.hpp"
#include "granrt/continuum/stokes/stokes_flow.hpp"
#include "granrt/continuum/stokes/stokes_operator.hpp"

namespace granrt::continuum {

enum class StokesSolverType { direct, iterative, automatic };

/// "direct" | "iterative" | "auto" (throws granrt::InputError naming `key` otherwise).
StokesSolverType parse_stokes_solver_type(const std::string& text, const std::string& key = "stokes_solver");

struct StokesSolverOptions {
  WallBc bottom = WallBc::no_slip;
  WallBc top = WallBc::free_slip;
  StokesSolverType type = StokesSolverType::automatic;
  VertexViscosityMean vertex_viscosity = VertexViscosityMean::harmonic;
  std::vector<std::string> petsc_args;  ///< argv-style PETSc options, prefix "stokes_"
  double rtol = 1e-9;                   ///< iterative: relative residual reduction (unpreconditioned)
  int max_iterations = 1000;            ///< iterative: a solve that needs more is a RunError
  /// automatic: largest grid (cells) solved directly. 2D sparse LU costs ~N^1.5, the iterative solve
  /// ~N; measured on the shared 2-core development machine the crossover lies between 2048 and 4096
  /// cells, and the iterative solve is 2.5x cheaper at 128^2, 4x at 256^2 (docs/verification-stokes.md).
  std::size_t auto_direct_max_cells = 64 * 32;
  MPI_Comm comm = MPI_COMM_SELF;  ///< communicator of the solve (fields are replicated on every rank)
  /// Split of the grid over the ranks of comm: x-slabs of these widths, one rank in z (the
  /// distributed transport's slabs, transport/column_slab.hpp). Empty: PETSc decides.
  std::vector<int> columns_per_rank;
  /// iterative: start each solve from the previous solution (the convergence test stays relative to
  /// ||b||, so the accuracy of the result is unchanged; only the iteration count drops).
  bool warm_start = true;
  /// iterative: keep the preconditioner (AMG hierarchy, Schur diagonal) of an earlier viscosity while
  /// max_j |eta_j / eta_setup_j - 1| <= this and the iteration count stays below
  /// reuse_max_iteration_growth x that of the last fresh set-up (+2). 0 = set up at every solve.
  /// The operator itself is always the current one, so only the iteration count can change.
  double reuse_preconditioner_max_change = 0.1;
  double reuse_max_iteration_growth = 1.5;
  /// direct: the kept LU factorisation preconditions FGMRES (to rtol) on the current operator; refactor
  /// when such a solve needs more than this many iterations.
  int reuse_direct_max_iterations = 6;
};

struct StokesSolveReport {
  std::string method;            ///< what ran, e.g. "direct:mumps" or "iterative:fgmres+fieldsplit(v:hypre)"
  int iterations = 0;            ///< KSP iterations (1 for a direct solve)
  double seconds = 0.0;          ///< wall time of assembly + setup + solve
  double relative_residual = 0;  ///< ||b - A x|| / ||b|| of the scaled system after the solve
  std::string converged_reason;  ///< PETSc KSPConvergedReason name
  double removed_mean_force_x = 0.0;  ///< mean f_x removed (free_slip/free_slip only)
  bool preconditioner_reused = false;  ///< iterative: the preconditioner of an earlier viscosity was kept
};

class StokesSolver {
 public:
  StokesSolver(const StaggeredGrid& grid, const StokesSolverOptions& options);
  ~StokesSolver();
  StokesSolver(StokesSolver&&) noexcept;
  StokesSolver& operator=(StokesSolver&&) noexcept;

  /// Buoyancy-driven flow: eta and buoyancy (force density along z) at cell centres.
  StokesFlow solve(const std::vector<double>& eta_centre, const std::vector<double>& buoyancy_centre);
  void solve(const std::vector<double>& eta_centre, const std::vector<double>& buoyancy_centre, StokesFlow& out);

  /// The same solve with distributed fields (the grid split in x-slabs, columns_per_rank): each rank
  /// passes the viscosity of its own columns and one column each side (a window of owned_columns()
  /// + 2 columns from first_column() - 1, index c + (owned_columns() + 2) j) and the buoyancy of its
  /// own columns (index (i - first_column()) + owned_columns() j), and gets u, w, p of its own
  /// columns. No array of the whole grid is read, written or kept; the means removed (p, and u with
  /// free slip on both walls) are reduced over the ranks. Collective.
  void solve_owned_columns(const std::vector<double>& eta_window, const std::vector<double>& buoyancy_owned,
                           SlabStokesFlow& out);
  /// This rank's columns of the split: [first_column(), first_column() + owned_columns()).
  int first_column() const;
  int owned_columns() const;

  /// General forcing: f_x on x-faces (grid.x_faces()), f_z on z-faces (grid.z_faces(); wall values ignored).
  StokesFlow solve_with_face_forces(const std::vector<double>& eta_centre, const std::vector<double>& fx_xface,
                                    const std::vector<double>& fz_zface);
  void solve_with_face_forces(const std::vector<double>& eta_centre, const std::vector<double>& fx_xface,
                              const std::vector<double>& fz_zface, StokesFlow& out);

  const StokesSolveReport& last_report() const;
  /// Forget the warm start and the kept preconditioner: the next solve is what a fresh solver would
  /// compute, bit for bit (used at restart points so that a restarted run replays the continuous one).
  void reset();
  bool direct() const;  ///< true if this instance solves directly (after resolving `automatic`)
  const StaggeredGrid& grid() const;
  const StokesSolverOptions& options() const;

  /// z-face force from a cell-centre force density: mean of the two cells sharing the face, 0 on walls.
  static std::vector<double> centre_to_z_faces(const StaggeredGrid& grid, const std::vector<double>& f_centre);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace granrt::continuum
