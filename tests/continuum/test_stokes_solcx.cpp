// SolCx: viscosity jump (1 -> 1e6) in x, free slip top and bottom, density sin(pi z) cos(pi x)
// (analytic solution: benchmarks/stokes_solcx/solcx_analytic.hpp, periodic mirror extension of width 2).
//
// Expected orders (theory, not fitted):
//  * Jump not aligned with the grid (the whole problem shifted by dx/4, viscosity sampled at cell
//    centres): the discrete jump sits on the nearest x-face, delta = dx/4 from the true one. The
//    misplacement perturbs the solution by O(delta) everywhere: order 1 for velocity and pressure.
//    (Pressure jumps at the interface, but no cell centre lies between the true and the discrete jump,
//    since both are within dx/2 of the same face, so there are no O(1) pointwise pressure errors and
//    L2 is first order too.) Asserted: 1 - 0.2 <= order <= 1 + 0.4 (a jump handled differently from
//    the documented sampling would show up as a different order).
//  * Jump on an x-face (x_c = 1/2, N even). x-momentum rows see the correct eta on each side.
//    The vertex shear stress on the interface, eta_v (du/dz + dw/dx), has a continuous tau_xz but a
//    kinked w: the difference (w_R - w_L)/dx sees dx/2 of each fluid, whose compliances add, so the
//    consistent vertex viscosity is the harmonic mean of the cells. With it the scheme stays second
//    order (asserted >= 1.8); with the arithmetic (or geometric) mean the interface stress is O(1)
//    wrong in one column of vertices and the order drops to 1 (asserted 0.8..1.4). This is why
//    harmonic is the default vertex mean.
// Orders are measured between the two finest of N = 16, 32, 64 (2N x N cells); the 0.2 allowance is
// for the pre-asymptotic range of a 3-grid study.
#include <gtest/gtest.h>

#include <cstdio>

#include "granrt/continuum/stokes/stokes_solver.hpp"
#include "stokes_solcx/solcx_analytic.hpp"
#include "stokes_verification.hpp"

namespace {

using namespace granrt::continuum;
using granrt::continuum::testing::ErrorNorms;
using granrt::continuum::testing::observed_order;
using granrt::continuum::testing::SolCx;

struct Result {
  ErrorNorms vel, pres;
};

/// Solve SolCx on 2N x N cells, problem shifted by `shift_cells` * dx along x.
Result run(int N, double shift_cells, VertexViscosityMean mean) {
  const SolCx sol;
  const StaggeredGrid g{2 * N, N, 2.0, 1.0};
  const double s = shift_cells * g.dx();
  std::vector<double> eta(g.cells()), b(g.cells());
  for (int j = 0; j < g.nz; ++j)
    for (int i = 0; i < g.nx; ++i) {
      eta[g.cell(i, j)] = sol.viscosity(g.x_centre(i) - s);
      b[g.cell(i, j)] = sol.force_z(g.x_centre(i) - s, g.z_centre(j));
    }
  StokesSolverOptions opt;
  opt.bottom = opt.top = WallBc::free_slip;
  opt.type = StokesSolverType::direct;
  opt.vertex_viscosity = mean;
  StokesSolver solver(g, opt);
  // Force on z-faces sampled from the analytic density (not the centre average) so that only the
  // viscosity jump limits the accuracy.
  std::vector<double> fx(g.x_faces(), 0.0), fz(g.z_faces(), 0.0);
  for (int j = 1; j < g.nz; ++j)
    for (int i = 0; i < g.nx; ++i) fz[g.z_face(i, j)] = sol.force_z(g.x_centre(i) - s, g.z_node(j));
  const StokesFlow f = solver.solve_with_face_forces(eta, fx, fz);
  Result r;
  granrt::continuum::testing::stokes_errors(
      f,
      [&](double x, double z, int c) {
        return c == 0 ? sol.u(x - s, z) : c == 1 ? sol.w(x - s, z) : sol.p(x - s, z);
      },
      r.vel, r.pres);
  return r;
}

void study(double shift, VertexViscosityMean mean, const char* name, double order, bool upper) {
  const double vel_order = order, p_l1_order = order, p_l2_order = order;
  const int grids[] = {16, 32, 64};
  Result r[3];
  for (int k = 0; k < 3; ++k) {
    r[k] = run(grids[k], shift, mean);
    std::printf("SolCx %s N=%3d  vel L1 %.3e L2 %.3e  p L1 %.3e L2 %.3e\n", name, grids[k], r[k].vel.l1, r[k].vel.l2,
                r[k].pres.l1, r[k].pres.l2);
  }
  for (int k = 1; k < 3; ++k)
    std::printf("SolCx %s order %d->%d  vel L1 %.2f L2 %.2f  p L1 %.2f L2 %.2f\n", name, grids[k - 1], grids[k],
                observed_order(r[k - 1].vel.l1, r[k].vel.l1), observed_order(r[k - 1].vel.l2, r[k].vel.l2),
                observed_order(r[k - 1].pres.l1, r[k].pres.l1), observed_order(r[k - 1].pres.l2, r[k].pres.l2));
  const double o_v1 = observed_order(r[1].vel.l1, r[2].vel.l1), o_v2 = observed_order(r[1].vel.l2, r[2].vel.l2);
  const double o_p1 = observed_order(r[1].pres.l1, r[2].pres.l1), o_p2 = observed_order(r[1].pres.l2, r[2].pres.l2);
  EXPECT_GE(o_v1, vel_order - 0.2);
  EXPECT_GE(o_v2, vel_order - 0.2);
  EXPECT_GE(o_p1, p_l1_order - 0.2);
  EXPECT_GE(o_p2, p_l2_order - 0.2);
  if (upper) {
    EXPECT_LE(o_v1, vel_order + 0.4);
    EXPECT_LE(o_v2, vel_order + 0.4);
    EXPECT_LE(o_p1, p_l1_order + 0.4);
    EXPECT_LE(o_p2, p_l2_order + 0.4);
  }
}

TEST(StokesSolCx, JumpNotAlignedWithGridFirstOrder) {
  study(0.25, VertexViscosityMean::harmonic, "shifted dx/4", 1.0, true);
}
TEST(StokesSolCx, JumpOnCellFaceHarmonicMeanSecondOrder) {
  study(0.0, VertexViscosityMean::harmonic, "aligned harmonic", 2.0, false);
}
TEST(StokesSolCx, JumpOnCellFaceArithmeticMeanFirstOrder) {
  study(0.0, VertexViscosityMean::arithmetic, "aligned arithmetic", 1.0, true);
}

// The analytic solution itself: with no viscosity contrast it reduces to Psi = C sin(pi x) exactly
// (the particular solution already satisfies the free-slip walls), and it satisfies the free-slip
// conditions and mirror symmetry it was built from.
TEST(StokesSolCx, AnalyticSolutionSelfChecks) {
  const SolCx iso(1.0, 1.0);
  const double pi = std::numbers::pi, C = pi / std::pow(2 * pi * pi, 2);  // F0 = -1
  for (double x : {0.1, 0.37, 0.8})
    for (double z : {0.2, 0.6}) {
      EXPECT_NEAR(iso.u(x, z), pi * C * std::sin(pi * x) * std::cos(pi * z), 1e-14);
      EXPECT_NEAR(iso.w(x, z), -pi * C * std::cos(pi * x) * std::sin(pi * z), 1e-14);
    }
  const SolCx s;
  EXPECT_NEAR(s.u(0.0, 0.3), 0.0, 1e-14);
  EXPECT_NEAR(s.u(1.0, 0.3), 0.0, 1e-14);
  // continuity of velocity across the jump
  // continuity of velocity across the jump, relative to the flow's scale in the weak region
  const double scale = std::abs(s.u(0.25, 0.0));
  EXPECT_GT(scale, 1e-4);
  EXPECT_NEAR(s.u(0.5 - 1e-12, 0.3), s.u(0.5 + 1e-12, 0.3), 1e-9 * scale);
  EXPECT_NEAR(s.w(0.5 - 1e-12, 0.3), s.w(0.5 + 1e-12, 0.3), 1e-9 * scale);
  // mirror-periodic extension
  EXPECT_NEAR(s.w(1.3, 0.4), s.w(0.7, 0.4), 1e-15);
  EXPECT_NEAR(s.u(1.3, 0.4), -s.u(0.7, 0.4), 1e-15);
}

}  // namespace
