// The steady-window test of the calibration (dem_run_samples.hpp, find_steady_window): when
// is a DEM flow steady enough to time-average?
//
// Window: the last half of the outputs. Steady when the least-squares trend of the mean
// downslope speed U changes it by <= 5 % across the window, or when the trend is below 2
// standard errors of the fitted slope (fluctuation, not drift: a plane-shear cell at I = 0.01
// creeps intermittently, U = 0.037, 0.029, 0.034, 0.050, 0.040, 0.038 m/s at successive
// outputs with no trend, and a line through 11 such points changes by ~20 % by chance).
// Cases (21 outputs, window = 11):
//  1. constant U with 1 % noise: steady;
//  2. constant U with +-20 % white noise (seeded): steady, drift significance < 2;
//  3. a 15 % ramp with 1 % noise: not steady (significant), the message names the drift;
//  4. a ramp from 0.4 to 0.56 m/s across the window with 5 % noise: not steady;
//  5. a stopped flow: not steady, "stopped".
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <functional>
#include <random>

#include "granrt/calibration/dem_run_samples.hpp"
#include "granrt/errors.hpp"

using namespace granrt::calibration;

namespace {

DemRunData run_with_speed(const std::function<double(double, std::mt19937&)>& U) {
  DemRunData r;
  r.dir = "synthetic";
  r.series = granrt::TimeSeries({"t", "mean_downslope_speed"});
  std::mt19937 rng(7);
  for (int k = 0; k <= 20; ++k) {
    const double t = 0.5 * k;
    r.layers.t.push_back(t);
    r.series.add_row({t, U(t, rng)});
  }
  r.layers.n_out = r.layers.t.size();
  return r;
}

double gauss(std::mt19937& g) { return std::normal_distribution<double>(0.0, 1.0)(g); }

}  // namespace

TEST(SteadyWindow, ConstantFlowWithSmallNoiseIsSteady) {
  const SteadyWindow w = find_steady_window(run_with_speed([](double, std::mt19937& g) { return 0.4 * (1 + 0.01 * gauss(g)); }));
  EXPECT_TRUE(w.steady) << w.reason;
  EXPECT_LT(w.relative_drift, 0.05);
}

TEST(SteadyWindow, IntermittentFlowWithoutTrendIsSteady) {
  const SteadyWindow w = find_steady_window(run_with_speed([](double, std::mt19937& g) { return 0.04 * (1 + 0.2 * gauss(g)); }));
  std::printf("[steady] 20 %% noise: drift %.3f, %.2f standard errors\n", w.relative_drift, w.drift_significance);
  EXPECT_TRUE(w.steady) << w.reason;
  EXPECT_LT(w.drift_significance, 2.0);
}

TEST(SteadyWindow, SignificantRampIsNotSteady) {
  // U grows by 15 % over the window t = 5..10 s (3 % per second), 1 % noise.
  const SteadyWindow w =
      find_steady_window(run_with_speed([](double t, std::mt19937& g) { return 0.4 * (1 + 0.03 * t) * (1 + 0.01 * gauss(g)); }));
  EXPECT_FALSE(w.steady);
  EXPECT_GT(w.drift_significance, 2.0);
  EXPECT_NE(w.reason.find("never became steady"), std::string::npos) << w.reason;
  EXPECT_NE(w.reason.find("grows"), std::string::npos) << w.reason;
}

TEST(SteadyWindow, LargeRampInModerateNoiseIsNotSteady) {
  // U grows from 0.4 to 0.56 m/s over the window t = 5..10 s, 5 % noise.
  const SteadyWindow w = find_steady_window(
      run_with_speed([](double t, std::mt19937& g) { return 0.4 * (1 + 0.08 * std::max(0.0, t - 5)) * (1 + 0.05 * gauss(g)); }));
  std::printf("[steady] 40 %% ramp in 5 %% noise: drift %.3f, %.2f standard errors\n", w.relative_drift, w.drift_significance);
  EXPECT_FALSE(w.steady);
  EXPECT_GT(w.relative_drift, 0.2);
}

TEST(SteadyWindow, StoppedFlowIsNotSteady) {
  const SteadyWindow w = find_steady_window(run_with_speed([](double, std::mt19937&) { return 1e-6; }));
  EXPECT_FALSE(w.steady);
  EXPECT_NE(w.reason.find("stopped"), std::string::npos) << w.reason;
}

// An instability run is steady only until its bands form: up_to(run, t) keeps the outputs at
// times <= t (layers and time series alike), so the window is taken from those. Here the flow
// is steady to 5 s and accelerates by 10 % per second after; the whole run is not steady, the run
// up to 5 s is.
TEST(SteadyWindow, UpToKeepsTheOutputsBeforeATime) {
  DemRunData r = run_with_speed(
      [](double t, std::mt19937& g) { return 0.4 * (1 + 0.01 * gauss(g)) * (1 + 0.1 * std::max(0.0, t - 5)); });
  r.layers.n_layers = 2;
  r.layers.interval.assign(r.layers.n_out, 0.5);
  std::vector<double> c;
  for (size_t k = 0; k < r.layers.n_out; ++k)
    for (size_t j = 0; j < 2; ++j) c.push_back(static_cast<double>(10 * k + j));
  r.layers.data["all/c"] = c;
  EXPECT_FALSE(find_steady_window(r).steady);
  const DemRunData early = up_to(r, 5.0);
  EXPECT_EQ(early.layers.n_out, 11u);  // t = 0, 0.5, ..., 5
  EXPECT_EQ(early.layers.t.back(), 5.0);
  EXPECT_EQ(early.layers.interval.size(), 11u);
  EXPECT_EQ(early.series.rows(), 11u);
  EXPECT_EQ(early.layers.data.at("all/c").size(), 22u);
  EXPECT_EQ(early.layers.at("all/c", 10, 1), 101.0);
  const SteadyWindow w = find_steady_window(early);
  EXPECT_TRUE(w.steady) << w.reason;
  EXPECT_EQ(w.t_end, 5.0);
  // Nothing left to measure: a clear error naming the run and the option.
  try {
    (void)up_to(r, 0.2);
    FAIL() << "expected InputError";
  } catch (const granrt::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("synthetic"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--until"), std::string::npos) << e.what();
  }
}
