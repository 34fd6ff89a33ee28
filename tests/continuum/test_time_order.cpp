// Temporal order of the ARKODE IMEX integrator with the transverse-velocity coupling.
//
// Fixed steps h = T/N against a reference with N_ref = 16 N_max. The velocity depends
// on time and on the state (amplitude ~ first Fourier mode of c, as a Stokes velocity
// driven by density would), so the coupling matters:
//   every_rhs: u = U(c, t) at every explicit stage -> ARK3(2)4L keeps order 3;
//   per_step : u frozen over each step (lagged)     -> first order.
// Measured with the unlimited second-order upwind reconstruction (Limiter::none): its RHS is
// smooth in c, so the order of the time integrator shows. With a TVD limiter the RHS is
// only Lipschitz (slope switching at extrema) and the observed order drops to ~2
// (Koren: 2.3, 2.3, 2.0 on this problem), which is asserted only as convergence >= 1, the
// order guaranteed for a Lipschitz RHS.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "granrt/continuum/transport/imex_integrator.hpp"

using namespace granrt::continuum;
using granrt::diag::Grid;

namespace {
constexpr double pi = std::numbers::pi;

std::vector<double> solve(int N, VelocityCoupling coupling, double T, Limiter lim, bool diffusion) {
  Grid g{24, 12, 2.0, 1.0};
  TransportProblem pb;
  pb.grid = g;
  pb.limiter = lim;
  pb.diffusion = diffusion;
  pb.coefficients = constant_coefficients(g, 0.3, diffusion ? 5e-3 : 0.0, diffusion ? 5e-3 : 0.0);
  pb.coefficients_depend_on_c = false;
  const FaceVelocity base = FaceVelocity::from_streamfunction(
      g, [](double x, double z) { return 0.05 * std::sin(pi * x) * std::sin(pi * z); });
  pb.velocity = [g, base](const std::vector<double>& c, double t, FaceVelocity& uw) {
    double m1 = 0;
    for (int k = 0; k < g.nz; ++k)
      for (int i = 0; i < g.nx; ++i) m1 += c[g.index(i, k)] * std::cos(pi * g.x(i)) / g.size();
    const double s = (1.0 + 0.5 * std::sin(3.0 * t)) * (1.0 + 4.0 * m1);
    uw = base;
    for (double& x : uw.u) x *= s;
    for (double& x : uw.w) x *= s;
  };
  ImexOptions opt;
  opt.fixed_dt = T / N;
  // With fixed steps rtol/atol only set the Newton/GMRES stopping tests: tight, so that
  // the algebraic error stays below the truncation error being measured.
  opt.rtol = 1e-12;
  opt.atol = 1e-14;
  opt.coupling = coupling;
  ImexIntegrator integ(pb, opt);
  std::vector<double> c0(g.size());
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i)
      c0[g.index(i, k)] = 0.5 + 0.3 * std::cos(pi * g.z(k)) * std::cos(pi * g.x(i)) + 0.1 * std::sin(pi * g.x(i));
  integ.initialize(0.0, c0);
  integ.advance(T);
  return integ.state();
}

double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0;
  for (size_t j = 0; j < a.size(); ++j) m = std::max(m, std::fabs(a[j] - b[j]));
  return m;
}

std::vector<double> orders(VelocityCoupling coupling, Limiter lim, bool diffusion) {
  const double T = 1.0;
  const std::vector<int> Ns{20, 40, 80, 160};
  const std::vector<double> ref = solve(16 * Ns.back(), coupling, T, lim, diffusion);
  std::vector<double> err, p;
  for (int N : Ns) err.push_back(max_diff(solve(N, coupling, T, lim, diffusion), ref));
  for (size_t j = 0; j < Ns.size(); ++j) {
    std::printf("[%s, %s, %s] N = %4d  max error = %.3e", coupling == VelocityCoupling::every_rhs ? "every_rhs" : "per_step",
                to_string(lim), diffusion ? "IMEX ARK3(2)4L" : "SSPRK(3,3)", Ns[j], err[j]);
    if (j > 0) {
      p.push_back(std::log2(err[j - 1] / err[j]));
      std::printf("  order = %.2f", p.back());
    }
    std::printf("\n");
  }
  return p;
}
}  // namespace

TEST(TimeOrder, EveryRhsCouplingKeepsThirdOrder) {
  for (bool diffusion : {true, false}) {
    const std::vector<double> p = orders(VelocityCoupling::every_rhs, Limiter::none, diffusion);
    EXPECT_GE(p.back(), 2.7) << (diffusion ? "IMEX" : "explicit");  // both methods: 3
  }
}

TEST(TimeOrder, PerStepCouplingIsFirstOrder) {
  const std::vector<double> p = orders(VelocityCoupling::per_step, Limiter::none, true);
  EXPECT_GE(p.back(), 0.85);  // lagged velocity: 1
  EXPECT_LE(p.back(), 1.3);
}

TEST(TimeOrder, LimitedFluxesStillConverge) {
  const std::vector<double> p = orders(VelocityCoupling::every_rhs, Limiter::koren, true);
  for (double x : p) EXPECT_GE(x, 1.0);
}
