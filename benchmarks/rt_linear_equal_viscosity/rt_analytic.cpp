// Layered-column linear Stokes solution and two-layer Rayleigh–Taylor dispersion relation
// (derivation in rt_analytic.hpp).
#include "rt_analytic.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "granrt/errors.hpp"

namespace granrt::continuum::rt {

namespace {
/// n-th derivative (w.r.t. s = k zeta) of the four basis functions cosh s, sinh s, s cosh s, s sinh s.
void basis(double s, int n, double out[4]) {
  const double c = std::cosh(s), sh = std::sinh(s);
  const bool odd = n % 2 == 1;
  out[0] = odd ? sh : c;
  out[1] = odd ? c : sh;
  // d^n (s cosh s) = n (d^{n-1} cosh) + s d^n cosh ; likewise for s sinh s
  out[2] = n * (odd ? c : sh) + s * (odd ? sh : c);
  out[3] = n * (odd ? sh : c) + s * (odd ? c : sh);
}
}  // namespace

LayeredStokesMode::LayeredStokesMode(std::vector<Layer> layers, WallBc bottom, WallBc top, double k,
                                     std::vector<double> interface_force)
    : layers_(std::move(layers)), k_(k) {
  const int N = static_cast<int>(layers_.size());
  if (N < 1) throw InputError("LayeredStokesMode: need at least one layer");
  if (!(k > 0.0) || !std::isfinite(k)) throw InputError("LayeredStokesMode: wavenumber must be positive");
  if (static_cast<int>(interface_force.size()) != N - 1)
    throw InputError("LayeredStokesMode: need " + std::to_string(N - 1) + " interface forces");
  double z = 0.0;
  for (const Layer& l : layers_) {
    if (!(l.thickness > 0.0) || !(l.viscosity > 0.0))
      throw InputError("LayeredStokesMode: layer thickness and viscosity must be positive");
    z0_.push_back(z);
    z += l.thickness;
  }
  coeff_.assign(4 * N, 0.0);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(4 * N, 4 * N);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(4 * N);
  // Row of "sum_n weight_n * d^n W / dz^n" of layer l evaluated at local coordinate zeta.
  auto put = [&](int row, int l, double zeta, const double weight[4], double sign) {
    const double scale = 1.0 / std::cosh(0.5 * k_ * layers_[l].thickness);
    double b[4];
    for (int n = 0; n < 4; ++n) {
      if (weight[n] == 0.0) continue;
      basis(k_ * zeta, n, b);
      const double kn = std::pow(k_, n);
      for (int q = 0; q < 4; ++q) M(row, 4 * l + q) += sign * weight[n] * kn * b[q] * scale;
    }
  };
  auto wall_weights = [](WallBc bc, double w[4]) {
    w[0] = w[1] = w[2] = w[3] = 0.0;
    (bc == WallBc::no_slip ? w[1] : w[2]) = 1.0;
  };
  const double value[4] = {1, 0, 0, 0};
  int row = 0;
  double w[4];
  // bottom wall
  put(row++, 0, -0.5 * layers_[0].thickness, value, 1.0);
  wall_weights(bottom, w);
  put(row++, 0, -0.5 * layers_[0].thickness, w, 1.0);
  // interfaces: above minus below
  for (int i = 0; i + 1 < N; ++i) {
    const double zb = 0.5 * layers_[i].thickness, za = -0.5 * layers_[i + 1].thickness;
    const double ea = layers_[i + 1].viscosity, eb = layers_[i].viscosity, k2 = k_ * k_;
    const double dvalue[4] = {0, 1, 0, 0};
    const double shear_a[4] = {ea * k2, 0, ea, 0}, shear_b[4] = {eb * k2, 0, eb, 0};
    // sigma_zz = -(eta/k^2) (W''' - 3 k^2 W')
    const double normal_a[4] = {0, 3.0 * ea, 0, -ea / k2}, normal_b[4] = {0, 3.0 * eb, 0, -eb / k2};
    put(row, i + 1, za, value, 1.0);
    put(row++, i, zb, value, -1.0);
    put(row, i + 1, za, dvalue, 1.0);
    put(row++, i, zb, dvalue, -1.0);
    put(row, i + 1, za, shear_a, 1.0);
    put(row++, i, zb, shear_b, -1.0);
    put(row, i + 1, za, normal_a, 1.0);
    put(row, i, zb, normal_b, -1.0);
    rhs(row++) = -interface_force[i];
  }
  // top wall
  put(row++, N - 1, 0.5 * layers_[N - 1].thickness, value, 1.0);
  wall_weights(top, w);
  put(row++, N - 1, 0.5 * layers_[N - 1].thickness, w, 1.0);
  const Eigen::VectorXd c = M.fullPivLu().solve(rhs);
  for (int q = 0; q < 4 * N; ++q) coeff_[q] = c(q);
}

int LayeredStokesMode::layer_of(double z) const {
  int l = 0;
  while (l + 1 < static_cast<int>(layers_.size()) && z >= z0_[l + 1]) ++l;
  return l;
}

double LayeredStokesMode::derivative(double z, int order) const {
  const int l = layer_of(z);
  const double zeta = z - z0_[l] - 0.5 * layers_[l].thickness;
  const double scale = 1.0 / std::cosh(0.5 * k_ * layers_[l].thickness);
  double b[4];
  basis(k_ * zeta, order, b);
  double s = 0.0;
  for (int q = 0; q < 4; ++q) s += coeff_[4 * l + q] * b[q];
  return s * std::pow(k_, order) * scale;
}

double LayeredStokesMode::W(double z) const { return derivative(z, 0); }
double LayeredStokesMode::dW(double z) const { return derivative(z, 1); }
double LayeredStokesMode::d2W(double z) const { return derivative(z, 2); }
double LayeredStokesMode::d3W(double z) const { return derivative(z, 3); }
double LayeredStokesMode::U(double z) const { return -dW(z) / k_; }
double LayeredStokesMode::pressure(double z) const {
  return layers_[layer_of(z)].viscosity * (d3W(z) - k_ * k_ * dW(z)) / (k_ * k_);
}
double LayeredStokesMode::normal_stress(double z) const {
  return -pressure(z) + 2.0 * layers_[layer_of(z)].viscosity * dW(z);
}
double LayeredStokesMode::interface_height(int i) const { return z0_.at(i + 1); }
double LayeredStokesMode::depth() const { return z0_.back() + layers_.back().thickness; }

double growth_rate(const TwoLayerSetup& s, double k) {
  const double A = 1.0;  // the response is linear in A
  const LayeredStokesMode mode({{s.thickness_bottom, s.viscosity_bottom}, {s.thickness_top, s.viscosity_top}},
                               s.bottom, s.top, k, {(s.density_top - s.density_bottom) * s.gravity * A});
  return mode.W(s.thickness_bottom) / A;
}

FastestGrowingMode fastest_growing_mode_scan(const TwoLayerSetup& s, double k_min, double k_max, int samples) {
  if (samples < 3 || !(k_min > 0.0) || !(k_max > k_min)) throw InputError("fastest_growing_mode_scan: bad range");
  FastestGrowingMode best;
  best.growth_rate = -INFINITY;
  best.wavenumber_step = (k_max - k_min) / (samples - 1);
  for (int n = 0; n < samples; ++n) {
    const double k = k_min + n * best.wavenumber_step;
    const double g = growth_rate(s, k);
    if (g > best.growth_rate) {
      best.growth_rate = g;
      best.wavenumber = k;
    }
  }
  best.wavelength = 2.0 * M_PI / best.wavenumber;
  return best;
}

FastestGrowingMode fastest_growing_mode(const TwoLayerSetup& s, double k_min, double k_max, double tol_k) {
  const FastestGrowingMode scan = fastest_growing_mode_scan(s, k_min, k_max, 201);
  double a = std::max(k_min, scan.wavenumber - scan.wavenumber_step);
  double b = std::min(k_max, scan.wavenumber + scan.wavenumber_step);
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - r * (b - a), d = a + r * (b - a);
  double fc = growth_rate(s, c), fd = growth_rate(s, d);
  while (b - a > tol_k) {
    if (fc > fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - r * (b - a);
      fc = growth_rate(s, c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + r * (b - a);
      fd = growth_rate(s, d);
    }
  }
  FastestGrowingMode m;
  m.wavenumber = 0.5 * (a + b);
  m.growth_rate = growth_rate(s, m.wavenumber);
  m.wavelength = 2.0 * M_PI / m.wavenumber;
  return m;
}

}  // namespace granrt::continuum::rt
