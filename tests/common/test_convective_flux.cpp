// The convective flux of large grains (diagnostics/convective_flux.hpp): analytic roll fields,
// the solid-fraction weight, the insensitivity to a mean drift, and window statistics.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "granrt/diagnostics/convective_flux.hpp"

using granrt::diag::Field;
using granrt::diag::Grid;

namespace {

constexpr double kPi = std::numbers::pi;

// c = c0 + a cos(kx) sin(pi z/H), w = b cos(kx) sin(pi z/H) (a roll pair whose sinking side is
// large-rich when a b < 0): F(z) = a b sin^2(pi z/H) / 2, Q = a b H / 4 (midpoint sums exact for
// these trigonometric sums on a periodic grid; the z sum of sin^2 at cell centres is nz/2).
TEST(ConvectiveFlux, RollsCarryTheirAnalyticFlux) {
  Grid g{64, 16, 0.48, 0.12};
  Field c(g), w(g);
  const double a = 0.2, b = -0.004, kx = 2 * kPi * 3 / g.W;
  for (int i = 0; i < g.nx; ++i)
    for (int k = 0; k < g.nz; ++k) {
      const double s = std::sin(kPi * g.z(k) / g.H);
      c(i, k) = 0.5 + a * std::cos(kx * g.x(i)) * s;
      w(i, k) = b * std::cos(kx * g.x(i)) * s;
    }
  const auto f = granrt::diag::convective_flux(c, w);
  for (int k = 0; k < g.nz; ++k) {
    const double s = std::sin(kPi * g.z(k) / g.H);
    EXPECT_NEAR(f.profile_m_s[static_cast<size_t>(k)], a * b * s * s / 2, 1e-15);
  }
  EXPECT_NEAR(f.integral_m2_s, a * b * g.H / 4, 1e-15);
  EXPECT_LT(f.integral_m2_s, 0);  // large grains carried down
  // A uniform vertical drift of every row (a dilating bed) adds nothing.
  Field w2 = w;
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) w2(i, k) += 0.01 * (k + 1);
  EXPECT_NEAR(granrt::diag::convective_flux(c, w2).integral_m2_s, f.integral_m2_s, 1e-15);
  // With a uniform phi the weight cancels; air rows (phi = 0) carry nothing.
  Field phi(g, 0.6);
  for (int i = 0; i < g.nx; ++i) phi(i, g.nz - 1) = 0;
  const auto fp = granrt::diag::convective_flux(c, w, &phi);
  EXPECT_NEAR(fp.profile_m_s[3], f.profile_m_s[3], 1e-15);
  EXPECT_EQ(fp.profile_m_s[static_cast<size_t>(g.nz - 1)], 0.0);
  // The weight is the solid fraction: a column with twice the solids counts twice.
  Grid g2{2, 1, 1.0, 1.0};
  Field c2(g2), w2b(g2), p2(g2);
  c2(0, 0) = 1, c2(1, 0) = 0, w2b(0, 0) = -1, w2b(1, 0) = 1, p2(0, 0) = 0.6, p2(1, 0) = 0.3;
  // cbar = 0.6/0.9 = 2/3; F = [0.6 (1/3)(-1) + 0.3 (-2/3)(1)] / 0.9 = -4/9
  EXPECT_NEAR(granrt::diag::convective_flux(c2, w2b, &p2).profile_m_s[0], -4.0 / 9.0, 1e-15);
  EXPECT_THROW(granrt::diag::convective_flux(c, Field(g2)), std::invalid_argument);
}

// Over a window of snapshots of the same rolls plus independent noise in c and w, the mean flux
// is the rolls' and its standard error the scatter of the snapshot fluxes over sqrt(n).
TEST(ConvectiveFlux, WindowMeanAndStandardError) {
  Grid g{32, 8, 0.4, 0.1};
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  const double a = 0.2, b = -0.004, kx = 2 * kPi / g.W;
  std::vector<Field> cs, ws;
  std::vector<double> times;
  for (int n = 0; n < 400; ++n) {
    Field c(g), w(g);
    for (int i = 0; i < g.nx; ++i)
      for (int k = 0; k < g.nz; ++k) {
        const double s = std::sin(kPi * g.z(k) / g.H);
        c(i, k) = 0.5 + a * std::cos(kx * g.x(i)) * s + 0.05 * noise(rng);
        w(i, k) = b * std::cos(kx * g.x(i)) * s + 0.01 * noise(rng);
      }
    cs.push_back(c);
    ws.push_back(w);
    times.push_back(0.5 * n);
  }
  std::vector<const Field*> c, w, phi(cs.size(), nullptr);
  for (size_t n = 0; n < cs.size(); ++n) c.push_back(&cs[n]), w.push_back(&ws[n]);
  granrt::diag::NoiseWindow win;
  win.width_s = 1000;  // all 400
  const auto r = granrt::diag::windowed_convective_flux(times, c, w, phi, 100, win);
  EXPECT_EQ(r.snapshots, 400);
  EXPECT_TRUE(r.noise_known);
  // Scatter of one snapshot's Q, c = C + e, w = W + h (noise sd s_c, s_w): each row mean of nx
  // products (C - cbar) h + e W + e h has the variance [(a^2 s_w^2 + b^2 s_c^2) sin^2 / 2 + s_c^2 s_w^2] / nx,
  // and the nz rows are independent: var Q = dz^2 nz / nx [(a^2 s_w^2 + b^2 s_c^2) / 4 + s_c^2 s_w^2].
  const double s_c = 0.05, s_w = 0.01;
  const double sd = g.dz() * std::sqrt(static_cast<double>(g.nz) / g.nx *
                                       ((a * a * s_w * s_w + b * b * s_c * s_c) / 4 + s_c * s_c * s_w * s_w));
  EXPECT_NEAR(r.integral_standard_error_m2_s, sd / std::sqrt(400.0), 0.15 * sd / std::sqrt(400.0));
  EXPECT_NEAR(r.integral_m2_s, a * b * g.H / 4, 4 * sd / std::sqrt(400.0));
}

}  // namespace
