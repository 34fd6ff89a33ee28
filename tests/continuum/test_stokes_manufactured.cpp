// Smooth manufactured solution of the variable-viscosity Stokes problem on the periodic MAC grid.
//
// Fields (W = H = 1, k = 2 pi, periodic in x):
//   psi = sin(k x) Z(z),  u = dpsi/dz = sin(kx) Z'(z),  w = -dpsi/dx = -k cos(kx) Z(z)   (div u = 0),
//   eta = exp(0.8 cos(k x + 0.3) + 0.9 z)   (contrast ~12, smooth),
//   p   = sin(k x + 0.5) cos(pi z),
//   f   = grad p - div(eta (grad u + grad u^T))  (computed with nested dual numbers: exact derivatives).
// Z(0) = Z(1) = 0 gives w = 0 on the walls; the wall conditions fix the remaining derivative:
//   no_slip u = 0 -> Z' = 0;  free_slip shear stress eta (Z'' + k^2 Z) sin(kx) = 0 -> Z'' = 0.
//   no_slip/no_slip: Z = z^2 (1-z)^2; free_slip/free_slip: Z = sin(pi z)/pi;
//   no_slip bottom/free_slip top: Z = z^2 - 5/3 z^3 + 2/3 z^4 (Z'(0) = 0, Z''(1) = 0); mirrored for the reverse.
// Theory: the MAC scheme is second order in velocity and pressure for smooth coefficients (the wall
// ghost-value closure has an O(1) local truncation error in one row, which costs only O(h^2) globally).
// Assert an observed order >= 1.8 between the two finest grids: 2 minus a 10% allowance for the
// pre-asymptotic range of a 3-grid study.
#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>
#include <string>

#include "granrt/continuum/stokes/stokes_solver.hpp"
#include "stokes_verification.hpp"

namespace {

using namespace granrt::continuum;
using granrt::continuum::testing::Dual2;
using granrt::continuum::testing::ErrorNorms;
using granrt::continuum::testing::observed_order;
constexpr double kPi = std::numbers::pi;
constexpr double kK = 2.0 * kPi;

struct Manufactured {
  WallBc bottom, top;

  template <class S>
  S Z(S z) const {
    using std::sin;
    if (bottom == WallBc::no_slip && top == WallBc::no_slip) return z * z * (1.0 - z) * (1.0 - z);
    if (bottom == WallBc::free_slip && top == WallBc::free_slip) return (1.0 / kPi) * sin(kPi * z);
    if (bottom == WallBc::no_slip) return z * z - (5.0 / 3.0) * z * z * z + (2.0 / 3.0) * z * z * z * z;
    const S y = 1.0 - z;
    return y * y - (5.0 / 3.0) * y * y * y + (2.0 / 3.0) * y * y * y * y;
  }
  template <class S>
  S psi(S x, S z) const {
    using std::sin;
    return sin(kK * x) * Z(z);
  }
  template <class S>
  S eta(S x, S z) const {
    using std::cos, std::exp;
    return exp(0.8 * cos(kK * x + 0.3) + 0.9 * z);
  }
  template <class S>
  S p(S x, S z) const {
    using std::cos, std::sin;
    return sin(kK * x + 0.5) * cos(kPi * z);
  }
  template <class S>
  void velocity(S x, S z, S& u, S& w) const {
    const auto ps = psi(Dual2<S>{x, S(1.0), S(0.0)}, Dual2<S>{z, S(0.0), S(1.0)});
    u = ps.dz;
    w = -ps.dx;
  }
  /// f = grad p - div(2 eta D(u)) at (x, z).
  void force(double x, double z, double& fx, double& fz) const {
    using D1 = Dual2<double>;
    using D2 = Dual2<D1>;
    const D1 X{x, 1.0, 0.0}, Zc{z, 0.0, 1.0};
    // stresses as functions carrying first derivatives (D1), from velocity gradients (D2)
    D2 u, w;
    velocity(D2{X, D1{1.0, 0, 0}, D1{0.0, 0, 0}}, D2{Zc, D1{0.0, 0, 0}, D1{1.0, 0, 0}}, u, w);
    const D1 e = eta(X, Zc);
    const D1 txx = 2.0 * e * u.dx, tzz = 2.0 * e * w.dz, txz = e * (u.dz + w.dx);
    const D1 pp = p(X, Zc);
    fx = pp.dx - (txx.dx + txz.dz);
    fz = pp.dz - (txz.dx + tzz.dz);
  }
  double exact(double x, double z, int component) const {
    double u, w;
    velocity(x, z, u, w);
    return component == 0 ? u : component == 1 ? w : p(x, z);
  }
};

struct Result {
  ErrorNorms vel, pres;
  int iterations;
};

Result run(const Manufactured& m, int n, StokesSolverType type) {
  StaggeredGrid g{n, n, 1.0, 1.0};
  StokesSolverOptions opt;
  opt.bottom = m.bottom;
  opt.top = m.top;
  opt.type = type;
  StokesSolver solver(g, opt);
  std::vector<double> eta(g.cells()), fx(g.x_faces()), fz(g.z_faces(), 0.0);
  double a, b;
  for (int j = 0; j < g.nz; ++j)
    for (int i = 0; i < g.nx; ++i) {
      eta[g.cell(i, j)] = m.eta(g.x_centre(i), g.z_centre(j));
      m.force(g.x_node(i), g.z_centre(j), fx[g.x_face(i, j)], b);
    }
  for (int j = 1; j < g.nz; ++j)
    for (int i = 0; i < g.nx; ++i) m.force(g.x_centre(i), g.z_node(j), a, fz[g.z_face(i, j)]);
  const StokesFlow flow = solver.solve_with_face_forces(eta, fx, fz);
  Result r;
  r.iterations = solver.last_report().iterations;
  granrt::continuum::testing::stokes_errors(flow, [&](double x, double z, int c) { return m.exact(x, z, c); }, r.vel,
                                            r.pres);
  return r;
}

void convergence(WallBc bottom, WallBc top) {
  const Manufactured m{bottom, top};
  const int grids[] = {16, 32, 64};
  Result r[3];
  for (int k = 0; k < 3; ++k) {
    r[k] = run(m, grids[k], StokesSolverType::direct);
    std::printf("MMS %s/%s n=%3d  vel L1 %.3e L2 %.3e  p L1 %.3e L2 %.3e\n", to_string(bottom), to_string(top), grids[k],
                r[k].vel.l1, r[k].vel.l2, r[k].pres.l1, r[k].pres.l2);
  }
  for (int k = 1; k < 3; ++k)
    std::printf("MMS %s/%s order %d->%d  vel L1 %.2f L2 %.2f  p L1 %.2f L2 %.2f\n", to_string(bottom), to_string(top),
                grids[k - 1], grids[k], observed_order(r[k - 1].vel.l1, r[k].vel.l1),
                observed_order(r[k - 1].vel.l2, r[k].vel.l2), observed_order(r[k - 1].pres.l1, r[k].pres.l1),
                observed_order(r[k - 1].pres.l2, r[k].pres.l2));
  EXPECT_GE(observed_order(r[1].vel.l1, r[2].vel.l1), 1.8);
  EXPECT_GE(observed_order(r[1].vel.l2, r[2].vel.l2), 1.8);
  EXPECT_GE(observed_order(r[1].pres.l1, r[2].pres.l1), 1.8);
  EXPECT_GE(observed_order(r[1].pres.l2, r[2].pres.l2), 1.8);
}

// One test case for the four wall combinations (each ctest case pays the MPI start-up).
TEST(StokesManufactured, SecondOrderForEveryWallCombination) {
  for (WallBc bottom : {WallBc::no_slip, WallBc::free_slip})
    for (WallBc top : {WallBc::free_slip, WallBc::no_slip}) {
      SCOPED_TRACE(std::string(to_string(bottom)) + "/" + to_string(top));
      convergence(bottom, top);
    }
}

}  // namespace
