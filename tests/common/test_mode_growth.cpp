// Mode amplitudes of c_bar(x, t) over time and their exponential growth rate
// (diagnostics/mode_growth.hpp) against analytic space-time diagrams.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "granrt/diagnostics/mode_growth.hpp"

using namespace granrt::diag;

namespace {
// c_bar = 0.5 + A2(t) cos(2 pi 2 x / W) + A3 cos(2 pi 3 x / W + 1) on nx points.
SpaceTime diagram(double W, int nx, double A0, double sigma, double A3, double t_end, double dt, double a_sat) {
  SpaceTime st(W);
  for (double t = 0; t <= t_end + 1e-12; t += dt) {
    const double A2 = std::min(A0 * std::exp(sigma * t), a_sat);  // saturates at a_sat
    std::vector<double> row(nx);
    for (int i = 0; i < nx; ++i) {
      const double x = (i + 0.5) * W / nx;
      row[i] = 0.5 + A2 * std::cos(2 * std::numbers::pi * 2 * x / W) + A3 * std::cos(2 * std::numbers::pi * 3 * x / W + 1.0);
    }
    st.add(t, row);
  }
  return st;
}
}  // namespace

TEST(ModeGrowth, AmplitudesAndWavelengthsOfEachMode) {
  const SpaceTime st = diagram(0.48, 80, 1e-3, 0.3, 0.02, 10.0, 0.5, 1.0);
  const auto ms = mode_series(st, 5);
  ASSERT_EQ(ms.size(), 5u);
  EXPECT_DOUBLE_EQ(ms[1].wavelength, 0.24);
  EXPECT_NEAR(ms[1].amplitude.front(), 1e-3, 1e-12);
  EXPECT_NEAR(ms[1].amplitude.back(), 1e-3 * std::exp(3.0), 1e-12);
  for (double a : ms[2].amplitude) EXPECT_NEAR(a, 0.02, 1e-12);  // the phase does not matter
  for (double a : ms[0].amplitude) EXPECT_LT(a, 1e-12);
  // m_max beyond the Nyquist mode is clipped.
  EXPECT_EQ(mode_series(st, 100).size(), 40u);
}

TEST(ModeGrowth, ExponentialRateIsRecoveredOnTheGrowthWindowOnly) {
  // Growth 0.3 1/s from 1e-3, saturating at 0.2 (t = 17.7 s): the window stops before saturation.
  const SpaceTime st = diagram(0.48, 64, 1e-3, 0.3, 0.0, 30.0, 0.5, 0.2);
  const auto ms = mode_series(st, 3);
  const GrowthFit g = exponential_growth(ms[1].t, ms[1].amplitude, 2e-3, 0.1);
  ASSERT_TRUE(g.ok);
  EXPECT_NEAR(g.rate, 0.3, 1e-9);
  EXPECT_LT(g.rate_err, 1e-9);
  EXPECT_NEAR(g.t_begin, 2.5, 1e-12);  // first output with A >= 2e-3: ln 2 / 0.3 = 2.31 s
  EXPECT_NEAR(g.t_end, 15.0, 1e-12);   // last output with A <= 0.1: ln 100 / 0.3 = 15.35 s
  // A mode that never leaves the noise has no growth window.
  EXPECT_FALSE(exponential_growth(ms[2].t, ms[2].amplitude, 2e-3, 0.1).ok);
}

TEST(ModeGrowth, NoisyGrowthHasAStandardError) {
  std::vector<double> t, a;
  for (int k = 0; k < 20; ++k) {
    t.push_back(0.5 * k);
    a.push_back(1e-3 * std::exp(0.25 * t.back()) * (1.0 + 0.05 * ((k % 3) - 1)));
  }
  const GrowthFit g = exponential_growth(t, a, 1e-3 * 0.9, 1.0);
  ASSERT_TRUE(g.ok);
  EXPECT_NEAR(g.rate, 0.25, 5 * g.rate_err + 1e-3);
  EXPECT_GT(g.rate_err, 0.0);
  EXPECT_EQ(g.points, 20);
}

// The windowed rate follows a rate that changes along the run: A = A0 e^{0.2 t} up to 10 s, then
// e^{0.5 (t - 10)} more; 5 s windows inside each stage give 0.2 and 0.5 exactly (ln A is linear
// there), a window across the kink lies between them, and too few outputs give no rate.
TEST(ModeGrowth, WindowedRateFollowsEachStage) {
  std::vector<double> t, a;
  for (int k = 0; k <= 40; ++k) {
    t.push_back(0.5 * k);
    const double tt = t.back();
    a.push_back(1e-3 * std::exp(0.2 * std::min(tt, 10.0) + 0.5 * std::max(tt - 10.0, 0.0)));
  }
  const auto g = windowed_growth(t, a, {5.0, 10.0, 15.0, 19.9}, 5.0);
  ASSERT_EQ(g.size(), 4u);
  ASSERT_TRUE(g[0].ok && g[1].ok && g[2].ok);
  EXPECT_NEAR(g[0].rate, 0.2, 1e-12);
  EXPECT_NEAR(g[0].rate_err, 0.0, 1e-9);
  EXPECT_EQ(g[0].points, 11);
  EXPECT_GT(g[1].rate, 0.2);
  EXPECT_LT(g[1].rate, 0.5);
  EXPECT_NEAR(g[2].rate, 0.5, 1e-12);
  EXPECT_TRUE(g[3].ok);  // [17.4, 22.4] holds the 6 outputs 17.5 ... 20
  EXPECT_EQ(g[3].points, 6);
  EXPECT_FALSE(windowed_growth(t, a, {0.0}, 0.9)[0].ok);  // [-0.45, 0.45]: one output
}
