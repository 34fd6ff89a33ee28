// 1D segregation-diffusion column (no transverse flow, constant w_s and D) relaxes to
// the analytic steady state. Zero flux everywhere at steady state:
//   w_s c (1 - c) = D dc/dz  ->  c(z) = 1 / (1 + exp(-(w_s / D)(z - z0)))
// with z0 fixed by the conserved mean c_bar:
//   (D / (w_s H)) [ln(1 + e^{lambda (H - z0)}) - ln(1 + e^{-lambda z0})] = c_bar,  lambda = w_s / D.
// The discrete steady state differs by the truncation error of the fluxes: second order
// (limited reconstruction is smooth on this monotone profile except the wall cells,
// whose first-order face values change the steady jump c_1 - c_0 only by O(h^2)).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "granrt/continuum/transport/imex_integrator.hpp"

using namespace granrt::continuum;
using granrt::diag::Grid;

namespace {
constexpr double H = 1.0, ws = 1.0, D = 0.1, cbar = 0.3, lambda = ws / D;

double mean_of(double z0) {
  auto lse = [](double a) { return a > 30 ? a + std::log1p(std::exp(-a)) : std::log1p(std::exp(a)); };
  return (lse(lambda * (H - z0)) - lse(-lambda * z0)) / (lambda * H);
}
double z0_for_mean() {
  double lo = -2 * H, hi = 3 * H;  // mean_of decreases with z0
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (mean_of(mid) > cbar ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

struct Result {
  double linf, l1, mean_error, drift;
};

Result relax(int nz) {
  Grid g{1, nz, 1.0, H};
  TransportProblem pb;
  pb.grid = g;
  pb.coefficients = constant_coefficients(g, ws, D, D);
  pb.coefficients_depend_on_c = false;
  ImexOptions opt;
  opt.rtol = 1e-8;
  opt.atol = 1e-11;
  ImexIntegrator integ(pb, opt);
  integ.initialize(0.0, std::vector<double>(nz, cbar));
  // Slowest decay rate of the linearised column >= D (pi/H)^2 ~ 1/s: t = 25 leaves ~e^-25.
  integ.advance(25.0);
  const std::vector<double> c40 = integ.state();
  integ.advance(30.0);
  const double z0 = z0_for_mean();
  Result r{0, 0, 0, 0};
  double mean = 0;
  for (int k = 0; k < nz; ++k) {
    const double e = std::fabs(integ.state()[k] - 1.0 / (1.0 + std::exp(-lambda * (g.z(k) - z0))));
    r.linf = std::max(r.linf, e);
    r.l1 += e / nz;
    r.drift = std::max(r.drift, std::fabs(integ.state()[k] - c40[k]));
    mean += integ.state()[k] / nz;
  }
  r.mean_error = std::fabs(mean - cbar);
  return r;
}
}  // namespace

TEST(SegregationColumn, RelaxesToTheLogisticProfileWithSecondOrderError) {
  ASSERT_NEAR(mean_of(z0_for_mean()), cbar, 1e-14);
  const std::vector<int> nzs{16, 32, 64, 128};
  std::vector<Result> r;
  for (int nz : nzs) r.push_back(relax(nz));
  for (size_t j = 0; j < r.size(); ++j) {
    std::printf("nz = %3d  Linf = %.3e  L1 = %.3e  |mean - c_bar| = %.1e  drift(25->30 s) = %.1e", nzs[j], r[j].linf,
                r[j].l1, r[j].mean_error, r[j].drift);
    if (j > 0) std::printf("  order Linf = %.2f  L1 = %.2f", std::log2(r[j - 1].linf / r[j].linf), std::log2(r[j - 1].l1 / r[j].l1));
    std::printf("\n");
    EXPECT_LT(r[j].mean_error, 1e-13);          // conservation: the mean is the initial one
    EXPECT_LT(r[j].drift, 1e-3 * r[j].linf);     // steady: remaining time change << discretisation error
  }
  for (size_t j = 1; j < r.size(); ++j) {
    EXPECT_GE(std::log2(r[j - 1].linf / r[j].linf), 1.8) << nzs[j];
    EXPECT_GE(std::log2(r[j - 1].l1 / r[j].l1), 1.8) << nzs[j];
  }
}
