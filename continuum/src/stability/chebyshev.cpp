// Chebyshev–Lobatto collocation on [0, H], plain or sinh-mapped (see chebyshev.hpp).
#include "granrt/continuum/stability/chebyshev.hpp"

#include <omp.h>

#include <cmath>
#include <numbers>
#include <string>

#include "granrt/errors.hpp"

namespace granrt::continuum::stability {

void serial_eigen() {
  if (!omp_in_parallel() && Eigen::nbThreads() != 1) Eigen::setNbThreads(1);
}

ChebyshevGrid::ChebyshevGrid(int n, double H) : n_(n), H_(H) {
  serial_eigen();
  if (n < 4) throw InputError("Chebyshev grid: at least 5 points are needed (n_cheb = " + std::to_string(n) + ")");
  if (!(H > 0)) throw InputError("Chebyshev grid: H must be > 0");
  build();
}

ChebyshevGrid::ChebyshevGrid(int n, double H, double z_c, double eps) : n_(n), H_(H), zc_(z_c), eps_(eps), mapped_(true) {
  serial_eigen();
  if (n < 4) throw InputError("Chebyshev grid: at least 5 points are needed (n_cheb = " + std::to_string(n) + ")");
  if (!(H > 0)) throw InputError("Chebyshev grid: H must be > 0");
  if (!(z_c >= 0 && z_c <= H) || !(eps > 0)) throw std::logic_error("ChebyshevGrid: cluster outside [0, H] or eps <= 0");
  const double A0 = std::asinh(z_c / eps), A1 = std::asinh((H - z_c) / eps);
  mu_ = 0.5 * (A0 + A1);
  xi0_ = (A0 - A1) / (A0 + A1);
  build();
}

double ChebyshevGrid::z_of_xi(double xi) const {
  if (!mapped_) return 0.5 * H_ * (1.0 + xi);
  return zc_ + eps_ * std::sinh(mu_ * (xi - xi0_));
}

double ChebyshevGrid::xi_of_z(double z) const {
  if (!mapped_) return 2.0 * z / H_ - 1.0;
  return xi0_ + std::asinh((z - zc_) / eps_) / mu_;
}

void ChebyshevGrid::build() {
  const int N = n_;
  xi_.resize(N + 1);
  z_.resize(N + 1);
  zxi_.resize(N + 1);
  w_.resize(N + 1);
  for (int j = 0; j <= N; ++j) {
    xi_(j) = -std::cos(std::numbers::pi * j / N);
    w_(j) = ((j % 2) ? -1.0 : 1.0) * ((j == 0 || j == N) ? 0.5 : 1.0);
  }
  xi_(0) = -1.0;
  xi_(N) = 1.0;
  for (int j = 0; j <= N; ++j) {
    z_(j) = z_of_xi(xi_(j));
    zxi_(j) = mapped_ ? eps_ * mu_ * std::cosh(mu_ * (xi_(j) - xi0_)) : 0.5 * H_;
  }
  z_(0) = 0.0;  // exact walls (the map hits them up to round-off)
  z_(N) = H_;
  // Barycentric differentiation matrix in xi; diagonal from the negative sum.
  Eigen::MatrixXd Dxi = Eigen::MatrixXd::Zero(N + 1, N + 1);
  for (int i = 0; i <= N; ++i) {
    double s = 0;
    for (int j = 0; j <= N; ++j) {
      if (i == j) continue;
      Dxi(i, j) = (w_(j) / w_(i)) / (xi_(i) - xi_(j));
      s += Dxi(i, j);
    }
    Dxi(i, i) = -s;
  }
  D1_ = zxi_.cwiseInverse().asDiagonal() * Dxi;
  D2_ = D1_ * D1_;
}

Eigen::VectorXd ChebyshevGrid::coefficients(const Eigen::VectorXd& f) const {
  const int N = n_;
  Eigen::VectorXd a(N + 1);
  for (int m = 0; m <= N; ++m) {
    double s = 0;
    for (int j = 0; j <= N; ++j) {
      // T_m(xi_j) = cos(m pi (N - j) / N)
      const double t = std::cos(std::numbers::pi * m * (N - j) / N);
      s += ((j == 0 || j == N) ? 0.5 : 1.0) * f(j) * t;
    }
    a(m) = s * 2.0 / N / ((m == 0 || m == N) ? 2.0 : 1.0);
  }
  return a;
}

Eigen::MatrixXd ChebyshevGrid::integral_to_top() const {
  const int N = n_;
  // Coefficient matrix C (a = C f), applied to g = f z_xi.
  Eigen::MatrixXd C(N + 1, N + 1);
  for (int m = 0; m <= N; ++m)
    for (int j = 0; j <= N; ++j)
      C(m, j) = ((j == 0 || j == N) ? 0.5 : 1.0) * std::cos(std::numbers::pi * m * (N - j) / N) * 2.0 / N /
                ((m == 0 || m == N) ? 2.0 : 1.0);
  C = C * zxi_.asDiagonal();
  // Antiderivative coefficients b_m (m = 1..N+1): b_m = (c_{m-1} a_{m-1} - a_{m+1}) / (2 m), c_0 = 2.
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(N + 2, N + 1);  // rows m = 0..N+1
  for (int m = 1; m <= N + 1; ++m) {
    B.row(m) += C.row(m - 1) * ((m - 1 == 0 ? 2.0 : 1.0) / (2.0 * m));
    if (m + 1 <= N) B.row(m) -= C.row(m + 1) / (2.0 * m);
  }
  // (J f)_j = sum_m b_m (T_m(1) - T_m(xi_j)).
  Eigen::MatrixXd E(N + 1, N + 2);
  for (int j = 0; j <= N; ++j)
    for (int m = 0; m <= N + 1; ++m) E(j, m) = 1.0 - std::cos(std::numbers::pi * m * (N - j) / N);
  return E * B;
}

Eigen::VectorXd ChebyshevGrid::quadrature_weights() const { return integral_to_top().row(0).transpose(); }

Eigen::MatrixXd ChebyshevGrid::interpolation(const std::vector<double>& zq) const {
  const int N = n_;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(zq.size()), N + 1);
  for (size_t q = 0; q < zq.size(); ++q) {
    const double x = xi_of_z(std::min(std::max(zq[q], 0.0), H_));
    int hit = -1;
    for (int j = 0; j <= N; ++j)
      if (std::abs(x - xi_(j)) < 1e-15) hit = j;
    if (hit >= 0) {
      M(static_cast<Eigen::Index>(q), hit) = 1.0;
      continue;
    }
    double den = 0;
    for (int j = 0; j <= N; ++j) den += w_(j) / (x - xi_(j));
    for (int j = 0; j <= N; ++j) M(static_cast<Eigen::Index>(q), j) = (w_(j) / (x - xi_(j))) / den;
  }
  return M;
}

}  // namespace granrt::continuum::stability
