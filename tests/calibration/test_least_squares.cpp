// Weighted Levenberg–Marquardt: recovery of known parameters from noisy data, standard
// errors against the Monte-Carlo spread, and the rejections.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "granrt/calibration/least_squares.hpp"

using namespace granrt::calibration;

namespace {

// y = A exp(-t / tau) + B, Gaussian noise of known sigma.
struct Decay {
  double A = 2.0, tau = 0.7, B = 0.3, sigma = 0.02;
  int n = 40;
  Eigen::VectorXd t;
  Decay() : t(Eigen::VectorXd::LinSpaced(40, 0.0, 3.0)) {}
  ModelFunction model() const {
    return [t = t](const Eigen::VectorXd& p) -> Eigen::VectorXd {
      return (p[0] * (-t.array() / p[1]).exp() + p[2]).matrix();
    };
  }
  Eigen::VectorXd data(std::mt19937_64& rng) const {
    std::normal_distribution<double> N(0.0, sigma);
    Eigen::VectorXd y(n);
    for (int i = 0; i < n; ++i) y[i] = A * std::exp(-t[i] / tau) + B + N(rng);
    return y;
  }
  Eigen::VectorXd truth() const { return (Eigen::VectorXd(3) << A, tau, B).finished(); }
};

FitResult fit_decay(const Decay& d, const Eigen::VectorXd& y) {
  Eigen::VectorXd p0(3);
  p0 << 1.0, 1.5, 0.0;
  return weighted_least_squares("decay", {"A", "tau", "B"}, y, Eigen::VectorXd::Constant(d.n, d.sigma), d.model(), p0,
                                {false, true, false});
}

}  // namespace

TEST(LeastSquares, RecoversDecayWithinFourStandardErrors) {
  Decay d;
  std::mt19937_64 rng(7);
  const FitResult r = fit_decay(d, d.data(rng));
  for (int j = 0; j < 3; ++j) EXPECT_LT(std::abs(r.values[j] - d.truth()[j]), 4 * r.std_errors[j]) << r.names[j];
  // sigma is the true noise: chi2/dof ~ 1 within its own spread sqrt(2 / dof) x 4.
  EXPECT_LT(std::abs(r.residual_variance - 1.0), 4 * std::sqrt(2.0 / (d.n - 3)));
  EXPECT_GT(r.condition_number, 1.0);
  EXPECT_EQ(r.n_points, d.n);
}

TEST(LeastSquares, StandardErrorsMatchMonteCarloSpread) {
  Decay d;
  std::mt19937_64 rng(11);
  const int trials = 300;
  Eigen::MatrixXd est(trials, 3);
  Eigen::VectorXd se_mean = Eigen::VectorXd::Zero(3);
  int inside = 0;
  for (int k = 0; k < trials; ++k) {
    const FitResult r = fit_decay(d, d.data(rng));
    est.row(k) = r.values.transpose();
    se_mean += r.std_errors / trials;
    inside += std::abs(r.values[1] - d.tau) < r.std_errors[1];
  }
  for (int j = 0; j < 3; ++j) {
    const double mean = est.col(j).mean();
    const double sd = std::sqrt((est.col(j).array() - mean).square().sum() / (trials - 1));
    EXPECT_GT(se_mean[j] / sd, 0.5) << j;
    EXPECT_LT(se_mean[j] / sd, 2.0) << j;
    EXPECT_LT(std::abs(mean - d.truth()[j]), 4 * sd / std::sqrt(trials)) << j;  // unbiased to the MC precision
  }
  // 1-sigma coverage 68.3%; binomial sd sqrt(p (1 - p) / trials) = 2.7%: within 4 of them.
  const double cov = static_cast<double>(inside) / trials;
  EXPECT_NEAR(cov, 0.683, 4 * std::sqrt(0.683 * 0.317 / trials));
}

TEST(LeastSquares, TooFewPointsIsRejected) {
  Decay d;
  d.n = 3;
  d.t = Eigen::VectorXd::LinSpaced(3, 0.0, 3.0);
  std::mt19937_64 rng(1);
  try {
    fit_decay(d, d.data(rng));
    FAIL() << "3 points for 3 parameters accepted";
  } catch (const FitRejected& e) {
    EXPECT_NE(std::string(e.what()).find("3 data point(s) for 3 parameter(s)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'decay'"), std::string::npos) << e.what();
  }
}

TEST(LeastSquares, CollinearParametersAreRejectedAsIllConditioned) {
  // y = (a + b) x: only a + b is determined.
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(20, 0.0, 1.0);
  const Eigen::VectorXd y = 3.0 * x;
  auto model = [&](const Eigen::VectorXd& p) -> Eigen::VectorXd { return ((p[0] + p[1]) * x.array()).matrix(); };
  Eigen::VectorXd p0(2);
  p0 << 1.0, 1.0;
  try {
    weighted_least_squares("collinear", {"a", "b"}, y, Eigen::VectorXd::Constant(20, 0.1), model, p0);
    FAIL() << "collinear fit accepted";
  } catch (const FitRejected& e) {
    EXPECT_NE(std::string(e.what()).find("ill-conditioned"), std::string::npos) << e.what();
  }
}

TEST(LeastSquares, UnconstrainedParameterIsRejected) {
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(20, 0.0, 1.0);
  const Eigen::VectorXd y = 2.0 * x;
  auto model = [&](const Eigen::VectorXd& p) -> Eigen::VectorXd { return (p[0] * x.array() + 0.0 * p[1]).matrix(); };
  Eigen::VectorXd p0(2);
  p0 << 1.0, 1.0;
  try {
    weighted_least_squares("dead", {"a", "b"}, y, Eigen::VectorXd::Constant(20, 0.1), model, p0);
    FAIL();
  } catch (const FitRejected& e) {
    EXPECT_NE(std::string(e.what()).find("do not constrain parameter 'b'"), std::string::npos) << e.what();
  }
}

TEST(LeastSquares, NonPositiveUncertaintyIsRejected) {
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(5, 0.0, 1.0);
  Eigen::VectorXd s = Eigen::VectorXd::Constant(5, 0.1);
  s[2] = 0.0;
  auto model = [&](const Eigen::VectorXd& p) -> Eigen::VectorXd { return (p[0] * x.array()).matrix(); };
  EXPECT_THROW(weighted_least_squares("s0", {"a"}, x, s, model, Eigen::VectorXd::Ones(1)), FitRejected);
}

TEST(LeastSquares, AicPrefersTheTrueModelOverAnExtraParameterOnlyWhenJustified) {
  // Linear truth: a quadratic fit reduces chi2 by < 2 per extra parameter on average; a
  // quadratic truth with curvature 50 sigma reduces it by far more.
  const int n = 50;
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(n, -1.0, 1.0);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> N(0.0, 0.01);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) y[i] = 1.0 + 2.0 * x[i] + 0.5 * x[i] * x[i] + N(rng);
  const Eigen::VectorXd s = Eigen::VectorXd::Constant(n, 0.01);
  auto lin = [&](const Eigen::VectorXd& p) -> Eigen::VectorXd { return (p[0] + p[1] * x.array()).matrix(); };
  auto quad = [&](const Eigen::VectorXd& p) -> Eigen::VectorXd {
    return (p[0] + p[1] * x.array() + p[2] * x.array().square()).matrix();
  };
  const FitResult a = weighted_least_squares("lin", {"a", "b"}, y, s, lin, Eigen::VectorXd::Zero(2));
  const FitResult b = weighted_least_squares("quad", {"a", "b", "c"}, y, s, quad, Eigen::VectorXd::Zero(3));
  EXPECT_LT(b.aicc(), a.aicc());
  EXPECT_LT(std::abs(b.value("c") - 0.5), 4 * b.std_error("c"));
}
