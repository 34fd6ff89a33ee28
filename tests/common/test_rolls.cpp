// Streamfunction and convection rolls (rolls.hpp) on analytic cellular flows.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "granrt/diagnostics/rolls.hpp"
#include "test_support.hpp"

using namespace granrt::diag;

namespace {
constexpr double kPi = std::numbers::pi;

using testsupport::make_grid;
using Cellular = testsupport::CellularFlow;

Cellular cellular(const Grid& g, double A, int n, double x0 = 0.0) { return testsupport::cellular_flow(g, A, n, x0); }

double periodic_gap(double a, double b, double W) {
  double d = std::fmod(std::fabs(a - b), W);
  return std::min(d, W - d);
}
}  // namespace

TEST(Streamfunction, RecoversCellularFlowWithSmallResidual) {
  const Grid g = make_grid(64, 32, 0.2, 0.02);
  const double A = 3e-5;
  const auto f = cellular(g, A, 2);
  const Streamfunction s = streamfunction(f.u, f.w);
  double err = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      const double exact = A * std::sin(2 * kPi * 2 * g.x(i) / g.W) * std::sin(kPi * g.z(k) / g.H);
      err = std::max(err, std::fabs(s.psi(i, k) - exact));
    }
  EXPECT_LT(err, 2e-3 * A);
  EXPECT_LT(s.residual, 5e-3);
  for (double q : s.column_flux) EXPECT_NEAR(q, 0.0, 2e-3 * A);  // psi(x, H) = 0: no net lateral flux
}

TEST(Streamfunction, ResidualFlagsADivergentField) {
  const Grid g = make_grid(32, 16, 1.0, 0.5);
  Field u(g), w(g);
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) u(i, k) = std::sin(2 * kPi * g.x(i)) * std::cos(kPi * g.z(k) / g.H);
  const Streamfunction s = streamfunction(u, w);  // w = 0 but du/dx != 0: div u != 0
  EXPECT_GT(s.residual, 0.3);
}

TEST(Rolls, CellularFlowGivesTwoNAlternatingRollsAtTheRightPlaces) {
  const double W = 0.2, H = 0.02, A = 3e-5;
  for (int n : {1, 2, 3}) {
    const Grid g = make_grid(96, 24, W, H);
    const auto f = cellular(g, A, n);
    const RollReport r = find_rolls(f.u, f.w);
    ASSERT_EQ(r.count(), 2 * n) << "n = " << n;
    EXPECT_TRUE(r.alternating);
    EXPECT_NEAR(r.max_strength_m2_s, A, 5e-3 * A);
    const double k = 2 * kPi * n / W, m = kPi / H;
    const double gamma = A * (k * k + m * m) * (2 / k) * (2 * H / kPi);
    for (int j = 0; j < r.count(); ++j) {
      const Roll& roll = r.rolls[static_cast<size_t>(j)];
      // Centres at (2j + 1) W / (4n); psi > 0 (counter-clockwise) for even j.
      EXPECT_NEAR(roll.x_centre_m, (2 * j + 1) * W / (4 * n), 0.05 * W / g.nx) << "n = " << n << " roll " << j;
      EXPECT_NEAR(roll.z_centre_m, H / 2, 0.05 * H / g.nz);
      const int sense = j % 2 == 0 ? 1 : -1;
      EXPECT_EQ(roll.sense, sense);
      EXPECT_NEAR(roll.strength_m2_s, sense * A, 5e-3 * A);
      // Circulation over the roll's cells (the neutral band near psi = 0 is left out: a few % low).
      EXPECT_NEAR(roll.circulation_m2_s / (sense * gamma), 1.0, 0.06);
    }
  }
}

TEST(Rolls, CounterClockwiseConvention) {
  // psi > 0 at a roll centre: u > 0 below it (along +x at the base), w > 0 on its right flank.
  const Grid g = make_grid(64, 32, 1.0, 0.5);
  const auto f = cellular(g, 1e-3, 1);
  const RollReport r = find_rolls(f.u, f.w);
  ASSERT_EQ(r.count(), 2);
  const Roll& ccw = r.rolls[0];
  ASSERT_EQ(ccw.sense, 1);
  const int ic = static_cast<int>(ccw.x_centre_m / g.dx());
  EXPECT_GT(f.u(ic, 2), 0.0);
  EXPECT_GT(f.w(ic + g.nx / 8, g.nz / 2), 0.0);
  EXPECT_GT(vorticity(f.u, f.w)(ic, g.nz / 2), 0.0);
}

TEST(Rolls, StrengthConvergesAtSecondOrder) {
  // The recovered |psi|max -> A as h^2 (midpoint column integral + centre averaging).
  const double W = 1.0, H = 0.25, A = 1.0;
  std::vector<double> err;
  for (int nz : {8, 16, 32, 64}) {
    const Grid g = make_grid(4 * nz, nz, W, H);
    const auto f = cellular(g, A, 1);
    const RollReport r = find_rolls(f.u, f.w);
    ASSERT_EQ(r.count(), 2);
    err.push_back(std::fabs(r.max_strength_m2_s - A));
  }
  for (size_t j = 1; j < err.size(); ++j) {
    const double order = std::log2(err[j - 1] / err[j]);
    EXPECT_GT(order, 1.8) << "refinement " << j << ": errors " << err[j - 1] << " -> " << err[j];
    EXPECT_LT(order, 2.4);
  }
  EXPECT_LT(err.back(), 1e-3);
}

TEST(Rolls, ShiftedPairAcrossTheSeamIsTwoRolls) {
  const double W = 0.3, H = 0.02, A = 2e-5;
  const Grid g = make_grid(90, 20, W, H);
  const auto f = cellular(g, A, 1, 0.4 * W);  // clockwise roll centred at 0.15 W spans x = 0
  const RollReport r = find_rolls(f.u, f.w);
  ASSERT_EQ(r.count(), 2);
  EXPECT_TRUE(r.alternating);
  EXPECT_NEAR(r.rolls[0].x_centre_m, 0.15 * W, 0.05 * g.dx());
  EXPECT_EQ(r.rolls[0].sense, -1);
  EXPECT_NEAR(r.rolls[1].x_centre_m, 0.65 * W, 0.05 * g.dx());
  EXPECT_EQ(r.rolls[1].sense, 1);
  EXPECT_NEAR(r.rolls[0].strength_m2_s, -A, 5e-3 * A);
  EXPECT_NEAR(periodic_gap(r.rolls[0].x_centre_m, r.rolls[1].x_centre_m, W), W / 2, 0.1 * g.dx());
}

TEST(Rolls, ZeroFlowAndDriftHaveNoRolls) {
  const Grid g = make_grid(32, 16, 1.0, 0.5);
  Field u(g), w(g);
  RollReport r = find_rolls(u, w);
  EXPECT_EQ(r.count(), 0);
  EXPECT_FALSE(r.alternating);
  EXPECT_EQ(r.max_strength_m2_s, 0.0);
  EXPECT_EQ(r.residual, 0.0);
  // A uniform lateral drift: psi = U z > 0 everywhere, open streamlines, not a roll.
  for (auto& v : u.v) v = 0.01;
  r = find_rolls(u, w);
  EXPECT_EQ(r.count(), 0);
}

TEST(Rolls, NoiseBelowTheThresholdAddsNoRolls) {
  const Grid g = make_grid(80, 20, 0.2, 0.02);
  auto f = cellular(g, 1e-5, 2);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1e-3 * 1e-5 * kPi / 0.02);  // 0.1 % of the peak speed
  for (auto& v : f.u.v) v += noise(rng);
  for (auto& v : f.w.v) v += noise(rng);
  const RollReport r = find_rolls(f.u, f.w);
  EXPECT_EQ(r.count(), 4);
  EXPECT_TRUE(r.alternating);
}

TEST(Rolls, SameSenseNeighboursDoNotAlternate) {
  // Two counter-clockwise cells separated by clockwise ones 20x weaker (below the strength
  // threshold): two rolls of the same sense.
  const double W = 1.0, H = 0.25;
  const Grid g = make_grid(128, 32, W, H);
  auto psi_at = [&](double x, double z) {
    const double s = std::sin(4 * kPi * x / W);
    return (s > 0 ? s : 0.05 * s) * std::sin(kPi * z / H);
  };
  Field u(g), w(g);
  const double h = 1e-6;
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      const double x = g.x(i), z = g.z(k);
      u(i, k) = (psi_at(x, z + h) - psi_at(x, z - h)) / (2 * h);
      w(i, k) = -(psi_at(x + h, z) - psi_at(x - h, z)) / (2 * h);
    }
  const RollReport r = find_rolls(u, w);
  ASSERT_EQ(r.count(), 2);
  EXPECT_EQ(r.rolls[0].sense, 1);
  EXPECT_EQ(r.rolls[1].sense, 1);
  EXPECT_FALSE(r.alternating);
}
