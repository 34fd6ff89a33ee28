// Solver-level properties of the transverse Stokes solve: the iterative (fieldsplit Schur + AMG)
// path matches the direct one and needs a mesh-independent number of iterations; the null spaces
// (constant pressure; uniform translation with free slip on both walls) are handled, and forces
// the Stokes balance cannot carry (uniform horizontal force between free-slip walls) or carries
// by pressure alone (uniform buoyancy) give the documented answers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "granrt/continuum/stokes/petsc_session.hpp"
#include "granrt/continuum/stokes/stokes_solver.hpp"
#include "granrt/errors.hpp"

namespace {

using namespace granrt::continuum;
constexpr double kPi = std::numbers::pi;

/// Viscosity varying smoothly by a factor `contrast` (exp of a sum of modes), aspect W = 2H.
std::vector<double> viscosity(const StaggeredGrid& g, double contrast) {
  std::vector<double> eta(g.cells());
  const double a = std::log(contrast) / 4.0;  // exponent spans [-2a, 2a]
  for (int j = 0; j < g.nz; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double x = g.x_centre(i) / g.width, z = g.z_centre(j) / g.height;
      eta[g.cell(i, j)] = std::exp(a * (std::cos(2 * kPi * x + 0.4) + std::cos(kPi * z)));
    }
  return eta;
}

/// Buoyancy of a dense blob and a light blob (density anomaly times g_z, g_z = -1).
std::vector<double> blobs(const StaggeredGrid& g) {
  std::vector<double> b(g.cells());
  for (int j = 0; j < g.nz; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double x = g.x_centre(i), z = g.z_centre(j);
      auto bump = [&](double xc, double zc) { return std::exp(-((x - xc) * (x - xc) + (z - zc) * (z - zc)) / 0.02); };
      b[g.cell(i, j)] = -(1.0 * bump(0.6, 0.7) - 0.5 * bump(1.4, 0.3));
    }
  return b;
}

double rel_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0, n = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    d += (a[k] - b[k]) * (a[k] - b[k]);
    n += b[k] * b[k];
  }
  return std::sqrt(d / n);
}

StokesSolverOptions options(WallBc bottom, WallBc top, StokesSolverType type) {
  StokesSolverOptions o;
  o.bottom = bottom;
  o.top = top;
  o.type = type;
  o.rtol = 1e-10;
  return o;
}

// Iterative == direct. The iterative solve stops at a relative residual 1e-10; the solution error is at
// most cond(A) times that. cond of the scaled system grows like (H/h)^2 ~ 4e3 at 64 x 32 cells, so the
// relative difference must be below ~1e-6 (a wrong preconditioned operator or a wrong null-space
// treatment gives O(1) differences).
void compare_iterative_direct(WallBc bottom, WallBc top) {
  const StaggeredGrid g{64, 32, 2.0, 1.0};
  const auto eta = viscosity(g, 100.0);
  const auto b = blobs(g);
  StokesSolver direct(g, options(bottom, top, StokesSolverType::direct));
  StokesSolver iterative(g, options(bottom, top, StokesSolverType::iterative));
  ASSERT_TRUE(direct.direct());
  ASSERT_FALSE(iterative.direct());
  const StokesFlow fd = direct.solve(eta, b);
  const StokesFlow fi = iterative.solve(eta, b);
  std::printf("%s/%s 64x32: direct (%s) vs iterative (%s, %d its): du %.2e dw %.2e dp %.2e\n", to_string(bottom),
              to_string(top), direct.last_report().method.c_str(), iterative.last_report().method.c_str(),
              iterative.last_report().iterations, rel_diff(fi.u, fd.u), rel_diff(fi.w, fd.w), rel_diff(fi.p, fd.p));
  EXPECT_LT(rel_diff(fi.u, fd.u), 1e-6);
  EXPECT_LT(rel_diff(fi.w, fd.w), 1e-6);
  EXPECT_LT(rel_diff(fi.p, fd.p), 1e-6);
  EXPECT_LT(iterative.last_report().relative_residual, 1e-9);
  EXPECT_LT(direct.last_report().relative_residual, 1e-9);
}

TEST(StokesSolver, IterativeMatchesDirect) {
  compare_iterative_direct(WallBc::no_slip, WallBc::free_slip);
  compare_iterative_direct(WallBc::free_slip, WallBc::free_slip);
  compare_iterative_direct(WallBc::no_slip, WallBc::no_slip);
}

// Mesh independence. With an inf-sup stable discretisation (MAC) the viscosity-scaled pressure mass
// matrix is spectrally equivalent to the Schur complement independently of h, and an AMG V-cycle on the
// velocity block contracts independently of h, so FGMRES iterations tend to a constant under
// refinement. A preconditioner that is not optimal (e.g. Jacobi on the velocity block) grows at least
// like 1/h, i.e. 4x from 32^2 to 128^2. Allowing 1.5x separates the two with room for pre-asymptotic growth.
void iterations_flat(WallBc bottom, WallBc top, double contrast) {
  int its[3];
  const int n[3] = {32, 64, 128};
  for (int k = 0; k < 3; ++k) {
    const StaggeredGrid g{n[k], n[k], 1.0, 1.0};
    StokesSolverOptions o = options(bottom, top, StokesSolverType::iterative);
    o.rtol = 1e-8;
    StokesSolver s(g, o);
    const auto eta = viscosity(g, contrast);
    std::vector<double> b(g.cells());
    for (int j = 0; j < g.nz; ++j)
      for (int i = 0; i < g.nx; ++i)
        b[g.cell(i, j)] = -std::cos(2 * kPi * g.x_centre(i)) * std::sin(kPi * g.z_centre(j)) -
                          0.3 * std::sin(6 * kPi * g.x_centre(i) + 1.0) * std::sin(3 * kPi * g.z_centre(j));
    s.solve(eta, b);
    its[k] = s.last_report().iterations;
    std::printf("%s/%s contrast %.0e n=%d: %d iterations, %.3f s\n", to_string(bottom), to_string(top), contrast, n[k],
                its[k], s.last_report().seconds);
  }
  EXPECT_LE(its[2], 1.5 * its[0]);
  EXPECT_LE(its[1], 1.5 * its[0]);
}

TEST(StokesSolver, IterationsFlatUnderRefinement) {
  iterations_flat(WallBc::no_slip, WallBc::free_slip, 100.0);
  iterations_flat(WallBc::free_slip, WallBc::free_slip, 100.0);
}

double mean(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m += x;
  return m / static_cast<double>(v.size());
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// Free slip on both walls: the solution is unique once normalised by mean u = 0, mean p = 0.
// Both solvers must return exactly that member (to round-off of the scale of the fields).
TEST(StokesSolver, FreeSlipBothNormalisedMeanVelocityAndPressure) {
  const StaggeredGrid g{48, 24, 2.0, 1.0};
  const auto eta = viscosity(g, 10.0);
  const auto b = blobs(g);
  for (auto type : {StokesSolverType::direct, StokesSolverType::iterative}) {
    StokesSolver s(g, options(WallBc::free_slip, WallBc::free_slip, type));
    const StokesFlow f = s.solve(eta, b);
    EXPECT_LT(std::abs(mean(f.u)), 1e-12 * max_abs(f.u)) << s.last_report().method;
    EXPECT_LT(std::abs(mean(f.p)), 1e-12 * max_abs(f.p)) << s.last_report().method;
    EXPECT_GT(max_abs(f.u), 0.0);
  }
}

// A uniform horizontal force F0 on a periodic layer between free-slip walls is balanced by no stress:
// it is the component of the force along the translation null space, which the solver removes (and
// reports). The flow must be the one of the remaining force, to solver precision.
TEST(StokesSolver, UniformHorizontalForceBetweenFreeSlipWallsIsRemoved) {
  const StaggeredGrid g{48, 24, 2.0, 1.0};
  const auto eta = viscosity(g, 10.0);
  const auto fz = StokesSolver::centre_to_z_faces(g, blobs(g));
  std::vector<double> fx(g.x_faces()), fx_shifted(g.x_faces());
  for (int j = 0; j < g.nz; ++j)
    for (int i = 0; i < g.nx; ++i) {
      fx[g.x_face(i, j)] = 0.3 * std::sin(kPi * g.x_node(i)) * std::cos(kPi * g.z_centre(j));
      fx_shifted[g.x_face(i, j)] = fx[g.x_face(i, j)] + 2.5;
    }
  for (auto type : {StokesSolverType::direct, StokesSolverType::iterative}) {
    StokesSolver s(g, options(WallBc::free_slip, WallBc::free_slip, type));
    const StokesFlow ref = s.solve_with_face_forces(eta, fx, fz);
    const StokesFlow shifted = s.solve_with_face_forces(eta, fx_shifted, fz);
    EXPECT_NEAR(s.last_report().removed_mean_force_x, 2.5, 1e-12);
    EXPECT_LT(rel_diff(shifted.u, ref.u), 1e-7) << s.last_report().method;
    EXPECT_LT(rel_diff(shifted.w, ref.w), 1e-7) << s.last_report().method;
    EXPECT_LT(rel_diff(shifted.p, ref.p), 1e-7) << s.last_report().method;
  }
}

// Between no-slip walls the same uniform force is carried by wall shear: plane Poiseuille flow,
// u = F z (H - z) / (2 eta), flux Q = F H^3 / (12 eta). Nothing may be removed. The MAC solution is
// second order, so at 32 cells across the flux error is O((1/32)^2) ~ 1e-3: 1% is a safe bound.
TEST(StokesSolver, UniformHorizontalForceBetweenNoSlipWallsIsPoiseuille) {
  const StaggeredGrid g{16, 32, 1.0, 1.0};
  const double F = 2.0, eta0 = 0.5;
  const std::vector<double> eta(g.cells(), eta0), fx(g.x_faces(), F), fz(g.z_faces(), 0.0);
  for (auto type : {StokesSolverType::direct, StokesSolverType::iterative}) {
    StokesSolver s(g, options(WallBc::no_slip, WallBc::no_slip, type));
    const StokesFlow f = s.solve_with_face_forces(eta, fx, fz);
    EXPECT_EQ(s.last_report().removed_mean_force_x, 0.0);
    const auto psi = f.streamfunction();
    const double Q = psi[g.vertex(3, g.nz)], Q_exact = F / (12.0 * eta0);
    EXPECT_NEAR(Q / Q_exact, 1.0, 0.01) << s.last_report().method;
    EXPECT_LT(max_abs(f.w), 1e-10 * max_abs(f.u));
  }
}

// A uniform buoyancy b is balanced by a hydrostatic pressure gradient alone: u = w = 0 and
// p = b (z - H/2), which the MAC gradient represents exactly, for every wall combination.
TEST(StokesSolver, UniformBuoyancyIsHydrostatic) {
  const StaggeredGrid g{32, 16, 2.0, 1.0};
  const auto eta = viscosity(g, 100.0);
  const double b0 = -3.0;
  const std::vector<double> b(g.cells(), b0);
  for (WallBc bottom : {WallBc::no_slip, WallBc::free_slip})
    for (WallBc top : {WallBc::no_slip, WallBc::free_slip})
      for (auto type : {StokesSolverType::direct, StokesSolverType::iterative}) {
        StokesSolver s(g, options(bottom, top, type));
        const StokesFlow f = s.solve(eta, b);
        // velocity scale of a buoyancy b0 over depth H with eta ~ 1: |b0| H^2 / eta_min
        const double v_scale = std::abs(b0) * 100.0;
        EXPECT_LT(f.max_speed(), 1e-9 * v_scale) << to_string(bottom) << "/" << to_string(top);
        double err = 0;
        for (int j = 0; j < g.nz; ++j)
          for (int i = 0; i < g.nx; ++i)
            err = std::max(err, std::abs(f.p[g.cell(i, j)] - b0 * (g.z_centre(j) - 0.5)));
        EXPECT_LT(err, 1e-9 * std::abs(b0)) << to_string(bottom) << "/" << to_string(top);
      }
}

// PETSc options (prefix stokes_) override the defaults, stay private to the solver that got them, and
// a bad option is a RunError, not a crash.
TEST(StokesSolver, PetscOptionsOverrideDefaultsPerSolver) {
  const StaggeredGrid g{32, 16, 2.0, 1.0};
  const auto eta = viscosity(g, 10.0);
  const auto b = blobs(g);
  StokesSolverOptions o = options(WallBc::no_slip, WallBc::free_slip, StokesSolverType::direct);
  StokesSolver plain(g, o);
  o.petsc_args = {"-stokes_pc_factor_mat_solver_type", "superlu"};
  StokesSolver superlu(g, o);
  StokesSolverOptions oi = options(WallBc::no_slip, WallBc::free_slip, StokesSolverType::iterative);
  oi.petsc_args = {"-stokes_fieldsplit_v_pc_type", "gamg", "-stokes_fieldsplit_v_ksp_type", "cg",
                   "-stokes_fieldsplit_v_ksp_rtol", "1e-3"};
  StokesSolver gamg(g, oi);
  const StokesFlow a = plain.solve(eta, b), c = superlu.solve(eta, b), d = gamg.solve(eta, b);
  EXPECT_EQ(plain.last_report().method, "direct:mumps");
  EXPECT_EQ(superlu.last_report().method, "direct:superlu");
  EXPECT_EQ(gamg.last_report().method, "iterative:fgmres+fieldsplit(v:gamg)");
  EXPECT_LT(rel_diff(c.u, a.u), 1e-9);
  EXPECT_LT(rel_diff(d.u, a.u), 1e-6);
  StokesSolver again(g, options(WallBc::no_slip, WallBc::free_slip, StokesSolverType::direct));
  again.solve(eta, b);
  EXPECT_EQ(again.last_report().method, "direct:mumps");  // the superlu option did not leak
  o.petsc_args = {"-stokes_ksp_type", "no_such_krylov_method"};
  EXPECT_THROW(StokesSolver(g, o), granrt::RunError);
  // automatic: direct up to auto_direct_max_cells
  StokesSolverOptions oa = options(WallBc::no_slip, WallBc::free_slip, StokesSolverType::automatic);
  oa.auto_direct_max_cells = 1024;
  EXPECT_TRUE(StokesSolver(StaggeredGrid{32, 32, 1, 1}, oa).direct());
  EXPECT_FALSE(StokesSolver(StaggeredGrid{64, 32, 1, 1}, oa).direct());
}

// PETSc is initialised once per process: a guard created while PETSc is already running (here by
// ensure_initialized) neither re-initialises nor finalises it, and solvers keep working afterwards.
TEST(StokesSolver, PetscSessionGuardLeavesForeignInitialisationAlone) {
  PetscSession::ensure_initialized();
  ASSERT_TRUE(PetscSession::initialized());
  { PetscSession guard; }
  EXPECT_TRUE(PetscSession::initialized());
  const StaggeredGrid g{8, 8, 1.0, 1.0};
  StokesSolver s(g, options(WallBc::no_slip, WallBc::free_slip, StokesSolverType::direct));
  EXPECT_NO_THROW(s.solve(std::vector<double>(g.cells(), 1.0), std::vector<double>(g.cells(), 0.0)));
}

TEST(StokesSolver, RejectsBadViscosity) {
  const StaggeredGrid g{8, 8, 1.0, 1.0};
  StokesSolver s(g, options(WallBc::no_slip, WallBc::free_slip, StokesSolverType::direct));
  std::vector<double> eta(g.cells(), 1.0), b(g.cells(), 0.0);
  eta[5] = -1.0;
  EXPECT_THROW(s.solve(eta, b), granrt::RunError);
  eta[5] = std::nan("");
  EXPECT_THROW(s.solve(eta, b), granrt::RunError);
  EXPECT_THROW(s.solve(std::vector<double>(3, 1.0), b), granrt::RunError);
}

}  // namespace
