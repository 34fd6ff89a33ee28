#pragma once
// Analytic reference for the linear Rayleigh–Taylor instability of two superposed layers
// of equal viscosity eta between walls at z = 0 and z = H (interface at z_i), written for
// the stability tests (header only; an independent derivation, no collocation involved).
//
// With W the vertical-velocity amplitude and a density step Delta rho = rho_top - rho_bottom,
// the linearised Stokes problem of a sharp interface displaced by zeta (d zeta/dt = W(z_i)) is
//   eta (D^2 - k^2)^2 W = k^2 g Delta rho zeta delta(z - z_i),     sigma zeta = W(z_i)
// so W = (k^2 g Delta rho zeta / eta) G(z, z_i) with G the Green's function of (D^2 - k^2)^2
// ([G] = [G'] = [G''] = 0, [G'''] = 1 at z_i; G = 0 and G' = 0 (no_slip) or G'' = 0 (free_slip)
// at each wall), and
//   sigma = k^2 g Delta rho G(z_i, z_i) / eta.
// In each layer G = a1 cosh kz + a2 sinh kz + a3 z cosh kz + a4 z sinh kz (z measured from the
// bottom wall below, from the interface above): an 8 x 8 linear system, solved with Eigen.
#include <Eigen/Dense>
#include <cmath>

namespace rtref {

enum class Wall { no_slip, free_slip };

/// Basis values f_m^{(d)}(z) for m = 0..3 (cosh, sinh, z cosh, z sinh), derivative order d = 0..3.
inline double basis(int m, int d, double k, double z) {
  const double C = std::cosh(k * z), S = std::sinh(k * z);
  switch (m) {
    case 0: return (d % 2 == 0 ? C : S) * std::pow(k, d);
    case 1: return (d % 2 == 0 ? S : C) * std::pow(k, d);
    case 2: {  // z cosh
      const double a = d * std::pow(k, d - 1), b = std::pow(k, d);
      return d == 0 ? z * C : a * (d % 2 == 1 ? C : S) + b * z * (d % 2 == 1 ? S : C);
    }
    default: {  // z sinh
      const double a = d * std::pow(k, d - 1), b = std::pow(k, d);
      return d == 0 ? z * S : a * (d % 2 == 1 ? S : C) + b * z * (d % 2 == 1 ? C : S);
    }
  }
}

/// G(z_i, z_i) for (D^2 - k^2)^2 on [0, H] with the given walls (m^3).
inline double green_diagonal(double k, double H, double zi, Wall bottom, Wall top) {
  Eigen::Matrix<double, 8, 8> M = Eigen::Matrix<double, 8, 8>::Zero();
  Eigen::Matrix<double, 8, 1> r = Eigen::Matrix<double, 8, 1>::Zero();
  const double hu = H - zi;
  for (int m = 0; m < 4; ++m) {
    M(0, m) = basis(m, 0, k, 0.0);
    M(1, m) = basis(m, bottom == Wall::no_slip ? 1 : 2, k, 0.0);
    M(2, 4 + m) = basis(m, 0, k, hu);
    M(3, 4 + m) = basis(m, top == Wall::no_slip ? 1 : 2, k, hu);
    for (int d = 0; d < 4; ++d) {  // upper(s = 0) - lower(z_i) = 0, 0, 0, 1
      M(4 + d, 4 + m) = basis(m, d, k, 0.0);
      M(4 + d, m) = -basis(m, d, k, zi);
    }
  }
  r(7) = 1.0;
  const Eigen::Matrix<double, 8, 1> a = M.fullPivLu().solve(r);
  double G = 0;
  for (int m = 0; m < 4; ++m) G += a(m) * basis(m, 0, k, zi);
  return G;
}

/// Growth rate (1/s) of the two-layer RT mode at wavenumber k (1/m).
inline double growth_rate(double k, double H, double zi, double eta, double g_delta_rho, Wall bottom, Wall top) {
  return k * k * g_delta_rho * green_diagonal(k, H, zi, bottom, top) / eta;
}

/// Wavenumber of the fastest-growing mode by golden section on ln k in [k_lo, k_hi].
inline double fastest_k(double H, double zi, Wall bottom, Wall top, double k_lo, double k_hi) {
  double a = std::log(k_lo), b = std::log(k_hi);
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  auto f = [&](double u) { return growth_rate(std::exp(u), H, zi, 1.0, 1.0, bottom, top); };
  double x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = f(x1), f2 = f(x2);
  while (b - a > 1e-12) {
    if (f1 > f2) { b = x2; x2 = x1; f2 = f1; x1 = b - g * (b - a); f1 = f(x1); }
    else { a = x1; x1 = x2; f1 = f2; x2 = a + g * (b - a); f2 = f(x2); }
  }
  return std::exp(0.5 * (a + b));
}

}  // namespace rtref
