// KSP configuration (direct / fieldsplit-Schur iterative), null-space handling and normalisation
// of the transverse Stokes solve. See stokes/stokes_solver.hpp.
#include "granrt/continuum/stokes/stokes_solver.hpp"

#include <petscksp.h>

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "granrt/continuum/stokes/petsc_session.hpp"
#include "granrt/errors.hpp"

namespace granrt::continuum {

using petsc::check;
using petsc::OptionsScope;

StokesSolverType parse_stokes_solver_type(const std::string& text, const std::string& key) {
  if (text == "direct") return StokesSolverType::direct;
  if (text == "iterative") return StokesSolverType::iterative;
  if (text == "auto") return StokesSolverType::automatic;
  throw InputError(key + " = \"" + text + "\": expected \"direct\", \"iterative\" or \"auto\"");
}

namespace {

std::string join(const std::vector<std::string>& args) {
  std::string s;
  for (const auto& a : args) {
    if (!s.empty()) s += ' ';
    s += a;
  }
  return s;
}

}  // namespace

struct StokesSolver::Impl {
  StaggeredGrid grid;
  StokesSolverOptions opt;
  bool direct = true;
  std::unique_ptr<StokesOperator> op;
  petsc::Handle<KSP, KSPDestroy> ksp;
  petsc::Handle<Mat, MatDestroy> schur_pre;  // diagonal, pressure split ordering
  petsc::Handle<Vec, VecDestroy> x, b, r, diag_p;
  petsc::Handle<PetscOptions, PetscOptionsDestroy> options;
  std::string method;
  StokesSolveReport report;
  std::vector<double> fx_zero;  // x-face forces of a buoyancy-only solve of the whole fields
  std::vector<double> fz_owned;  // z-face forces of a distributed solve (own columns)
  // Preconditioner reuse and warm start (iterative path only).
  std::vector<double> eta_setup;  // own cells' viscosity at the last preconditioner set-up (empty: none yet)
  int setup_iterations = 0;       // iterations of the solve right after that set-up
  bool force_setup = true;
  bool have_guess = false;
  // Direct path: a kept LU factorisation of an earlier viscosity preconditions FGMRES on the current
  // operator (only when the configured solver is the default preonly + LU).
  bool direct_reuse = false;

  void reset() {
    eta_setup.clear();
    force_setup = true;
    have_guess = false;
    check(VecSet(x, 0.0), "VecSet(x)");
  }

  /// The viscosity of this rank's own cells (its block of the split), index (i - x0) + mx (j - z0).
  void own_cells(const ColumnWindow& eta, std::vector<double>& own) const {
    const int x0 = op->first_column(), mx = op->owned_columns(), z0 = op->first_row(), mz = op->owned_rows();
    own.resize(static_cast<std::size_t>(mx) * mz);
    for (int j = 0; j < mz; ++j)
      for (int i = 0; i < mx; ++i) own[static_cast<std::size_t>(i) + static_cast<std::size_t>(mx) * j] = eta(x0 + i, z0 + j);
  }

  /// Decide whether the kept preconditioner is still good for viscosity `eta`: each rank judges its
  /// own cells. Over several ranks it is kept only if every rank would keep it: the ranks must take
  /// the same branch of the collective solve (with replicated fields this is the judgement of the
  /// whole grid; with a distributed solve no rank has another's viscosity).
  bool can_reuse(const ColumnWindow& eta) {
    if ((direct && !direct_reuse) || force_setup || eta_setup.empty() || !(opt.reuse_preconditioner_max_change > 0))
      return false;
    const double max_change = opt.reuse_preconditioner_max_change;
    own_cells(eta, eta_own);
    int keep = 1;
    for (std::size_t j = 0; j < eta_own.size() && keep; ++j)
      if (std::fabs(eta_own[j] / eta_setup[j] - 1.0) > max_change) keep = 0;
    int size = 1;
    MPI_Comm_size(opt.comm, &size);
    if (size > 1) MPI_Allreduce(MPI_IN_PLACE, &keep, 1, MPI_INT, MPI_MIN, opt.comm);
    return keep != 0;
  }
  std::vector<double> eta_own;  // scratch of can_reuse

  Impl(const StaggeredGrid& g, const StokesSolverOptions& o) : grid(g), opt(o) {
    grid.validate();
    PetscSession::ensure_initialized();
    direct = opt.type == StokesSolverType::direct ||
             (opt.type == StokesSolverType::automatic && grid.cells() <= opt.auto_direct_max_cells);
    StokesPins pins;
    pins.pressure = direct;  // LU needs a non-singular matrix; Krylov handles the constant via MatNullSpace
    // The translation is pinned in both paths: it is also a null vector of the velocity block, which
    // an AMG coarse-grid LU could not factor.
    pins.translation = opt.bottom == WallBc::free_slip && opt.top == WallBc::free_slip;
    op = std::make_unique<StokesOperator>(grid, opt.bottom, opt.top, pins, opt.comm, !direct, opt.columns_per_rank);

    check(PetscOptionsCreate(options.out()), "PetscOptionsCreate");
    std::string defaults;
    if (!direct) {
      // Sub-solver defaults (these objects only exist after set-up, so they are set as options).
      const bool hypre = PetscDefined(HAVE_HYPRE);
      defaults =
          "-stokes_fieldsplit_v_ksp_type preonly -stokes_fieldsplit_p_ksp_type preonly "
          "-stokes_fieldsplit_p_pc_type jacobi ";
      defaults += hypre ? "-stokes_fieldsplit_v_pc_type hypre -stokes_fieldsplit_v_pc_hypre_type boomeramg "
                        : "-stokes_fieldsplit_v_pc_type gamg ";
      method = std::string("iterative:fgmres+fieldsplit_schur(") + (hypre ? "boomeramg" : "gamg") + ")";
    }
    check(PetscOptionsInsertString(options, defaults.c_str()), "PetscOptionsInsertString(defaults)");
    const std::string user = join(opt.petsc_args);
    check(PetscOptionsInsertString(options, user.c_str()), "PetscOptionsInsertString(petsc_args)");

    check(DMCreateGlobalVector(op->dm(), x.out()), "DMCreateGlobalVector");
    check(VecDuplicate(x, b.out()), "VecDuplicate");
    check(VecDuplicate(x, r.out()), "VecDuplicate");

    check(KSPCreate(opt.comm, ksp.out()), "KSPCreate");
    check(KSPSetOptionsPrefix(ksp, "stokes_"), "KSPSetOptionsPrefix");
    check(KSPSetOperators(ksp, op->matrix(), direct ? op->matrix() : op->preconditioning_matrix()),
          "KSPSetOperators");
    PC pc;
    check(KSPGetPC(ksp, &pc), "KSPGetPC");
    if (direct) {
      check(KSPSetType(ksp, KSPPREONLY), "KSPSetType(preonly)");
      check(PCSetType(pc, PCLU), "PCSetType(lu)");
      const char* package = MATSOLVERPETSC;
      // UMFPACK is deliberately not a fallback: on this saddle-point matrix (PETSc 3.18 interface) it
      // returned a wrong solution (relative residual 0.7) without reporting an error.
      for (const char* candidate : {MATSOLVERMUMPS, MATSOLVERSUPERLU}) {
        PetscBool ok = PETSC_FALSE;
        check(MatGetFactorAvailable(op->matrix(), candidate, MAT_FACTOR_LU, &ok), "MatGetFactorAvailable");
        if (ok) {
          package = candidate;
          break;
        }
      }
      check(PCFactorSetMatSolverType(pc, package), "PCFactorSetMatSolverType");
      // PETSc's own LU does not pivot: move the zero pressure diagonal out of the way.
      if (std::string(package) == MATSOLVERPETSC)
        check(PCFactorReorderForNonzeroDiagonal(pc, 1e-12), "PCFactorReorderForNonzeroDiagonal");
      method = std::string("direct:") + package;
    } else {
      check(KSPSetType(ksp, KSPFGMRES), "KSPSetType(fgmres)");
      check(KSPGMRESSetRestart(ksp, 100), "KSPGMRESSetRestart");
      check(KSPSetTolerances(ksp, opt.rtol, 0.0, PETSC_DEFAULT, opt.max_iterations), "KSPSetTolerances");
      check(PCSetType(pc, PCFIELDSPLIT), "PCSetType(fieldsplit)");
      check(PCFieldSplitSetIS(pc, "v", op->velocity_is()), "PCFieldSplitSetIS(v)");
      check(PCFieldSplitSetIS(pc, "p", op->pressure_is()), "PCFieldSplitSetIS(p)");
      check(PCFieldSplitSetType(pc, PC_COMPOSITE_SCHUR), "PCFieldSplitSetType");
      check(PCFieldSplitSetSchurFactType(pc, PC_FIELDSPLIT_SCHUR_FACT_UPPER), "PCFieldSplitSetSchurFactType");
      // Schur preconditioner: diagonal matrix on the pressure split.
      PetscInt n_local, n_global;
      check(ISGetLocalSize(op->pressure_is(), &n_local), "ISGetLocalSize");
      check(ISGetSize(op->pressure_is(), &n_global), "ISGetSize");
      check(MatCreateAIJ(opt.comm, n_local, n_local, n_global, n_global, 1, nullptr, 0, nullptr, schur_pre.out()),
            "MatCreateAIJ(schur)");
      PetscInt lo, hi;
      check(MatGetOwnershipRange(schur_pre, &lo, &hi), "MatGetOwnershipRange");
      for (PetscInt k = lo; k < hi; ++k) check(MatSetValue(schur_pre, k, k, 1.0, INSERT_VALUES), "MatSetValue");
      check(MatAssemblyBegin(schur_pre, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
      check(MatAssemblyEnd(schur_pre, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
      check(MatCreateVecs(schur_pre, diag_p.out(), nullptr), "MatCreateVecs");
      check(PCFieldSplitSetSchurPre(pc, PC_FIELDSPLIT_SCHUR_PRE_USER, schur_pre), "PCFieldSplitSetSchurPre");
      // Constant pressure (in the scaled unknown) as the null space of the full operator.
      petsc::Handle<Vec, VecDestroy> constant_p;
      check(VecDuplicate(x, constant_p.out()), "VecDuplicate");
      check(VecSet(constant_p, 0.0), "VecSet");
      check(VecISSet(constant_p, op->pressure_is(), 1.0), "VecISSet");
      check(VecNormalize(constant_p, nullptr), "VecNormalize");
      petsc::Handle<MatNullSpace, MatNullSpaceDestroy> ns;
      Vec basis = constant_p.get();
      check(MatNullSpaceCreate(opt.comm, PETSC_FALSE, 1, &basis, ns.out()), "MatNullSpaceCreate");
      check(MatSetNullSpace(op->matrix(), ns), "MatSetNullSpace");
    }
    OptionsScope scope(options);
    check(KSPSetFromOptions(ksp), "KSPSetFromOptions");
    if (direct) {
      KSPType kt;
      PCType pt;
      check(KSPGetType(ksp, &kt), "KSPGetType");
      check(PCGetType(pc, &pt), "PCGetType");
      direct_reuse = kt && pt && std::string(kt) == KSPPREONLY && std::string(pt) == PCLU &&
                     opt.reuse_preconditioner_max_change > 0;
    }
  }

  /// The null-space normalisation on distributed fields: the means over the whole grid from each
  /// rank's sums over its own columns.
  void normalise_owned_columns(SlabStokesFlow& out) const {
    double sums[3] = {0.0, 0.0, 0.0};  // p, u, non-finite u count
    for (std::size_t j = 0; j < out.p.size(); ++j) {
      sums[0] += out.p[j];
      sums[1] += out.u[j];
      if (!std::isfinite(out.u[j])) sums[2] += 1.0;
    }
    MPI_Allreduce(MPI_IN_PLACE, sums, 3, MPI_DOUBLE, MPI_SUM, opt.comm);
    if (sums[2] > 0.0) throw RunError("Stokes solve (" + method + "): non-finite velocity");
    const double n = static_cast<double>(grid.cells());
    const double p_mean = sums[0] / n, u_mean = op->has_translation_null_space() ? sums[1] / n : 0.0;
    for (std::size_t j = 0; j < out.p.size(); ++j) {
      out.p[j] -= p_mean;
      out.u[j] -= u_mean;
    }
  }

  /// What actually ran (PETSc options may have replaced the defaults): "direct:<package>" or
  /// "iterative:<ksp>+<pc>[(<velocity-block pc>)]".
  std::string describe_method() const {
    PC pc;
    check(KSPGetPC(ksp, &pc), "KSPGetPC");
    KSPType kt;
    PCType pt;
    check(KSPGetType(ksp, &kt), "KSPGetType");
    check(PCGetType(pc, &pt), "PCGetType");
    const std::string k = kt ? kt : "?", p = pt ? pt : "?";
    if (direct && (k == KSPPREONLY || (direct_reuse && k == KSPFGMRES)) && (p == PCLU || p == PCCHOLESKY)) {
      MatSolverType package = nullptr;
      check(PCFactorGetMatSolverType(pc, &package), "PCFactorGetMatSolverType");
      return std::string("direct:") + (package ? package : "?");
    }
    std::string m = std::string(direct ? "direct-path:" : "iterative:") + k + "+" + p;
    if (p == PCFIELDSPLIT) {
      KSP* sub = nullptr;
      PetscInt n = 0;
      check(PCFieldSplitGetSubKSP(pc, &n, &sub), "PCFieldSplitGetSubKSP");
      if (n > 0) {
        PC sub_pc;
        PCType sub_type;
        check(KSPGetPC(sub[0], &sub_pc), "KSPGetPC(sub)");
        check(PCGetType(sub_pc, &sub_type), "PCGetType(sub)");
        m += std::string("(v:") + (sub_type ? sub_type : "?") + ")";
      }
      check(PetscFree(sub), "PetscFree");
    }
    return m;
  }

  /// Whole fields on every rank (replicated), index i + nx j.
  void solve(const std::vector<double>& eta, const std::vector<double>& fx, const std::vector<double>& fz,
             StokesFlow& out) {
    const auto t0 = std::chrono::steady_clock::now();
    op->assemble(eta, opt.vertex_viscosity);
    report = StokesSolveReport{};
    report.method = method;
    report.removed_mean_force_x = op->build_rhs(fx, fz, b);
    solve_assembled(ColumnWindow::whole(eta, grid.nx));
    out.grid = grid;
    op->extract(x, out.u, out.w, out.p, true);
    // Normalisation of the null space: mean p = 0; mean u = 0 with free slip on both walls.
    auto remove_mean = [](std::vector<double>& f) {
      double m = 0.0;
      for (double v : f) m += v;
      m /= static_cast<double>(f.size());
      for (double& v : f) v -= m;
    };
    remove_mean(out.p);
    if (op->has_translation_null_space()) remove_mean(out.u);
    for (double v : out.u)
      if (!std::isfinite(v)) throw RunError("Stokes solve (" + method + "): non-finite velocity");
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  /// Distributed buoyancy-only solve on the own columns (StokesSolver::solve_owned_columns).
  void solve_owned(const ColumnWindow& eta, const std::vector<double>& fz, SlabStokesFlow& out) {
    const auto t0 = std::chrono::steady_clock::now();
    op->assemble(eta, opt.vertex_viscosity);
    report = StokesSolveReport{};
    report.method = method;
    op->build_buoyancy_rhs_owned(fz, b);
    solve_assembled(eta);
    out.first = op->first_column();
    out.columns = op->owned_columns();
    op->extract(x, out.u, out.w, out.p, false);
    normalise_owned_columns(out);
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  /// The KSP solve of the assembled operator and rhs b into x, with the preconditioner reuse
  /// decision for viscosity eta and the residual checks.
  void solve_assembled(const ColumnWindow& eta) {
    const bool reuse = can_reuse(eta);
    report.preconditioner_reused = reuse;
    if (schur_pre && !reuse) {
      op->schur_preconditioner_diagonal(diag_p);
      check(MatDiagonalSet(schur_pre, diag_p, INSERT_VALUES), "MatDiagonalSet(schur)");
    }
    {
      OptionsScope scope(options);
      check(KSPSetOperators(ksp, op->matrix(), direct ? op->matrix() : op->preconditioning_matrix()),
            "KSPSetOperators");
      if (direct_reuse) {
        // Fresh factorisation: the plain direct solve. Kept factorisation: FGMRES (right
        // preconditioned, so the test is on the true residual, relative to ||b||) from the previous
        // solution, preconditioned by the old LU.
        check(KSPSetType(ksp, reuse ? KSPFGMRES : KSPPREONLY), "KSPSetType");
        if (reuse) {
          check(KSPSetTolerances(ksp, opt.rtol, 0.0, PETSC_DEFAULT, opt.max_iterations), "KSPSetTolerances");
          check(KSPSetInitialGuessNonzero(ksp, opt.warm_start ? PETSC_TRUE : PETSC_FALSE), "KSPSetInitialGuessNonzero");
          if (!opt.warm_start) check(VecSet(x, 0.0), "VecSet(x)");
        } else {
          check(KSPSetInitialGuessNonzero(ksp, PETSC_FALSE), "KSPSetInitialGuessNonzero");
        }
        check(KSPSetReusePreconditioner(ksp, reuse ? PETSC_TRUE : PETSC_FALSE), "KSPSetReusePreconditioner");
      }
      if (!direct) {
        check(KSPSetReusePreconditioner(ksp, reuse ? PETSC_TRUE : PETSC_FALSE), "KSPSetReusePreconditioner");
        const bool warm = opt.warm_start && have_guess;
        if (!warm) check(VecSet(x, 0.0), "VecSet(x)");
        check(KSPSetInitialGuessNonzero(ksp, warm ? PETSC_TRUE : PETSC_FALSE), "KSPSetInitialGuessNonzero");
      }
      check(KSPSolve(ksp, b, x), "KSPSolve(stokes)");
    }
    KSPConvergedReason reason;
    check(KSPGetConvergedReason(ksp, &reason), "KSPGetConvergedReason");
    PetscInt its = 0;
    check(KSPGetIterationNumber(ksp, &its), "KSPGetIterationNumber");
    report.iterations = static_cast<int>(its);
    report.converged_reason = KSPConvergedReasons[reason];
    if (direct_reuse) {
      if (!reuse) {
        own_cells(eta, eta_setup);
        force_setup = false;
      } else if (report.iterations > opt.reuse_direct_max_iterations) {
        force_setup = true;  // refactor at the next solve
      }
    } else if (!direct) {
      if (!reuse) {
        own_cells(eta, eta_setup);
        setup_iterations = report.iterations;
        force_setup = false;
      } else if (report.iterations > opt.reuse_max_iteration_growth * setup_iterations + 2) {
        force_setup = true;  // the kept preconditioner has aged: set it up afresh at the next solve
      }
      have_guess = reason > 0;
    }
    if (reason < 0)
      throw RunError("Stokes solve (" + method + ") did not converge: " + report.converged_reason + " after " +
                     std::to_string(its) + " iterations");
    // True residual of the scaled system (independent of the preconditioner side).
    PetscReal nb = 0, nr = 0;
    check(MatMult(op->matrix(), x, r), "MatMult");
    check(VecAYPX(r, -1.0, b), "VecAYPX");
    check(VecNorm(r, NORM_2, &nr), "VecNorm");
    check(VecNorm(b, NORM_2, &nb), "VecNorm");
    report.relative_residual = nb > 0 ? nr / nb : nr;
    report.method = describe_method();
    if (direct) {
      // A backward-stable LU leaves a residual near round-off; anything large means a factorisation
      // that went wrong silently (seen with UMFPACK), which must not pass as a solution.
      if (!(report.relative_residual < 1e-6))
        throw RunError("Stokes solve (" + report.method + "): relative residual " +
                       std::to_string(report.relative_residual) + " after a direct solve");
    }
  }
};

StokesSolver::StokesSolver(const StaggeredGrid& grid, const StokesSolverOptions& options)
    : impl_(std::make_unique<Impl>(grid, options)) {}
StokesSolver::~StokesSolver() = default;
StokesSolver::StokesSolver(StokesSolver&&) noexcept = default;
StokesSolver& StokesSolver::operator=(StokesSolver&&) noexcept = default;

std::vector<double> StokesSolver::centre_to_z_faces(const StaggeredGrid& g, const std::vector<double>& f) {
  if (f.size() != g.cells())
    throw RunError("Stokes: buoyancy has " + std::to_string(f.size()) + " values, grid has " +
                   std::to_string(g.cells()) + " cells");
  std::vector<double> fz(g.z_faces(), 0.0);
  for (int j = 1; j < g.nz; ++j)
    for (int i = 0; i < g.nx; ++i) fz[g.z_face(i, j)] = 0.5 * (f[g.cell(i, j - 1)] + f[g.cell(i, j)]);
  return fz;
}

void StokesSolver::solve_owned_columns(const std::vector<double>& eta_window, const std::vector<double>& buoyancy,
                                       SlabStokesFlow& out) {
  Impl& im = *impl_;
  const StaggeredGrid& g = im.grid;
  const int i0 = im.op->first_column(), mx = im.op->owned_columns();
  if (im.op->owned_rows() != g.nz)
    throw std::logic_error("StokesSolver::solve_owned_columns: the grid is split in z (set columns_per_rank)");
  if (buoyancy.size() != static_cast<std::size_t>(mx) * g.nz || eta_window.size() != static_cast<std::size_t>(mx + 2) * g.nz)
    throw std::logic_error("StokesSolver::solve_owned_columns: the fields are not this rank's columns");
  // z-face force of the own columns (as centre_to_z_faces); the wall faces stay zero.
  im.fz_owned.assign(static_cast<std::size_t>(mx) * (g.nz + 1), 0.0);
  for (int j = 1; j < g.nz; ++j)
    for (int i = 0; i < mx; ++i)
      im.fz_owned[static_cast<std::size_t>(i) + static_cast<std::size_t>(mx) * j] =
          0.5 * (buoyancy[static_cast<std::size_t>(i) + static_cast<std::size_t>(mx) * (j - 1)] +
                 buoyancy[static_cast<std::size_t>(i) + static_cast<std::size_t>(mx) * j]);
  im.solve_owned(ColumnWindow{eta_window.data(), i0 - 1, mx + 2, g.nx}, im.fz_owned, out);
}

int StokesSolver::first_column() const { return impl_->op->first_column(); }
int StokesSolver::owned_columns() const { return impl_->op->owned_columns(); }

void StokesSolver::solve(const std::vector<double>& eta, const std::vector<double>& buoyancy, StokesFlow& out) {
  impl_->fx_zero.assign(impl_->grid.x_faces(), 0.0);
  impl_->solve(eta, impl_->fx_zero, centre_to_z_faces(impl_->grid, buoyancy), out);
}

StokesFlow StokesSolver::solve(const std::vector<double>& eta, const std::vector<double>& buoyancy) {
  StokesFlow out;
  solve(eta, buoyancy, out);
  return out;
}

void StokesSolver::solve_with_face_forces(const std::vector<double>& eta, const std::vector<double>& fx,
                                          const std::vector<double>& fz, StokesFlow& out) {
  impl_->solve(eta, fx, fz, out);
}

StokesFlow StokesSolver::solve_with_face_forces(const std::vector<double>& eta, const std::vector<double>& fx,
                                                const std::vector<double>& fz) {
  StokesFlow out;
  solve_with_face_forces(eta, fx, fz, out);
  return out;
}

const StokesSolveReport& StokesSolver::last_report() const { return impl_->report; }
void StokesSolver::reset() { impl_->reset(); }
bool StokesSolver::direct() const { return impl_->direct; }
const StaggeredGrid& StokesSolver::grid() const { return impl_->grid; }
const StokesSolverOptions& StokesSolver::options() const { return impl_->opt; }

}  // namespace granrt::continuum
