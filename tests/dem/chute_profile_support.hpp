#pragma once
// Helpers for the chute-flow tests (docs/dem-chute.md): time-averaged downslope velocity
// and solid-volume profiles in z bins, the overburden depth, and the fit of the velocity deficit
// to a power of the depth, v(z) = v0 - A zeta(z)^alpha.
//
// Depth coordinate. Bagnold scaling is a statement about pressure: with a constant inertial
// number I, the shear rate is gammadot = (I/d) sqrt(p/rho_p) and p(z) = rho_p g cos(theta) zeta(z),
// where zeta(z) is the solid volume per unit area above z (the overburden, in d). Then
// dv/dz ~ zeta^(1/2) and v0 - v ~ zeta^(3/2) wherever the solid fraction is uniform. Using the
// overburden instead of a geometric depth h - z removes the free parameter h (the position of
// a dilute, fuzzy surface), which otherwise trades off against alpha in the fit. The exponent
// does not depend on the normalisation of zeta (a constant factor is absorbed by A).
#include <cmath>
#include <cstddef>
#include <vector>

#include "granrt/dem/engine.hpp"

namespace granrt::dem::test {

/// Bins of width dz from z = 0 (the base plane) upwards.
struct ChuteProfile {
  double dz = 0;
  std::vector<double> sum_v, count, volume;  ///< per bin: sum of v_y, particle count, solid volume
  int samples = 0;

  ChuteProfile(double bin_width, int nbins) : dz(bin_width), sum_v(nbins, 0.0), count(nbins, 0.0), volume(nbins, 0.0) {}

  void add(const Engine& e) {
    const Particles& p = e.particles();
    const int nb = static_cast<int>(count.size());
    for (std::size_t i = 0; i < p.n_moving; ++i) {
      const int b = static_cast<int>(std::floor(p.z[i] / dz));
      if (b < 0 || b >= nb) continue;
      sum_v[b] += p.vy[i];
      count[b] += 1;
      volume[b] += 4.0 / 3.0 * M_PI * p.radius[i] * p.radius[i] * p.radius[i];
    }
    ++samples;
  }
  void merge(const ChuteProfile& o) {
    for (std::size_t b = 0; b < count.size(); ++b) {
      sum_v[b] += o.sum_v[b];
      count[b] += o.count[b];
      volume[b] += o.volume[b];
    }
    samples += o.samples;
  }
  double z(int b) const { return (b + 0.5) * dz; }
  double v(int b) const { return count[b] > 0 ? sum_v[b] / count[b] : 0.0; }
  /// Time-averaged solid fraction of bin b (centre binning) in a box of area `area`.
  double phi(int b, double area) const { return volume[b] / (samples * area * dz); }
  /// Overburden at the bin centre: solid volume per unit area above z, in units of `unit` (m).
  double zeta(int b, double area, double unit) const {
    double above = 0.5 * volume[b];
    for (std::size_t k = b + 1; k < volume.size(); ++k) above += volume[k];
    return above / (samples * area * unit);
  }
};

struct PowerFit {
  double alpha = 0, v0 = 0, A = 0, rms = 0;  ///< v = v0 - A x^alpha, rms residual (m/s)
  double se_alpha_ls = 0;                    ///< least-squares standard error (bins independent)
  int n = 0;
};

/// Least squares v = v0 - A x^alpha over the points: linear in (v0, A) for each alpha, alpha by
/// golden-section search on [0.3, 4]; the least-squares standard error of alpha from the
/// Gauss-Newton covariance s^2 (J^T J)^-1 with the residual variance s^2.
inline PowerFit fit_power_deficit(const std::vector<double>& x, const std::vector<double>& v) {
  const std::size_t n = x.size();
  auto solve = [&](double a, double& v0, double& A) {
    double s1 = 0, sx = 0, sxx = 0, sv = 0, sxv = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const double xa = std::pow(x[k], a);
      s1 += 1;
      sx += xa;
      sxx += xa * xa;
      sv += v[k];
      sxv += xa * v[k];
    }
    const double det = s1 * sxx - sx * sx;
    v0 = (sxx * sv - sx * sxv) / det;
    A = -(s1 * sxv - sx * sv) / det;
    double sse = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const double r = v[k] - (v0 - A * std::pow(x[k], a));
      sse += r * r;
    }
    return sse;
  };
  double lo = 0.3, hi = 4.0, v0 = 0, A = 0;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double a1 = hi - g * (hi - lo), a2 = lo + g * (hi - lo);
  double f1 = solve(a1, v0, A), f2 = solve(a2, v0, A);
  for (int it = 0; it < 200 && hi - lo > 1e-10; ++it) {
    if (f1 < f2) {
      hi = a2;
      a2 = a1;
      f2 = f1;
      a1 = hi - g * (hi - lo);
      f1 = solve(a1, v0, A);
    } else {
      lo = a1;
      a1 = a2;
      f1 = f2;
      a2 = lo + g * (hi - lo);
      f2 = solve(a2, v0, A);
    }
  }
  PowerFit f;
  f.alpha = 0.5 * (lo + hi);
  const double sse = solve(f.alpha, f.v0, f.A);
  f.n = static_cast<int>(n);
  f.rms = std::sqrt(sse / n);
  // Gauss-Newton covariance for parameters (v0, A, alpha): J rows (1, -x^a, -A x^a ln x).
  double J[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  for (std::size_t k = 0; k < n; ++k) {
    const double xa = std::pow(x[k], f.alpha);
    const double r[3] = {1.0, -xa, -f.A * xa * std::log(x[k])};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) J[i][j] += r[i] * r[j];
  }
  // (J^T J)^-1 [2][2] by cofactors.
  const double det = J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) - J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
                     J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
  const double inv22 = (J[0][0] * J[1][1] - J[0][1] * J[1][0]) / det;
  const double s2 = n > 3 ? sse / (n - 3) : 0.0;
  f.se_alpha_ls = std::sqrt(s2 * inv22);
  return f;
}

/// Least-squares slope dy/dt of the samples with a < t <= b.
inline double ls_slope(const std::vector<double>& t, const std::vector<double>& y, double a, double b) {
  double st = 0, sy = 0, stt = 0, sty = 0;
  int n = 0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] > a && t[k] <= b) {
      st += t[k];
      sy += y[k];
      stt += t[k] * t[k];
      sty += t[k] * y[k];
      ++n;
    }
  return (n * sty - st * sy) / (n * stt - st * st);
}

/// Mean of the samples with a < t <= b.
inline double window_mean(const std::vector<double>& t, const std::vector<double>& y, double a, double b) {
  double s = 0;
  int n = 0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] > a && t[k] <= b) {
      s += y[k];
      ++n;
    }
  return n ? s / n : 0.0;
}

}  // namespace granrt::dem::test
