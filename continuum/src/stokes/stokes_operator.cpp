// Assembly of the MAC-grid variable-viscosity Stokes operator on a DMStag.
// Equations, scaling and null-space treatment: see stokes/stokes_operator.hpp.
#include "granrt/continuum/stokes/stokes_operator.hpp"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "granrt/continuum/stokes/petsc_session.hpp"
#include "granrt/errors.hpp"

namespace granrt::continuum {

using petsc::check;

namespace {

DMStagStencil stencil(DMStagStencilLocation loc, PetscInt i, PetscInt j) {
  DMStagStencil s;
  s.loc = loc;
  s.i = i;
  s.j = j;
  s.k = 0;
  s.c = 0;
  return s;
}

/// One matrix row under construction: contributions to the same unknown are summed (PETSc's
/// INSERT_VALUES would keep only the last one), eliminated (Dirichlet-zero) columns are dropped.
struct Row {
  std::vector<DMStagStencil> cols;
  std::vector<PetscScalar> vals;
  void add(const DMStagStencil& s, double v) {
    for (std::size_t k = 0; k < cols.size(); ++k)
      if (cols[k].loc == s.loc && cols[k].i == s.i && cols[k].j == s.j) {
        vals[k] += v;
        return;
      }
    cols.push_back(s);
    vals.push_back(v);
  }
};

}  // namespace

StokesOperator::StokesOperator(const StaggeredGrid& grid, WallBc bottom, WallBc top, StokesPins pins,
                               MPI_Comm comm, bool with_preconditioning_matrix,
                               const std::vector<int>& columns_per_rank)
    : grid_(grid), bottom_(bottom), top_(top), pins_(pins), comm_(comm) {
  grid_.validate();
  if (pins_.translation && !has_translation_null_space())
    throw RunError("StokesOperator: pinning the horizontal translation needs free_slip on both walls");
  PetscSession::ensure_initialized();

  // dof: 0 per vertex, 1 per edge (LEFT edge = x-face holding u, DOWN edge = z-face holding w),
  // 1 per element (p). Periodic in x: the x-face i = nx is the ghost of x-face 0.
  std::vector<PetscInt> lx(columns_per_rank.begin(), columns_per_rank.end());
  check(DMStagCreate2d(comm_, DM_BOUNDARY_PERIODIC, DM_BOUNDARY_NONE, grid_.nx, grid_.nz,
                       lx.empty() ? PETSC_DECIDE : static_cast<PetscInt>(lx.size()), lx.empty() ? PETSC_DECIDE : 1, 0,
                       1, 1, DMSTAG_STENCIL_BOX, 1, lx.empty() ? nullptr : lx.data(), nullptr, dm_.out()),
        "DMStagCreate2d");
  check(DMSetUp(dm_), "DMSetUp(stokes)");
  {
    PetscInt x0, z0, mx, mz;
    check(DMStagGetCorners(dm_, &x0, &z0, nullptr, &mx, &mz, nullptr, nullptr, nullptr, nullptr), "DMStagGetCorners");
    x0_ = static_cast<int>(x0);
    z0_ = static_cast<int>(z0);
    mx_ = static_cast<int>(mx);
    mz_ = static_cast<int>(mz);
  }
  check(DMStagSetUniformCoordinatesProduct(dm_, 0.0, grid_.width, 0.0, grid_.height, 0.0, 0.0),
        "DMStagSetUniformCoordinatesProduct");
  check(DMCreateMatrix(dm_, A_.out()), "DMCreateMatrix(stokes)");
  check(MatSetOption(A_, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE), "MatSetOption");
  if (with_preconditioning_matrix) check(DMCreateMatrix(dm_, P_.out()), "DMCreateMatrix(stokes preconditioner)");

  // Index sets of the velocity and pressure unknowns, in global (PETSc) numbering: mark the
  // element dofs in a vector and read the marks back over the owned range.
  petsc::Handle<Vec, VecDestroy> mark, mark_local;
  check(DMCreateGlobalVector(dm_, mark.out()), "DMCreateGlobalVector");
  check(DMCreateLocalVector(dm_, mark_local.out()), "DMCreateLocalVector");
  check(VecSet(mark_local, 0.0), "VecSet");
  {
    PetscInt x0, z0, mx, mz, slot_p;
    check(DMStagGetCorners(dm_, &x0, &z0, nullptr, &mx, &mz, nullptr, nullptr, nullptr, nullptr), "DMStagGetCorners");
    check(DMStagGetLocationSlot(dm_, DMSTAG_ELEMENT, 0, &slot_p), "DMStagGetLocationSlot");
    PetscScalar*** a;
    check(DMStagVecGetArray(dm_, mark_local, &a), "DMStagVecGetArray");
    for (PetscInt j = z0; j < z0 + mz; ++j)
      for (PetscInt i = x0; i < x0 + mx; ++i) a[j][i][slot_p] = 1.0;
    check(DMStagVecRestoreArray(dm_, mark_local, &a), "DMStagVecRestoreArray");
  }
  check(DMLocalToGlobal(dm_, mark_local, INSERT_VALUES, mark), "DMLocalToGlobal");
  PetscInt lo, hi;
  check(VecGetOwnershipRange(mark, &lo, &hi), "VecGetOwnershipRange");
  std::vector<PetscInt> idx_v, idx_p;
  const PetscScalar* m;
  check(VecGetArrayRead(mark, &m), "VecGetArrayRead");
  for (PetscInt k = lo; k < hi; ++k) (PetscRealPart(m[k - lo]) > 0.5 ? idx_p : idx_v).push_back(k);
  check(VecRestoreArrayRead(mark, &m), "VecRestoreArrayRead");
  check(ISCreateGeneral(comm_, static_cast<PetscInt>(idx_v.size()), idx_v.data(), PETSC_COPY_VALUES, is_v_.out()),
        "ISCreateGeneral(velocity)");
  check(ISCreateGeneral(comm_, static_cast<PetscInt>(idx_p.size()), idx_p.data(), PETSC_COPY_VALUES, is_p_.out()),
        "ISCreateGeneral(pressure)");
}

void StokesOperator::assemble(const std::vector<double>& eta_centre, VertexViscosityMean mean) {
  const StaggeredGrid& g = grid_;
  if (eta_centre.size() != g.cells())
    throw RunError("Stokes: viscosity has " + std::to_string(eta_centre.size()) + " values, grid has " +
                   std::to_string(g.cells()) + " cells");
  assemble(ColumnWindow::whole(eta_centre, g.nx), mean);
}

void StokesOperator::assemble(const ColumnWindow& eta_centre, VertexViscosityMean mean) {
  const StaggeredGrid& g = grid_;
  // The cells this rank reads: its columns and one each side (the vertex viscosities and
  // tau_xx of its rows), in its rows; every cell when one rank holds the whole grid.
  int size = 1;
  MPI_Comm_size(comm_, &size);
  const bool whole = mx_ == g.nx && mz_ == g.nz;
  const int i_lo = whole ? 0 : x0_ - 1, i_hi = whole ? g.nx : x0_ + mx_ + 1;  // [i_lo, i_hi), wrapped
  const int j_lo = whole ? 0 : std::max(0, z0_ - 1), j_hi = whole ? g.nz : std::min(g.nz, z0_ + mz_ + 1);
  double eta_min = INFINITY, eta_max = 0.0;
  std::string bad;
  for (int j = j_lo; j < j_hi && bad.empty(); ++j)
    for (int i = i_lo; i < i_hi; ++i) {
      const double e = eta_centre(i, j);
      if (!std::isfinite(e) || !(e > 0.0)) {
        bad = "Stokes: viscosity " + std::to_string(e) + " in cell " + std::to_string(g.wrap(i)) + "," +
              std::to_string(j) + " is not finite and positive";
        break;
      }
      eta_min = std::min(eta_min, e);
      eta_max = std::max(eta_max, e);
    }
  if (size > 1) {
    // min and max are exact, so every rank gets the whole grid's values (the scale must agree).
    double mm[3] = {eta_min, -eta_max, bad.empty() ? 0.0 : 1.0};
    MPI_Allreduce(MPI_IN_PLACE, mm, 2, MPI_DOUBLE, MPI_MIN, comm_);
    MPI_Allreduce(MPI_IN_PLACE, mm + 2, 1, MPI_DOUBLE, MPI_MAX, comm_);
    eta_min = mm[0];
    eta_max = -mm[1];
    if (bad.empty() && mm[2] > 0.0) bad = "Stokes: a viscosity on another rank is not finite and positive";
  }
  if (!bad.empty()) throw RunError(bad);
  // The own cells' viscosity, kept for the Schur preconditioner's diagonal.
  eta_own_.resize(static_cast<std::size_t>(mx_) * mz_);
  for (int j = z0_; j < z0_ + mz_; ++j)
    for (int i = x0_; i < x0_ + mx_; ++i)
      eta_own_[static_cast<std::size_t>(i - x0_) + static_cast<std::size_t>(mx_) * (j - z0_)] = eta_centre(i, j);
  const double dx = g.dx(), dz = g.dz(), h = 0.5 * (dx + dz);
  const double eta_ref = std::sqrt(eta_min * eta_max);
  K_cont_ = eta_ref / h;
  K_bound_ = eta_ref / (h * h);

  // Vertex viscosity from the cells touching the vertex (4 inside, 2 on a wall), at the vertices
  // this rank's rows use (its columns and the next one).
  const int v_lo = whole ? 0 : x0_, v_hi = whole ? g.nx : x0_ + mx_ + 1;
  const int v_columns = std::min(v_hi - v_lo, g.nx);
  eta_v_.resize(static_cast<std::size_t>(v_columns) * (g.nz + 1));
  const ColumnWindow eta_v{eta_v_.data(), v_lo, v_columns, g.nx};
  auto eta_v_at = [&](int i, int j) -> double& {
    return eta_v_[static_cast<std::size_t>(eta_v.column(i)) + static_cast<std::size_t>(v_columns) * j];
  };
  const int vj_lo = whole ? 0 : z0_, vj_hi = whole ? g.nz : std::min(g.nz, z0_ + mz_);
  for (int j = vj_lo; j <= vj_hi; ++j)
    for (int i = v_lo; i < v_hi; ++i) {
      double s = 0.0;
      int n = 0;
      for (int jc = j - 1; jc <= j; ++jc) {
        if (jc < 0 || jc >= g.nz) continue;
        for (int ic = i - 1; ic <= i; ++ic) {
          const double e = eta_centre(ic, jc);
          s += mean == VertexViscosityMean::harmonic ? 1.0 / e : mean == VertexViscosityMean::geometric ? std::log(e) : e;
          ++n;
        }
      }
      eta_v_at(i, j) = mean == VertexViscosityMean::harmonic    ? n / s
                              : mean == VertexViscosityMean::geometric ? std::exp(s / n)
                                                                       : s / n;
    }
  auto ec = [&](int i, int j) { return eta_centre(i, j); };
  auto ev = [&](int i, int j) { return eta_v(i, j); };

  // Unknowns (in DMStag ghosted coordinates; x index may be -1 or nx = periodic image).
  auto U = [](int i, int j) { return stencil(DMSTAG_LEFT, i, j); };
  auto W = [&](int i, int j) { return j == g.nz ? stencil(DMSTAG_UP, i, g.nz - 1) : stencil(DMSTAG_DOWN, i, j); };
  auto P = [](int i, int j) { return stencil(DMSTAG_ELEMENT, i, j); };
  auto eliminated = [&](const DMStagStencil& s) {
    const bool origin = g.wrap(s.i) == 0 && s.j == 0;
    switch (s.loc) {
      case DMSTAG_DOWN: return s.j == 0;  // bottom wall w
      case DMSTAG_UP: return true;        // top wall w
      case DMSTAG_LEFT: return pins_.translation && origin;
      case DMSTAG_ELEMENT: return pins_.pressure && origin;
      default: return false;
    }
  };
  auto add = [&](Row& r, const DMStagStencil& s, double v) {
    if (!eliminated(s)) r.add(s, v);
  };
  // factor * tau_xx(cell i, j), tau_xx = 2 eta_c du/dx
  auto add_tau_xx = [&](Row& r, int i, int j, double f) {
    const double c = 2.0 * ec(i, j) / dx * f;
    add(r, U(i + 1, j), c);
    add(r, U(i, j), -c);
  };
  // factor * tau_zz(cell i, j), tau_zz = 2 eta_c dw/dz
  auto add_tau_zz = [&](Row& r, int i, int j, double f) {
    const double c = 2.0 * ec(i, j) / dz * f;
    add(r, W(i, j + 1), c);
    add(r, W(i, j), -c);
  };
  // factor * tau_xz(vertex i, j), tau_xz = eta_v (du/dz + dw/dx); walls by their condition.
  // `keep_u`/`keep_w` select the du/dz and dw/dx parts (both for the operator; only the row's own
  // component for the decoupled preconditioning matrix).
  auto add_tau_xz = [&](Row& r, int i, int j, double f, bool keep_u, bool keep_w) {
    const double e = ev(i, j) * f;
    if (j == 0) {
      if (bottom_ == WallBc::no_slip && keep_u) add(r, U(i, 0), 2.0 * e / dz);  // u_ghost = -u(i,0), w = 0 on wall
      return;
    }
    if (j == g.nz) {
      if (top_ == WallBc::no_slip && keep_u) add(r, U(i, g.nz - 1), -2.0 * e / dz);
      return;
    }
    if (keep_u) {
      add(r, U(i, j), e / dz);
      add(r, U(i, j - 1), -e / dz);
    }
    if (keep_w) {
      add(r, W(i, j), e / dx);
      add(r, W(i - 1, j), -e / dx);
    }
  };

  PetscInt x0, z0, mx, mz;
  check(DMStagGetCorners(dm_, &x0, &z0, nullptr, &mx, &mz, nullptr, nullptr, nullptr, nullptr), "DMStagGetCorners");
  // The operator (coupled) and, if kept, the decoupled preconditioning matrix share one stencil code.
  for (const bool coupled : {true, false}) {
    Mat M = coupled ? A_.get() : P_.get();
    if (!M) continue;
    check(MatZeroEntries(M), "MatZeroEntries");
    auto set_row = [&](const DMStagStencil& row, const Row& r) {
      check(DMStagMatSetValuesStencil(dm_, M, 1, &row, static_cast<PetscInt>(r.cols.size()), r.cols.data(),
                                      r.vals.data(), INSERT_VALUES),
            "DMStagMatSetValuesStencil");
    };
    auto set_dirichlet = [&](const DMStagStencil& row) {
      Row r;
      r.add(row, K_bound_);
      set_row(row, r);
    };
    for (int j = z0; j < z0 + mz; ++j)
      for (int i = x0; i < x0 + mx; ++i) {
        // x-momentum on x-face (i, j): -(d tau_xx/dx + d tau_xz/dz) + dp/dx = f_x
        if (eliminated(U(i, j))) {
          set_dirichlet(U(i, j));
        } else {
          Row r;
          add_tau_xx(r, i, j, -1.0 / dx);
          add_tau_xx(r, i - 1, j, 1.0 / dx);
          add_tau_xz(r, i, j + 1, -1.0 / dz, true, coupled);
          add_tau_xz(r, i, j, 1.0 / dz, true, coupled);
          add(r, P(i, j), K_cont_ / dx);
          add(r, P(i - 1, j), -K_cont_ / dx);
          set_row(U(i, j), r);
        }
        // z-momentum on z-face (i, j): -(d tau_xz/dx + d tau_zz/dz) + dp/dz = f_z
        if (j == 0) {
          set_dirichlet(W(i, 0));
        } else {
          Row r;
          add_tau_xz(r, i + 1, j, -1.0 / dx, coupled, true);
          add_tau_xz(r, i, j, 1.0 / dx, coupled, true);
          add_tau_zz(r, i, j, -1.0 / dz);
          add_tau_zz(r, i, j - 1, 1.0 / dz);
          add(r, P(i, j), K_cont_ / dz);
          add(r, P(i, j - 1), -K_cont_ / dz);
          set_row(W(i, j), r);
        }
        if (j == g.nz - 1) set_dirichlet(W(i, g.nz));
        // continuity in cell (i, j), times K: -K div u = 0. The explicit zero diagonal keeps the
        // pressure diagonal in the sparsity pattern (direct solvers need the slot).
        if (eliminated(P(i, j))) {
          set_dirichlet(P(i, j));
        } else {
          Row r;
          add(r, U(i + 1, j), -K_cont_ / dx);
          add(r, U(i, j), K_cont_ / dx);
          add(r, W(i, j + 1), -K_cont_ / dz);
          add(r, W(i, j), K_cont_ / dz);
          r.add(P(i, j), 0.0);
          set_row(P(i, j), r);
        }
      }
    check(MatAssemblyBegin(M, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
    check(MatAssemblyEnd(M, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
  }
}

double StokesOperator::build_rhs(const std::vector<double>& fx, const std::vector<double>& fz, Vec rhs) const {
  const StaggeredGrid& g = grid_;
  if (fx.size() != g.x_faces() || fz.size() != g.z_faces())
    throw RunError("Stokes: force arrays have " + std::to_string(fx.size()) + " x-face and " +
                   std::to_string(fz.size()) + " z-face values, grid needs " + std::to_string(g.x_faces()) +
                   " and " + std::to_string(g.z_faces()));
  double fx_mean = 0.0;
  if (has_translation_null_space()) {
    for (double v : fx) fx_mean += v;
    fx_mean /= static_cast<double>(fx.size());
  }
  for (double v : fx)
    if (!std::isfinite(v)) throw RunError("Stokes: non-finite horizontal force");
  for (double v : fz)
    if (!std::isfinite(v)) throw RunError("Stokes: non-finite vertical (buoyancy) force");
  const ColumnWindow wx = ColumnWindow::whole(fx, g.nx);
  fill_rhs(&wx, fx_mean, ColumnWindow::whole(fz, g.nx), rhs);
  return fx_mean;
}

void StokesOperator::build_buoyancy_rhs_owned(const std::vector<double>& fz_owned, Vec rhs) const {
  const StaggeredGrid& g = grid_;
  if (mz_ != g.nz || fz_owned.size() != static_cast<std::size_t>(mx_) * (g.nz + 1))
    throw std::logic_error("StokesOperator::build_buoyancy_rhs_owned: not the own columns' z-faces of an x-slab");
  // Every rank must throw alike (the solve is collective): the finiteness is reduced.
  int bad = 0;
  for (double v : fz_owned)
    if (!std::isfinite(v)) {
      bad = 1;
      break;
    }
  MPI_Allreduce(MPI_IN_PLACE, &bad, 1, MPI_INT, MPI_MAX, comm_);
  if (bad) throw RunError("Stokes: non-finite vertical (buoyancy) force");
  fill_rhs(nullptr, 0.0, ColumnWindow{fz_owned.data(), x0_, mx_, g.nx}, rhs);
}

void StokesOperator::fill_rhs(const ColumnWindow* fx, double fx_mean, const ColumnWindow& fz, Vec rhs) const {
  petsc::Handle<Vec, VecDestroy> local;
  check(DMCreateLocalVector(dm_, local.out()), "DMCreateLocalVector");
  check(VecSet(local, 0.0), "VecSet");
  PetscInt x0, z0, mx, mz, su, sw;
  check(DMStagGetCorners(dm_, &x0, &z0, nullptr, &mx, &mz, nullptr, nullptr, nullptr, nullptr), "DMStagGetCorners");
  check(DMStagGetLocationSlot(dm_, DMSTAG_LEFT, 0, &su), "DMStagGetLocationSlot");
  check(DMStagGetLocationSlot(dm_, DMSTAG_DOWN, 0, &sw), "DMStagGetLocationSlot");
  PetscScalar*** a;
  check(DMStagVecGetArray(dm_, local, &a), "DMStagVecGetArray");
  for (int j = z0; j < z0 + mz; ++j)
    for (int i = x0; i < x0 + mx; ++i) {
      const bool pinned_u = pins_.translation && i == 0 && j == 0;
      a[j][i][su] = pinned_u ? 0.0 : (fx ? (*fx)(i, j) : 0.0) - fx_mean;
      a[j][i][sw] = j == 0 ? 0.0 : fz(i, j);  // wall rows: w = 0
      // top-wall w (UP slot) and continuity rows stay zero
    }
  check(DMStagVecRestoreArray(dm_, local, &a), "DMStagVecRestoreArray");
  check(DMLocalToGlobal(dm_, local, INSERT_VALUES, rhs), "DMLocalToGlobal(rhs)");
}

void StokesOperator::extract(Vec solution, std::vector<double>& u, std::vector<double>& w, std::vector<double>& p,
                             bool replicate) const {
  const StaggeredGrid& g = grid_;
  if (replicate) {
    u.assign(g.x_faces(), 0.0);
    w.assign(g.z_faces(), 0.0);
    p.assign(g.cells(), 0.0);
  } else {
    if (mz_ != g.nz) throw std::logic_error("StokesOperator::extract: own columns of a grid split in z");
    u.assign(static_cast<std::size_t>(mx_) * g.nz, 0.0);
    w.assign(static_cast<std::size_t>(mx_) * (g.nz + 1), 0.0);  // the top wall's w stays zero
    p.assign(static_cast<std::size_t>(mx_) * g.nz, 0.0);
  }
  // Whole fields: index i + nx j; own columns: (i - x0) + mx j.
  const int stride = replicate ? g.nx : mx_, shift = replicate ? 0 : x0_;
  petsc::Handle<Vec, VecDestroy> local;
  check(DMCreateLocalVector(dm_, local.out()), "DMCreateLocalVector");
  check(DMGlobalToLocal(dm_, solution, INSERT_VALUES, local), "DMGlobalToLocal");
  PetscInt x0, z0, mx, mz, su, sw, sp;
  check(DMStagGetCorners(dm_, &x0, &z0, nullptr, &mx, &mz, nullptr, nullptr, nullptr, nullptr), "DMStagGetCorners");
  check(DMStagGetLocationSlot(dm_, DMSTAG_LEFT, 0, &su), "DMStagGetLocationSlot");
  check(DMStagGetLocationSlot(dm_, DMSTAG_DOWN, 0, &sw), "DMStagGetLocationSlot");
  check(DMStagGetLocationSlot(dm_, DMSTAG_ELEMENT, 0, &sp), "DMStagGetLocationSlot");
  const PetscScalar* const* const* a;
  check(DMStagVecGetArrayRead(dm_, local, &a), "DMStagVecGetArrayRead");
  for (int j = z0; j < z0 + mz; ++j)
    for (int i = x0; i < x0 + mx; ++i) {
      const std::size_t at = static_cast<std::size_t>(i - shift) + static_cast<std::size_t>(stride) * j;
      u[at] = PetscRealPart(a[j][i][su]);
      w[at] = PetscRealPart(a[j][i][sw]);
      p[at] = K_cont_ * PetscRealPart(a[j][i][sp]);
    }
  check(DMStagVecRestoreArrayRead(dm_, local, &a), "DMStagVecRestoreArrayRead");
  // Each value was written by exactly one rank: summing replicates the fields everywhere.
  int size = 1;
  MPI_Comm_size(comm_, &size);
  if (replicate && size > 1) {
    for (auto* f : {&u, &w, &p})
      check(MPI_Allreduce(MPI_IN_PLACE, f->data(), static_cast<int>(f->size()), MPI_DOUBLE, MPI_SUM, comm_) == MPI_SUCCESS
                ? 0
                : PETSC_ERR_MPI,
            "MPI_Allreduce(stokes fields)");
  }
}

void StokesOperator::schur_preconditioner_diagonal(Vec diag_p) const {
  if (eta_own_.size() != static_cast<std::size_t>(mx_) * mz_ || eta_own_.empty())
    throw RunError("Stokes: Schur preconditioner requested before assembly");
  petsc::Handle<Vec, VecDestroy> full, local;
  check(DMCreateGlobalVector(dm_, full.out()), "DMCreateGlobalVector");
  check(DMCreateLocalVector(dm_, local.out()), "DMCreateLocalVector");
  check(VecSet(local, 0.0), "VecSet");
  PetscInt x0, z0, mx, mz, sp;
  check(DMStagGetCorners(dm_, &x0, &z0, nullptr, &mx, &mz, nullptr, nullptr, nullptr, nullptr), "DMStagGetCorners");
  check(DMStagGetLocationSlot(dm_, DMSTAG_ELEMENT, 0, &sp), "DMStagGetLocationSlot");
  PetscScalar*** a;
  check(DMStagVecGetArray(dm_, local, &a), "DMStagVecGetArray");
  for (int j = z0; j < z0 + mz; ++j)
    for (int i = x0; i < x0 + mx; ++i) {
      const bool pinned = pins_.pressure && i == 0 && j == 0;
      a[j][i][sp] = pinned ? K_bound_ : -K_cont_ * K_cont_ / (2.0 * eta_own_[static_cast<std::size_t>(i - x0) + static_cast<std::size_t>(mx) * (j - z0)]);
    }
  check(DMStagVecRestoreArray(dm_, local, &a), "DMStagVecRestoreArray");
  check(DMLocalToGlobal(dm_, local, INSERT_VALUES, full), "DMLocalToGlobal");
  Vec sub;
  check(VecGetSubVector(full, is_p_, &sub), "VecGetSubVector");
  check(VecCopy(sub, diag_p), "VecCopy");
  check(VecRestoreSubVector(full, is_p_, &sub), "VecRestoreSubVector");
}

}  // namespace granrt::continuum
