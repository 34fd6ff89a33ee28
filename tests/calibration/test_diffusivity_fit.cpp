// kappa from synthetic random walks with known D = kappa gammadot d_bar^2.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "granrt/calibration/diffusivity_fit.hpp"

using namespace granrt::calibration;

namespace {

// One sample per (layer, interval): n walkers, m substeps each of variance 2 D tau / m,
// the sample variance of their displacements (mean removed), as a layer of the DEM does.
std::vector<DisplacementSample> walks(double kappa, std::mt19937_64& rng, std::vector<double> lags = {0.05},
                                      int layers = 10, int intervals = 20, int n = 50) {
  std::normal_distribution<double> N(0.0, 1.0);
  std::vector<DisplacementSample> out;
  const double d_bar = 0.009;
  for (double tau : lags)
    for (int j = 0; j < layers; ++j) {
      const double gd = 5.0 + 3.0 * j;  // shear rate varies with depth
      const double D = kappa * gd * d_bar * d_bar;
      for (int k = 0; k < intervals; ++k) {
        double s = 0, s2 = 0;
        for (int i = 0; i < n; ++i) {
          double x = 0.01 * tau;  // a common drift, removed by the variance
          for (int m = 0; m < 8; ++m) x += std::sqrt(2 * D * tau / 8) * N(rng);
          s += x;
          s2 += x * x;
        }
        const double mean = s / n, var = (s2 / n - mean * mean) * n / (n - 1.0);  // unbiased
        out.push_back({tau, var, n - 1.0, gd, d_bar, "layer " + std::to_string(j)});
      }
    }
  return out;
}

}  // namespace

TEST(DiffusivityFit, RecoversKappaFromRandomWalks) {
  std::mt19937_64 rng(3);
  for (double kappa : {0.02, 0.05}) {
    const KappaFit f = fit_kappa("z", walks(kappa, rng), OffsetMode::automatic, {}, 0.0);
    EXPECT_EQ(f.fit.names.size(), 1u);  // one lag: no offset
    EXPECT_LT(std::abs(f.fit.value("kappa") - kappa), 4 * f.fit.std_error("kappa")) << kappa;
    EXPECT_EQ(f.distinct_lags, 1);
  }
}

TEST(DiffusivityFit, StandardErrorMatchesMonteCarloSpread) {
  std::mt19937_64 rng(17);
  const int trials = 100;
  std::vector<double> v;
  double se = 0;
  for (int k = 0; k < trials; ++k) {
    const KappaFit f = fit_kappa("x", walks(0.04, rng, {0.05}, 5, 10, 30), OffsetMode::automatic, {}, 0.0);
    v.push_back(f.fit.value("kappa"));
    se += f.fit.std_error("kappa") / trials;
  }
  double m = 0, s = 0;
  for (double x : v) m += x / trials;
  for (double x : v) s += (x - m) * (x - m) / (trials - 1);
  s = std::sqrt(s);
  EXPECT_GT(se / s, 0.5);
  EXPECT_LT(se / s, 2.0);
  EXPECT_LT(std::abs(m - 0.04), 4 * s / std::sqrt(trials));  // no bias at the Monte-Carlo precision
}

TEST(DiffusivityFit, SeveralLagsFitTheBallisticOffset) {
  std::mt19937_64 rng(4);
  const KappaFit f = fit_kappa("z", walks(0.04, rng, {0.02, 0.05, 0.1}), OffsetMode::automatic, {}, 0.0);
  ASSERT_EQ(f.fit.names.size(), 2u);
  EXPECT_EQ(f.distinct_lags, 3);
  EXPECT_LT(std::abs(f.fit.value("kappa") - 0.04), 4 * f.fit.std_error("kappa"));
  EXPECT_LT(std::abs(f.fit.value("b")), 4 * f.fit.std_error("b"));  // a pure random walk has no offset
}

TEST(DiffusivityFit, Rejections) {
  std::mt19937_64 rng(4);
  auto two = walks(0.04, rng, {0.05}, 1, 2);
  EXPECT_THROW(fit_kappa("z", two, OffsetMode::automatic, {}, 0.0), FitRejected);  // 2 samples
  auto one_lag = walks(0.04, rng);
  EXPECT_THROW(fit_kappa("z", one_lag, OffsetMode::always, {}, 0.0), FitRejected);
  // Lag 0.05 s at gammadot 5-32 1/s: strains 0.25-1.6; with lag 0.01 s every sample is ballistic.
  auto short_lag = walks(0.04, rng, {0.01});
  try {
    fit_kappa("z", short_lag);
    FAIL() << "ballistic samples accepted";
  } catch (const FitRejected& e) {
    EXPECT_NE(std::string(e.what()).find("ballistic"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("run.output_interval"), std::string::npos) << e.what();
  }
  const KappaFit part = fit_kappa("z", one_lag);  // default min strain 1: the low-shear layers are dropped
  EXPECT_GT(part.dropped_ballistic, 0);
  EXPECT_GE(part.min_strain, 1.0);
  for (auto& s : one_lag) s.gammadot = 0.0;
  try {
    fit_kappa("x", one_lag, OffsetMode::automatic, {}, 0.0);
    FAIL();
  } catch (const FitRejected& e) {
    EXPECT_NE(std::string(e.what()).find("no shear"), std::string::npos) << e.what();
  }
}

TEST(DiffusivityFit, MsdGrowthRateOfRandomWalks) {
  // Independent ensembles at each lag (so the MSD points are independent), D = 2e-6 m^2/s.
  std::mt19937_64 rng(12);
  std::normal_distribution<double> N(0.0, 1.0);
  const double D = 2e-6;
  const int n = 400;
  std::vector<double> lag, msd, err;
  for (int k = 1; k <= 10; ++k) {
    const double tau = 0.01 * k;
    double s2 = 0;
    for (int i = 0; i < n; ++i) {
      const double x = std::sqrt(2 * D * tau) * N(rng);
      s2 += x * x;
    }
    lag.push_back(tau);
    msd.push_back(s2 / n);
    err.push_back(2 * D * tau * std::sqrt(2.0 / n));
  }
  const FitResult f = msd_growth_rate(lag, msd, err);
  EXPECT_LT(std::abs(f.value("D") - D), 4 * f.std_error("D"));
  EXPECT_LT(std::abs(f.value("b")), 4 * f.std_error("b"));
}
