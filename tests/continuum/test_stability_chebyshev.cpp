// Chebyshev collocation (stability/chebyshev.hpp): exactness on polynomials, spectral
// convergence on analytic functions, the sinh map on a thin front, integration, interpolation.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "granrt/continuum/stability/chebyshev.hpp"

using granrt::continuum::stability::ChebyshevGrid;

namespace {
double max_abs(const Eigen::VectorXd& v) { return v.cwiseAbs().maxCoeff(); }
}  // namespace

// D1 and D2 differentiate every polynomial of degree <= N exactly (round-off only).
TEST(StabilityChebyshev, DifferentiationExactOnPolynomials) {
  const double H = 2.5;
  const int N = 16;
  ChebyshevGrid g(N, H);
  const Eigen::VectorXd& z = g.z();
  EXPECT_DOUBLE_EQ(z(0), 0.0);
  EXPECT_DOUBLE_EQ(z(N), H);
  for (int m = 0; m <= N; ++m) {
    Eigen::VectorXd f(N + 1), df(N + 1), d2f(N + 1);
    for (int j = 0; j <= N; ++j) {
      const double s = z(j) / H;  // scaled so that the values stay O(1)
      f(j) = std::pow(s, m);
      df(j) = m == 0 ? 0.0 : m * std::pow(s, m - 1) / H;
      d2f(j) = m < 2 ? 0.0 : m * (m - 1) * std::pow(s, m - 2) / (H * H);
    }
    // Round-off of Chebyshev differentiation grows like N^2 (D1) and N^4 (D2) times eps.
    const double eps = 2.2e-16;
    EXPECT_LT(max_abs(g.D1() * f - df), 10 * eps * N * N * (1 + max_abs(df)) ) << "degree " << m;
    EXPECT_LT(max_abs(g.D2() * f - d2f), 10 * eps * std::pow(N, 4) * (1 + max_abs(d2f)) / (H * H) ) << "degree " << m;
  }
}

// Integration to the top and the quadrature weights are exact for degree <= N.
TEST(StabilityChebyshev, IntegrationExactOnPolynomials) {
  const double H = 3.0;
  const int N = 12;
  ChebyshevGrid g(N, H);
  const Eigen::MatrixXd J = g.integral_to_top();
  for (int m = 0; m <= N; ++m) {
    Eigen::VectorXd f(N + 1), F(N + 1);
    for (int j = 0; j <= N; ++j) {
      const double s = g.z()(j) / H;
      f(j) = std::pow(s, m);
      F(j) = H * (1.0 - std::pow(s, m + 1)) / (m + 1);  // int_z^H (z'/H)^m dz'
    }
    EXPECT_LT(max_abs(J * f - F), 1e-13) << "degree " << m;
    EXPECT_NEAR(g.quadrature_weights().dot(f), H / (m + 1), 1e-13);
  }
}

// Spectral convergence: the error of d/dz sin(3 z) decays faster than any power; from N = 8 to
// N = 32 it must fall by many orders of magnitude (geometric rate), reaching near round-off.
TEST(StabilityChebyshev, SpectralConvergenceOnAnalyticFunction) {
  const double H = 2.0;
  std::vector<double> err;
  for (int N : {8, 16, 24, 32}) {
    ChebyshevGrid g(N, H);
    Eigen::VectorXd f(N + 1), df(N + 1);
    for (int j = 0; j <= N; ++j) {
      f(j) = std::sin(3 * g.z()(j)) * std::exp(g.z()(j));
      df(j) = (3 * std::cos(3 * g.z()(j)) + std::sin(3 * g.z()(j))) * std::exp(g.z()(j));
    }
    err.push_back(max_abs(g.D1() * f - df) / max_abs(df));
  }
  // Geometric decay: each step of 8 in N gains at least a factor 100 until round-off (1e-12).
  for (size_t i = 0; i + 1 < err.size(); ++i)
    if (err[i] > 1e-11) {
      EXPECT_LT(err[i + 1], err[i] / 100) << "N step " << i;
    }
  EXPECT_LT(err.back(), 1e-11);
}

// The sinh map resolves a tanh front of width 1e-3 H with N = 64: derivative error small, while
// the plain grid cannot (the front is 1/25 of its central spacing). Convergence with N is geometric.
TEST(StabilityChebyshev, SinhMapResolvesThinFront) {
  const double H = 1.0, zc = 0.37, delta = 1e-3;
  auto errors = [&](const ChebyshevGrid& g) {
    const int N = g.n();
    Eigen::VectorXd f(N + 1), df(N + 1);
    for (int j = 0; j <= N; ++j) {
      const double t = std::tanh((g.z()(j) - zc) / delta);
      f(j) = 0.5 * (1 + t);
      df(j) = 0.5 * (1 - t * t) / delta;
    }
    return max_abs(g.D1() * f - df) / max_abs(df);
  };
  const double e_plain = errors(ChebyshevGrid(64, H));
  const double e48 = errors(ChebyshevGrid(48, H, zc, delta)), e64 = errors(ChebyshevGrid(64, H, zc, delta)),
               e96 = errors(ChebyshevGrid(96, H, zc, delta));
  EXPECT_GT(e_plain, 0.1);
  EXPECT_LT(e96, e64);
  EXPECT_LT(e64, e48);
  EXPECT_LT(e96, 1e-6);
  // The map reaches the walls exactly and is monotone.
  ChebyshevGrid g(32, H, zc, delta);
  EXPECT_DOUBLE_EQ(g.z()(0), 0.0);
  EXPECT_DOUBLE_EQ(g.z()(32), H);
  for (int j = 0; j < 32; ++j) EXPECT_LT(g.z()(j), g.z()(j + 1));
  EXPECT_NEAR(g.xi_of_z(g.z_of_xi(0.3)), 0.3, 1e-14);
}

// Barycentric interpolation reproduces polynomials of degree <= N at arbitrary points.
TEST(StabilityChebyshev, InterpolationExactOnPolynomials) {
  const double H = 1.5;
  const int N = 10;
  ChebyshevGrid g(N, H);
  std::vector<double> zq = {0.0, 0.01, 0.3, 0.777, 1.2, 1.5};
  Eigen::VectorXd f(N + 1);
  auto poly = [&](double z) { return 1 - 2 * z + 3 * std::pow(z, 5) - 0.5 * std::pow(z, 10); };
  for (int j = 0; j <= N; ++j) f(j) = poly(g.z()(j));
  const Eigen::VectorXd fq = g.interpolation(zq) * f;
  for (size_t q = 0; q < zq.size(); ++q) EXPECT_NEAR(fq(static_cast<Eigen::Index>(q)), poly(zq[q]), 1e-12);
  // Chebyshev coefficients of T_3(xi) are a unit vector.
  Eigen::VectorXd t3(N + 1);
  for (int j = 0; j <= N; ++j) t3(j) = std::cos(3 * std::acos(g.xi()(j)));
  const Eigen::VectorXd a = g.coefficients(t3);
  for (int m = 0; m <= N; ++m) EXPECT_NEAR(a(m), m == 3 ? 1.0 : 0.0, 1e-14);
}
