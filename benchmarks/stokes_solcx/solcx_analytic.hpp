#pragma once
// Analytic SolCx (Zhong 1996; the benchmark of Duretz et al. 2011, G3, and PETSc snes ex69),
// evaluated by solving its 8x8 piecewise problem with Eigen instead of the long closed form.
//
// Unit square, free slip on all four sides, viscosity eta_a for x < x_c and eta_b for x > x_c,
// body force f_x = 0, f_z = F0 cos(pi x) sin(m z), m = n_z pi (here the density sin(m z) cos(pi x)
// under gravity -1: F0 = -1).
// Streamfunction psi = Psi(x) sin(m z): u = dpsi/dz = m Psi cos(mz), w = -dpsi/dx = -Psi' sin(mz)
// (free slip top and bottom hold identically). Curl of the momentum balance in a uniform region:
//     eta (D^2 - m^2)^2 Psi = d f_z/dx  ->  -pi F0 sin(pi x),
//     Psi = C sin(pi x) + a cosh(m s) + b sinh(m s) + c m s cosh(m s) + d m s sinh(m s),
//     C = -pi F0 / (eta (pi^2 + m^2)^2), s = x - (region mid-point).
// z-momentum gives the pressure p = P cos(mz), P = (eta (Psi''' - m^2 Psi') - F0 cos(pi x)) / m, and
//     sigma_xx = -p + 2 eta du/dx = (-eta Psi''' + 3 eta m^2 Psi' + F0 cos(pi x)) / m  cos(mz),
//     sigma_xz = -eta (Psi'' + m^2 Psi) sin(mz).
// Conditions: x = 0, 1: u = 0 (Psi = 0) and sigma_xz = 0 (Psi'' = 0); x = x_c: Psi, Psi' (velocity),
// eta (Psi'' + m^2 Psi) and eta (Psi''' - 3 m^2 Psi') (the two stresses) continuous. 8 equations.
//
// Periodic version used by granrt (periodic in x): free slip at x = 0 and x = 1 is exactly mirror
// symmetry, so the field extended by u(2 - x) = -u(x), w(2 - x) = w(x), p(2 - x) = p(x) solves the
// periodic problem of width 2 with viscosity eta_b on (x_c, 2 - x_c) and the same forcing cos(pi x).
// Cross-checked (scratch program, not shipped) against the closed form of PETSc snes/tutorials/ex69.c
// (Zhong 1996), whose forcing is f_z = +sin(pi z) cos(pi x): u, w, p agree to 7 digits with F0 = +1.
#include <Eigen/Dense>
#include <cmath>
#include <numbers>

namespace granrt::continuum::testing {

class SolCx {
 public:
  SolCx(double eta_a = 1.0, double eta_b = 1e6, double x_c = 0.5, int n_z = 1, double F0 = -1.0)
      : eta_{eta_a, eta_b}, xc_(x_c), m_(n_z * std::numbers::pi), F0_(F0) {
    const double pi = std::numbers::pi;
    for (int r = 0; r < 2; ++r) C_[r] = -pi * F0_ / (eta_[r] * std::pow(pi * pi + m_ * m_, 2));
    Eigen::Matrix<double, 8, 8> M = Eigen::Matrix<double, 8, 8>::Zero();
    Eigen::Matrix<double, 8, 1> rhs = Eigen::Matrix<double, 8, 1>::Zero();
    int row = 0;
    // Conditions are linear combinations sum_n w_n Psi^(n)(x) of the region's Psi = hom + particular:
    // the homogeneous part goes to the matrix, the particular part to the right-hand side.
    auto put = [&](int rw, int r, double x, const double w[4], double sign) {
      for (int n = 0; n < 4; ++n) {
        if (w[n] == 0.0) continue;
        double b[4];
        hom(r, x, n, b);
        for (int q = 0; q < 4; ++q) M(rw, 4 * r + q) += sign * w[n] * b[q];
        rhs(rw) -= sign * w[n] * particular(r, x, n);
      }
    };
    const double m2 = m_ * m_;
    const double value[4] = {1, 0, 0, 0}, slope[4] = {0, 1, 0, 0}, curv[4] = {0, 0, 1, 0};
    put(row++, 0, 0.0, value, 1.0);
    put(row++, 0, 0.0, curv, 1.0);
    put(row++, 1, 1.0, value, 1.0);
    put(row++, 1, 1.0, curv, 1.0);
    const double sa[4] = {eta_[0] * m2, 0, eta_[0], 0}, sb[4] = {eta_[1] * m2, 0, eta_[1], 0};
    const double na[4] = {0, -3 * eta_[0] * m2, 0, eta_[0]}, nb[4] = {0, -3 * eta_[1] * m2, 0, eta_[1]};
    put(row, 1, xc_, value, 1.0);
    put(row++, 0, xc_, value, -1.0);
    put(row, 1, xc_, slope, 1.0);
    put(row++, 0, xc_, slope, -1.0);
    put(row, 1, xc_, sb, 1.0);
    put(row++, 0, xc_, sa, -1.0);
    put(row, 1, xc_, nb, 1.0);
    put(row++, 0, xc_, na, -1.0);
    const Eigen::Matrix<double, 8, 1> c = M.fullPivLu().solve(rhs);
    for (int q = 0; q < 8; ++q) coeff_[q] = c(q);
  }

  double viscosity(double x) const { return eta_[region(fold(x))]; }
  /// u, w, p at (x, z) of the width-2 periodic problem.
  double u(double x, double z) const {
    const double s = x > 1.0 ? -1.0 : 1.0;
    return s * m_ * psi(fold(x), 0) * std::cos(m_ * z);
  }
  double w(double x, double z) const { return -psi(fold(x), 1) * std::sin(m_ * z); }
  double p(double x, double z) const {
    const double xf = fold(x);
    const double e = eta_[region(xf)];
    return (e * (psi(xf, 3) - m_ * m_ * psi(xf, 1)) - F0_ * std::cos(std::numbers::pi * xf)) / m_ * std::cos(m_ * z);
  }
  double force_z(double x, double z) const { return F0_ * std::cos(std::numbers::pi * x) * std::sin(m_ * z); }

 private:
  static double fold(double x) {
    x = std::fmod(x, 2.0);
    if (x < 0) x += 2.0;
    return x > 1.0 ? 2.0 - x : x;
  }
  int region(double x) const { return x < xc_ ? 0 : 1; }
  double mid(int r) const { return r == 0 ? 0.5 * xc_ : 0.5 * (1.0 + xc_); }
  double half_width(int r) const { return r == 0 ? 0.5 * xc_ : 0.5 * (1.0 - xc_); }
  // n-th x-derivative of the 4 homogeneous basis functions of region r, scaled by cosh(m half-width).
  void hom(int r, double x, int n, double b[4]) const {
    const double s = m_ * (x - mid(r)), c = std::cosh(s), sh = std::sinh(s), mn = std::pow(m_, n);
    const double scale = 1.0 / std::cosh(m_ * half_width(r));
    const bool odd = n % 2 == 1;
    b[0] = (odd ? sh : c) * mn * scale;
    b[1] = (odd ? c : sh) * mn * scale;
    b[2] = (n * (odd ? c : sh) + s * (odd ? sh : c)) * mn * scale;
    b[3] = (n * (odd ? sh : c) + s * (odd ? c : sh)) * mn * scale;
  }
  double particular(int r, double x, int n) const {
    const double pi = std::numbers::pi, a = pi * x;
    const double d[4] = {std::sin(a), pi * std::cos(a), -pi * pi * std::sin(a), -pi * pi * pi * std::cos(a)};
    return C_[r] * d[n];
  }
  double psi(double x, int n) const {
    const int r = region(x);
    double b[4];
    hom(r, x, n, b);
    double s = particular(r, x, n);
    for (int q = 0; q < 4; ++q) s += coeff_[4 * r + q] * b[q];
    return s;
  }
  double eta_[2];
  double xc_, m_, F0_;
  double C_[2];
  double coeff_[8];
};

}  // namespace granrt::continuum::testing
