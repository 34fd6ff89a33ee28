// Derived fields of the transverse flow (stokes/stokes_flow.hpp): streamfunction, vorticity, centre
// velocity, checked on a solved isoviscous cell flow whose exact solution is psi = C sin(pi x) sin(pi z)
// (SolCx with equal viscosities: f_z = -sin(pi z) cos(pi x), free slip, C = pi / (2 pi^2)^2).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "granrt/continuum/stokes/stokes_solver.hpp"

namespace {

using namespace granrt::continuum;
constexpr double kPi = std::numbers::pi;

StokesFlow cell_flow(int N) {
  const StaggeredGrid g{2 * N, N, 2.0, 1.0};
  std::vector<double> eta(g.cells(), 1.0), b(g.cells());
  for (int j = 0; j < g.nz; ++j)
    for (int i = 0; i < g.nx; ++i) b[g.cell(i, j)] = -std::sin(kPi * g.z_centre(j)) * std::cos(kPi * g.x_centre(i));
  StokesSolverOptions o;
  o.bottom = o.top = WallBc::free_slip;
  o.type = StokesSolverType::direct;
  StokesSolver s(g, o);
  return s.solve(eta, b);
}

const double kC = kPi / std::pow(2 * kPi * kPi, 2);

// psi is the discrete integral of u, so -dpsi/dx reproduces w to round-off (discrete continuity), and
// psi approximates the exact streamfunction to second order (1% at 32 cells is ~10x the O(h^2) error).
void streamfunction_consistent_with_velocity(const StokesFlow& f) {
  const StaggeredGrid& g = f.grid;
  const auto psi = f.streamfunction();
  double wmax = f.max_speed(), err_w = 0, err_psi = 0;
  for (int j = 1; j < g.nz; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double w_from_psi = -(psi[g.vertex(i + 1, j)] - psi[g.vertex(i, j)]) / g.dx();
      err_w = std::max(err_w, std::abs(w_from_psi - f.w[g.z_face(i, j)]));
      err_psi = std::max(err_psi, std::abs(psi[g.vertex(i, j)] - kC * std::sin(kPi * g.x_node(i)) * std::sin(kPi * g.z_node(j))));
    }
  EXPECT_LT(err_w, 1e-10 * wmax);
  EXPECT_LT(err_psi, 0.01 * kC);
  for (int i = 0; i < g.nx; ++i) EXPECT_NEAR(psi[g.vertex(i, g.nz)], 0.0, 1e-10 * kC);  // no net flux
}

// Vorticity omega = laplacian(psi) = -2 pi^2 psi; zero on free-slip walls. Second order: error
// O((pi h)^2 / 12) relative, below 1% at 32 cells.
void vorticity_of_cell_flow(const StokesFlow& f) {
  const StaggeredGrid& g = f.grid;
  const auto omega = f.vorticity(WallBc::free_slip, WallBc::free_slip);
  const double scale = 2 * kPi * kPi * kC;
  double err = 0;
  for (int j = 0; j <= g.nz; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double exact = -scale * std::sin(kPi * g.x_node(i)) * std::sin(kPi * g.z_node(j));
      err = std::max(err, std::abs(omega[g.vertex(i, j)] - exact));
    }
  EXPECT_LT(err, 0.01 * scale);
}

// Centre velocity is the face average; its rms matches the exact rms speed of the cell flow,
// sqrt(<u^2 + w^2>) = pi C / sqrt(2), to second order.
void centre_velocity_rms(const StokesFlow& f) {
  std::vector<double> uc, wc;
  f.centre_velocity(uc, wc);
  ASSERT_EQ(uc.size(), f.grid.cells());
  EXPECT_NEAR(f.rms_speed() / (kPi * kC / std::sqrt(2.0)), 1.0, 0.01);
}

TEST(StokesFlowFields, StreamfunctionVorticityCentreVelocityOfCellFlow) {
  const StokesFlow f = cell_flow(32);
  streamfunction_consistent_with_velocity(f);
  vorticity_of_cell_flow(f);
  centre_velocity_rms(f);
}

}  // namespace
