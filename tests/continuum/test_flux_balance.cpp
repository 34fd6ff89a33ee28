// The vertical flux balance of large grains (continuum/transport/flux_balance.hpp): exact
// segregation and diffusion fluxes of a linear profile, no advective flux of a laterally uniform
// c by any divergence-free roll flow, the advective flux of rolls over a modulated c to second
// order in dz, and the convective fraction.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "granrt/continuum/transport/flux_balance.hpp"

using granrt::continuum::FaceVelocity;
using granrt::continuum::flux_balance;
using granrt::continuum::TransportCoefficients;
using granrt::diag::Grid;

namespace {

constexpr double kPi = std::numbers::pi;

TransportCoefficients uniform(const Grid& g, double ws, double D) {
  TransportCoefficients k;
  k.resize(g);
  std::fill(k.ws.begin(), k.ws.end(), ws);
  std::fill(k.Dz.begin(), k.Dz.end(), D);
  std::fill(k.Dx.begin(), k.Dx.end(), D);
  return k;
}

TEST(FluxBalance, LinearProfileAndUniformRows) {
  Grid g{16, 10, 0.4, 0.1};
  std::vector<double> c(g.size());
  const double alpha = 4.0;  // dc/dz, 1/m
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) c[g.index(i, k)] = 0.3 + alpha * (g.z(k) - 0.05);
  // Rolls psi = B sin(2 pi x / W) sin(pi z / H): divergence-free, w = 0 at the walls.
  const double B = 1e-4;
  const FaceVelocity uw = FaceVelocity::from_streamfunction(
      g, [&](double x, double z) { return B * std::sin(2 * kPi * x / g.W) * std::sin(kPi * z / g.H); });
  const double ws = 0.002, D = 1e-5;
  const auto b = flux_balance(g, c, uw, uniform(g, ws, D));
  ASSERT_EQ(b.advective_m_s.size(), static_cast<size_t>(g.nz - 1));
  double qs = 0;
  for (int f = 1; f < g.nz; ++f) {
    const double cf = 0.3 + alpha * (f * g.dz() - 0.05);
    const size_t j = static_cast<size_t>(f - 1);
    EXPECT_NEAR(b.segregation_m_s[j], ws * cf * (1 - cf), 1e-16);
    EXPECT_NEAR(b.diffusive_m_s[j], -D * alpha, 1e-16);
    EXPECT_NEAR(b.advective_m_s[j], 0.0, 1e-18);  // a laterally uniform c is not carried by rolls
    qs += ws * cf * (1 - cf) * g.dz();
  }
  EXPECT_NEAR(b.segregation_m2_s, qs, 1e-16);
  EXPECT_NEAR(b.diffusive_m2_s, -D * alpha * (g.nz - 1) * g.dz(), 1e-16);
  EXPECT_NEAR(b.convective_fraction(), 0.0, 1e-12);
  EXPECT_EQ(flux_balance(g, c, uw, uniform(g, 0.0, D)).convective_fraction(), 0.0);  // no segregation: defined 0
}

// c = 0.5 + a cos(kx) sin(pi z/H) under psi = B sin(kx) sin(pi z/H) (w = -dpsi/dx = -B k cos(kx) sin):
// F_adv(z) = -a B k sin^2(pi z/H) / 2, Q_adv = -a B k H / 4; the face averages and the MAC
// differences of psi make the error O(dx^2 + dz^2) (both refined together).
TEST(FluxBalance, AdvectiveFluxOfRollsConvergesAtSecondOrder) {
  const double a = 0.2, B = 1e-4;
  auto error = [&](int nz) {
    Grid g{2 * nz, nz, 0.4, 0.1};
    const double kx = 2 * kPi / g.W;
    std::vector<double> c(g.size());
    for (int k = 0; k < g.nz; ++k)
      for (int i = 0; i < g.nx; ++i)
        c[g.index(i, k)] = 0.5 + a * std::cos(kx * g.x(i)) * std::sin(kPi * g.z(k) / g.H);
    const FaceVelocity uw = FaceVelocity::from_streamfunction(
        g, [&](double x, double z) { return B * std::sin(kx * x) * std::sin(kPi * z / g.H); });
    const auto b = flux_balance(g, c, uw, uniform(g, 0.001, 1e-5));
    const double exact = -a * B * kx * g.H / 4;
    EXPECT_LT(b.advective_m2_s, 0);  // large-rich columns sink: carried down
    EXPECT_GT(b.convective_fraction(), 0);
    return std::fabs(b.advective_m2_s - exact) / std::fabs(exact);
  };
  const double e1 = error(16), e2 = error(32), e3 = error(64);
  EXPECT_LT(e1, 0.05);
  EXPECT_NEAR(e1 / e2, 4.0, 0.6);
  EXPECT_NEAR(e2 / e3, 4.0, 0.6);
}

}  // namespace
