#pragma once
// Discrete variable-viscosity Stokes operator of the transverse x–z flow on a PETSc DMStag
// (MAC grid: u on x-faces, w on z-faces, p at cell centres; periodic in x).
//
// Continuous problem (sign convention: the viscous block is positive definite):
//   -div( eta (grad u + grad u^T) ) + grad p = f,      -div u = 0,
// i.e. -grad p + div(2 eta D(u)) + f = 0, div u = 0, with
//   f_x given on x-faces, f_z on z-faces (buoyancy: f_z = (rho(c) - rho_ref) g_z, g_z = -g cos(theta),
//   given at cell centres and averaged to the z-face between the two cells).
// Walls z = 0, H: w = 0 always; no_slip: u = 0 (ghost value u_ghost = -u_inside, so the wall
// shear stress is eta_v 2 u_inside / dz); free_slip: eta (du/dz + dw/dx) = 0 (wall stress dropped).
//
// Discretisation (Gerya-type conservative finite differences, second order on a uniform grid):
//   tau_xx = 2 eta_c du/dx, tau_zz = 2 eta_c dw/dz at cell centres,
//   tau_xz = eta_v (du/dz + dw/dx) at vertices,
//   x-row: -(d tau_xx/dx + d tau_xz/dz) + dp/dx = f_x,  z-row: -(d tau_xz/dx + d tau_zz/dz) + dp/dz = f_z.
// The vertex viscosity eta_v is a mean of the (up to) four cells around the vertex, two at a wall.
// Harmonic mean is the default: it is the exact effective viscosity for shear across a layered jump
// (stresses continuous, strain rates add), and gives the smallest SolCx errors (see
// docs/verification-stokes.md); geometric and arithmetic are available for comparison.
//
// Scaling and symmetry: rows are not multiplied by cell volumes; the unknown is p_hat = p / K with
// K = eta_ref / h (eta_ref = sqrt(min eta * max eta), h = (dx + dz)/2), and the continuity rows are
// multiplied by K, so the matrix [A  K G; K G^T  0] (G = discrete gradient = -divergence^T) is
// symmetric with all blocks of size eta_ref / h^2. Dirichlet values (w on the walls, pinned unknowns)
// are identity rows scaled by eta_ref / h^2 whose columns are removed from the other rows (symmetry
// is kept because the Dirichlet values are zero).
//
// Null spaces: (1) constant pressure, always: sum of continuity rows is identically zero.
// (2) with free_slip on both walls, the uniform horizontal translation u = const. The operator can
// pin either one (pressure in cell (0,0), u on x-face (0,0)): the dropped equation is redundant,
// so the pinned system gives one member of the solution family, normalised afterwards
// (mean p = 0, mean u = 0) by the solver. With the translation null space the x-momentum rows
// only have a solution if sum f_x = 0, so build_rhs removes the mean of f_x (a net horizontal force
// on a periodic layer between free-slip walls is not balanced by any stress: it would accelerate
// the layer forever, which a Stokes balance cannot represent) and reports it.
#include <petscdmstag.h>
#include <petscmat.h>

#include <vector>

#include "granrt/continuum/stokes/column_window.hpp"
#include "granrt/continuum/stokes/petsc_handle.hpp"
#include "granrt/continuum/stokes/staggered_grid.hpp"

namespace granrt::continuum {

enum class VertexViscosityMean { harmonic, geometric, arithmetic };

struct StokesPins {
  bool pressure = false;     ///< pin p in cell (0,0) (direct solves)
  bool translation = false;  ///< pin u on x-face (0,0); only with free_slip on both walls
};

class StokesOperator {
 public:
  /// with_preconditioning_matrix: also keep the decoupled matrix (see preconditioning_matrix()).
  /// columns_per_rank (one entry per rank of comm): split the grid in x-slabs of these widths, one
  /// rank in z (the transport's slabs, transport/column_slab.hpp); empty: PETSc decides.
  StokesOperator(const StaggeredGrid& grid, WallBc bottom, WallBc top, StokesPins pins, MPI_Comm comm,
                 bool with_preconditioning_matrix = false, const std::vector<int>& columns_per_rank = {});

  /// Assemble the matrix (and the preconditioning matrix, if kept) for cell-centre viscosity eta
  /// (grid.cells(); a rank reads only its own columns and one column each side, the scale of the
  /// pressure unknowns is reduced over the ranks).
  /// Throws RunError (on every rank) if eta has the wrong size or a value read that is not finite
  /// and positive.
  void assemble(const std::vector<double>& eta_centre, VertexViscosityMean mean);
  /// The same from the columns this rank reads only (a distributed solve: a window of its own
  /// columns and one each side, stokes/column_window.hpp), so that no rank holds the whole grid's
  /// viscosity. The operator keeps only its own cells' viscosity and vertex viscosities.
  void assemble(const ColumnWindow& eta_centre, VertexViscosityMean mean);

  /// Right-hand side from f_x on x-faces and f_z on z-faces (full arrays on every rank).
  /// Returns the mean f_x that was removed (non-zero only with the translation null space).
  double build_rhs(const std::vector<double>& fx_xface, const std::vector<double>& fz_zface, Vec rhs) const;
  /// Right-hand side of a buoyancy-only solve split in x-slabs: f_z on the own columns' z-faces
  /// (index (i - first_column()) + owned_columns() j, nz + 1 rows), f_x = 0 (nothing to remove).
  /// Throws RunError on every rank if a force on any rank is not finite. Collective.
  void build_buoyancy_rhs_owned(const std::vector<double>& fz_owned, Vec rhs) const;

  /// Copy a solution vector into (u, w, p), undoing the pressure scaling: on every rank the whole
  /// fields (replicate: index i + nx j), or only this rank's own columns of an x-slab (index
  /// (i - first_column()) + owned_columns() j; w with nz + 1 rows, zero on the walls).
  void extract(Vec solution, std::vector<double>& u, std::vector<double>& w, std::vector<double>& p,
               bool replicate = true) const;
  /// This rank's columns of the grid: [first_column(), first_column() + owned_columns()).
  int first_column() const { return x0_; }
  int owned_columns() const { return mx_; }
  int first_row() const { return z0_; }
  int owned_rows() const { return mz_; }

  /// Diagonal of the Schur-complement preconditioner in the ordering of pressure_is():
  /// -K^2 / (2 eta_c), the lumped viscosity-scaled pressure mass matrix (for constant eta the
  /// Schur complement of -div(2 eta D) is exactly -1/(2 eta) per Fourier mode). Pinned pressure
  /// (if any) gets the pinned row's value.
  void schur_preconditioner_diagonal(Vec diag_p) const;

  DM dm() const { return dm_; }
  Mat matrix() const { return A_; }
  /// Same as matrix() except that the velocity block drops the cross terms of tau_xz (dw/dx in the
  /// x-rows, du/dz in the z-rows): x-row -d/dx(2 eta du/dx) - d/dz(eta du/dz), z-row likewise. This
  /// block is two decoupled scalar diffusion operators (symmetric M-matrices) on which algebraic
  /// multigrid is optimal; the full block (symmetric gradient) is spectrally equivalent to it (Korn's
  /// inequality), but its u-w couplings defeat scalar AMG (measured: iterations x15 from 32^2 to 128^2).
  /// Null if not requested.
  Mat preconditioning_matrix() const { return P_; }
  IS velocity_is() const { return is_v_; }
  IS pressure_is() const { return is_p_; }
  const StaggeredGrid& grid() const { return grid_; }
  WallBc bottom() const { return bottom_; }
  WallBc top() const { return top_; }
  StokesPins pins() const { return pins_; }
  bool has_translation_null_space() const { return bottom_ == WallBc::free_slip && top_ == WallBc::free_slip; }
  double pressure_scale() const { return K_cont_; }
  MPI_Comm comm() const { return comm_; }

 private:
  StaggeredGrid grid_;
  WallBc bottom_, top_;
  StokesPins pins_;
  MPI_Comm comm_;
  petsc::Handle<DM, DMDestroy> dm_;
  petsc::Handle<Mat, MatDestroy> A_, P_;
  petsc::Handle<IS, ISDestroy> is_v_, is_p_;
  /// The rhs from forces given whole or as windows (fx null: no horizontal force).
  void fill_rhs(const ColumnWindow* fx, double fx_mean, const ColumnWindow& fz, Vec rhs) const;

  std::vector<double> eta_own_;  // last assembled viscosity of the own cells (for the Schur preconditioner)
  std::vector<double> eta_v_;    // vertex viscosities of the own rows' stencils (scratch of assemble)
  double K_cont_ = 1.0, K_bound_ = 1.0;
  int x0_ = 0, mx_ = 0, z0_ = 0, mz_ = 0;  // this rank's corner and extent on the DMStag
};

}  // namespace granrt::continuum
