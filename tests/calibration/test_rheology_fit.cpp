// mu(I) and phi(I, c) fits on synthetic data with known coefficients.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "granrt/calibration/rheology_fit.hpp"
#include "granrt/continuum/closures/mu_of_i.hpp"

using namespace granrt::calibration;

namespace {
const granrt::continuum::MuOfI kTrue{0.38, 0.64, 0.30};

std::vector<RheologyPoint> synthetic(std::mt19937_64& rng, double sigma, int n = 24, double I_lo = 0.01,
                                     double I_hi = 1.0) {
  std::normal_distribution<double> N(0.0, sigma);
  std::vector<RheologyPoint> pts;
  for (int i = 0; i < n; ++i) {
    RheologyPoint p;
    p.I = I_lo * std::pow(I_hi / I_lo, i / (n - 1.0));
    p.mu = kTrue.mu(p.I) + N(rng);
    p.mu_err = sigma;
    p.phi = 0.6 - 0.2 * p.I + N(rng) * 0.5;
    p.phi_err = 0.5 * sigma;
    p.c_group = (i % 2) ? 0.5 : 0.0;
    p.origin = "synthetic " + std::to_string(i);
    pts.push_back(p);
  }
  return pts;
}
}  // namespace

TEST(RheologyFit, RecoversMuOfIWithinFourStandardErrors) {
  std::mt19937_64 rng(5);
  const MuOfIFit f = fit_mu_of_i(synthetic(rng, 0.005));
  EXPECT_LT(std::abs(f.fit.value("mu_s") - kTrue.mu_s), 4 * f.fit.std_error("mu_s"));
  EXPECT_LT(std::abs(f.fit.value("mu_2") - kTrue.mu_2), 4 * f.fit.std_error("mu_2"));
  EXPECT_LT(std::abs(f.fit.value("I_0") - kTrue.I_0), 4 * f.fit.std_error("I_0"));
  EXPECT_DOUBLE_EQ(f.I_min, 0.01);
  EXPECT_NEAR(f.I_max, 1.0, 1e-12);
}

TEST(RheologyFit, MuOfIStandardErrorsMatchMonteCarloSpread) {
  std::mt19937_64 rng(9);
  const int trials = 150;
  std::vector<double> mus, mu2, i0;
  double se[3] = {0, 0, 0};
  for (int k = 0; k < trials; ++k) {
    const MuOfIFit f = fit_mu_of_i(synthetic(rng, 0.005));
    mus.push_back(f.fit.value("mu_s"));
    mu2.push_back(f.fit.value("mu_2"));
    i0.push_back(f.fit.value("I_0"));
    se[0] += f.fit.std_error("mu_s") / trials;
    se[1] += f.fit.std_error("mu_2") / trials;
    se[2] += f.fit.std_error("I_0") / trials;
  }
  int j = 0;
  for (const auto* v : {&mus, &mu2, &i0}) {
    double m = 0, s = 0;
    for (double x : *v) m += x / trials;
    for (double x : *v) s += (x - m) * (x - m) / (trials - 1);
    s = std::sqrt(s);
    EXPECT_GT(se[j] / s, 0.5) << j;
    EXPECT_LT(se[j] / s, 2.0) << j;
    ++j;
  }
}

TEST(RheologyFit, SingleInertialNumberIsRejected) {
  // One slope gives one I: mu_s, mu_2, I_0 are not separately determined.
  std::mt19937_64 rng(2);
  auto pts = synthetic(rng, 0.005, 20, 0.1, 0.1);
  try {
    fit_mu_of_i(pts);
    FAIL() << "a single I accepted";
  } catch (const FitRejected& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("mu(I)"), std::string::npos) << w;
    EXPECT_TRUE(w.find("ill-conditioned") != std::string::npos || w.find("do not constrain") != std::string::npos) << w;
  }
}

TEST(RheologyFit, TooFewPointsIsRejected) {
  std::mt19937_64 rng(2);
  EXPECT_THROW(fit_mu_of_i(synthetic(rng, 0.005, 3)), FitRejected);
}

TEST(RheologyFit, NonShearingLayerIsRejected) {
  std::mt19937_64 rng(2);
  auto pts = synthetic(rng, 0.005);
  pts[4].I = 0.0;
  try {
    fit_mu_of_i(pts);
    FAIL();
  } catch (const FitRejected& e) {
    EXPECT_NE(std::string(e.what()).find("synthetic 4"), std::string::npos) << e.what();
  }
}

TEST(RheologyFit, PhiOfIPerConcentrationGroup) {
  std::mt19937_64 rng(4);
  const auto groups = fit_phi_of_i(synthetic(rng, 0.004, 30));
  ASSERT_EQ(groups.size(), 2u);
  for (const auto& g : groups) {
    EXPECT_LT(std::abs(g.fit.value("phi_0") - 0.6), 4 * g.fit.std_error("phi_0")) << g.c_group;
    EXPECT_LT(std::abs(g.fit.value("phi_1") + 0.2), 4 * g.fit.std_error("phi_1")) << g.c_group;
  }
}
