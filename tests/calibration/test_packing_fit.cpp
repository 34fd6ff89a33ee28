// phi(c, I) fit: recovery, the value at I_ref with its stderr, rejection at a single c.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "granrt/calibration/packing_fit.hpp"

using namespace granrt::calibration;

namespace {
const granrt::continuum::Packing kTrue{0.59, 0.58, 0.012};
constexpr double kPhiI = -0.15;

std::vector<PackingPoint> synthetic(std::mt19937_64& rng, double sigma, double c_lo = 0.0, double c_hi = 1.0) {
  std::normal_distribution<double> N(0.0, sigma);
  std::vector<PackingPoint> pts;
  for (int i = 0; i < 41; ++i) {
    PackingPoint p;
    p.c = c_lo + (c_hi - c_lo) * (i % 21) / 20.0;
    p.I = i < 21 ? 0.05 : 0.25;  // two slopes
    p.phi = kTrue.phi(p.c) + kPhiI * p.I + N(rng);
    p.phi_err = sigma;
    p.density_ratio = 1.5;
    p.rho_star = p.phi * (1 - p.c + 1.5 * p.c);
    pts.push_back(p);
  }
  return pts;
}
}  // namespace

TEST(PackingFit, RecoversPhiOfCAndDilatancy) {
  std::mt19937_64 rng(2);
  const PackingFit f = fit_packing(synthetic(rng, 0.002));
  ASSERT_TRUE(f.dilatancy);
  EXPECT_LT(std::abs(f.fit.value("phi_small") - kTrue.phi_small), 4 * f.fit.std_error("phi_small"));
  EXPECT_LT(std::abs(f.fit.value("phi_large") - kTrue.phi_large), 4 * f.fit.std_error("phi_large"));
  EXPECT_LT(std::abs(f.fit.value("mix_excess") - kTrue.mix_excess), 4 * f.fit.std_error("mix_excess"));
  EXPECT_LT(std::abs(f.fit.value("phi_I") - kPhiI), 4 * f.fit.std_error("phi_I"));
  // At I_ref: phi_small + phi_I I_ref with the combined stderr.
  const double I_ref = 0.12;
  const auto [v, se] = f.coefficient("phi_small", I_ref);
  EXPECT_LT(std::abs(v - (kTrue.phi_small + kPhiI * I_ref)), 4 * se);
  EXPECT_LT(se, f.fit.std_error("phi_small"));  // inside the I range the combination is better determined
  EXPECT_LT(f.rho_star_rms_residual, 4 * 0.002 * 1.5);
}

TEST(PackingFit, StandardErrorsMatchMonteCarloSpread) {
  std::mt19937_64 rng(13);
  const int trials = 200;
  std::vector<double> v;
  double se = 0;
  for (int k = 0; k < trials; ++k) {
    const PackingFit f = fit_packing(synthetic(rng, 0.002));
    v.push_back(f.fit.value("mix_excess"));
    se += f.fit.std_error("mix_excess") / trials;
  }
  double m = 0, s = 0;
  for (double x : v) m += x / trials;
  for (double x : v) s += (x - m) * (x - m) / (trials - 1);
  s = std::sqrt(s);
  EXPECT_GT(se / s, 0.5);
  EXPECT_LT(se / s, 2.0);
}

TEST(PackingFit, SingleConcentrationIsRejected) {
  std::mt19937_64 rng(2);
  try {
    fit_packing(synthetic(rng, 0.002, 0.5, 0.5));
    FAIL() << "phi_small and phi_large fitted from c = 0.5 only";
  } catch (const FitRejected& e) {
    EXPECT_NE(std::string(e.what()).find("ill-conditioned"), std::string::npos) << e.what();
  }
}
