// Manufactured solution for advection + segregation + diffusion: measured spatial order.
//
//   c*(x, z, t) = 1/2 + a cos(pi z / H) cos(2 pi x / W - omega t)
//   w_s(z) = W0 sin(pi z / H),  D_x = D0,  D_z(z) = D0 (1 + sin(pi z / H) / 2)
//   psi = A sin(2 pi x / W) sin(pi z / H)  (u = psi_z, w = -psi_x: periodic, w = 0 at walls)
// dc*/dz = 0 and w_s = w = 0 at z = 0, H, so c* satisfies the zero-flux walls exactly;
// the source s = dc*/dt + u.grad c* + d/dz(w_s c*(1-c*)) - div(D grad c*) drives it.
//
// Expected order: second-order fluxes; the TVD limiter clips the slope to zero at the
// extrema of c (lines in 2D), first-order there, which costs O(h) in O(1/h) of the
// O(1/h^2) cells: L1 order -> 2 (asserted >= 1.7 on the finest pair, the required order
// for smooth fields), L_inf order ~ 1 or better.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "granrt/continuum/transport/imex_integrator.hpp"

using namespace granrt::continuum;
using granrt::diag::Grid;

namespace {
constexpr double pi = std::numbers::pi;
constexpr double W = 2.0, H = 1.0, a = 0.3, omega = 2.0, W0 = 0.5, D0 = 0.01, A = 0.08;

double exact(double x, double z, double t) { return 0.5 + a * std::cos(pi * z / H) * std::cos(2 * pi * x / W - omega * t); }

double source(double x, double z, double t) {
  const double th = 2 * pi * x / W - omega * t, Z = pi * z / H, kx = 2 * pi / W, kz = pi / H;
  const double c = exact(x, z, t);
  const double ct = a * std::cos(Z) * std::sin(th) * omega;
  const double cx = -a * std::cos(Z) * std::sin(th) * kx;
  const double cz = -a * std::sin(Z) * std::cos(th) * kz;
  const double cxx = -a * std::cos(Z) * std::cos(th) * kx * kx;
  const double czz = -a * std::cos(Z) * std::cos(th) * kz * kz;
  const double u = A * kz * std::sin(kx * x) * std::cos(Z), w = -A * kx * std::cos(kx * x) * std::sin(Z);
  const double ws = W0 * std::sin(Z), dws = W0 * kz * std::cos(Z);
  const double Dz = D0 * (1 + 0.5 * std::sin(Z)), dDz = D0 * 0.5 * kz * std::cos(Z);
  const double seg = dws * c * (1 - c) + ws * (1 - 2 * c) * cz;
  const double diff = D0 * cxx + dDz * cz + Dz * czz;
  return ct + u * cx + w * cz + seg - diff;
}

struct Errors {
  double l1, linf;
};

Errors run(int nz, Limiter lim) {
  Grid g{2 * nz, nz, W, H};
  TransportProblem pb;
  pb.grid = g;
  pb.limiter = lim;
  pb.coefficients = prescribed_coefficients(
      g, [](double z) { return W0 * std::sin(pi * z / H); }, [](double, double) { return D0; },
      [](double z) { return D0 * (1 + 0.5 * std::sin(pi * z / H)); });
  pb.coefficients_depend_on_c = false;
  const FaceVelocity uw = FaceVelocity::from_streamfunction(
      g, [](double x, double z) { return A * std::sin(2 * pi * x / W) * std::sin(pi * z / H); });
  pb.velocity = [uw](const std::vector<double>&, double, FaceVelocity& out) { out = uw; };
  pb.source = [g](double t, std::vector<double>& s) {
    for (int k = 0; k < g.nz; ++k)
      for (int i = 0; i < g.nx; ++i) s[g.index(i, k)] += source(g.x(i), g.z(k), t);
  };
  ImexOptions opt;
  opt.rtol = 1e-7;  // time error (~1e-7) far below the spatial error (>= 5e-5) at every resolution
  opt.atol = 1e-9;
  opt.max_dt = 0.05;
  ImexIntegrator integ(pb, opt);
  std::vector<double> c0(g.size());
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) c0[g.index(i, k)] = exact(g.x(i), g.z(k), 0.0);
  integ.initialize(0.0, c0);
  const double T = 0.5;
  integ.advance(T);
  const IntegratorStats st = integ.stats();
  std::printf("    steps %ld attempts %ld fe %ld fi %ld newton %ld lin %ld prec %ld last_dt %.3e\n", st.steps, st.attempts,
              st.fe_evals, st.fi_evals, st.newton_iters, st.linear_iters, st.prec_solves, st.last_dt);
  Errors e{0, 0};
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      const double d = std::fabs(integ.state()[g.index(i, k)] - exact(g.x(i), g.z(k), T));
      e.l1 += d / g.size();
      e.linf = std::max(e.linf, d);
    }
  return e;
}
}  // namespace

TEST(ManufacturedSolution, SecondOrderInL1UnderRefinement) {
  for (Limiter lim : {Limiter::koren, Limiter::van_leer}) {
    std::vector<Errors> e;
    const std::vector<int> nzs{12, 24, 48};  // nz = 96 adds L1 orders 2.00 (koren), 2.02 (van Leer) in 4 s more
    for (int nz : nzs) e.push_back(run(nz, lim));
    for (size_t j = 0; j < e.size(); ++j) {
      std::printf("[%s] nz = %3d  L1 = %.3e  Linf = %.3e", to_string(lim), nzs[j], e[j].l1, e[j].linf);
      if (j > 0)
        std::printf("  order L1 = %.2f  Linf = %.2f", std::log2(e[j - 1].l1 / e[j].l1), std::log2(e[j - 1].linf / e[j].linf));
      std::printf("\n");
    }
    const double p1 = std::log2(e[e.size() - 2].l1 / e.back().l1);
    const double pinf = std::log2(e[e.size() - 2].linf / e.back().linf);
    EXPECT_GE(p1, 1.7) << to_string(lim);
    EXPECT_GE(pinf, 0.9) << to_string(lim);  // first order at the clipped extrema at worst
    for (size_t j = 1; j < e.size(); ++j) EXPECT_LT(e[j].l1, e[j - 1].l1) << to_string(lim);
  }
}
