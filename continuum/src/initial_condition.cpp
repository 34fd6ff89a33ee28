// Initial concentration field (see initial_condition.hpp).
#include "granrt/continuum/initial_condition.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace granrt::continuum {

namespace {
// Cell average over [z0, z1] of (1 + tanh((z - zi)/w))/2, exact: the antiderivative is
// (z + w log cosh((z - zi)/w))/2, written stably for large arguments.
double tanh_cell_average(double z0, double z1, double zi, double w) {
  auto F = [&](double z) {
    const double a = (z - zi) / w;
    const double logcosh = std::fabs(a) + std::log1p(std::exp(-2 * std::fabs(a))) - std::log(2.0);
    return 0.5 * (z + w * logcosh);
  };
  return (F(z1) - F(z0)) / (z1 - z0);
}
}  // namespace

diag::Field initial_concentration(const Case& c, const diag::Grid& g) {
  diag::Field f(g);
  const double H = g.H;
  const double unit = c.length_unit_m();
  if (c.str("initial.kind") == "homogeneous") {
    std::fill(f.v.begin(), f.v.end(), c.real("initial.large_fraction"));
  } else {
    const double h0 = c.real("initial.interface_height");
    const double amp = c.real("initial.perturbation_amplitude");
    const double lam = c.real("initial.perturbation_wavelength") * unit;
    const double w = c.real("initial.smoothing_width") * unit;
    for (int i = 0; i < g.nx; ++i) {
      const double x = g.x(i);
      const double zi = H * (h0 + (lam > 0 ? amp * std::cos(2 * std::numbers::pi * x / lam) : 0.0));
      for (int k = 0; k < g.nz; ++k) {
        const double z0 = k * g.dz(), z1 = z0 + g.dz();
        if (w > 0) {
          f(i, k) = tanh_cell_average(z0, z1, zi, w);
        } else {
          // Sharp interface: the cell's volume fraction above z_i.
          f(i, k) = std::clamp((z1 - std::max(z0, zi)) / g.dz(), 0.0, 1.0);
        }
      }
    }
  }
  const double noise = c.real("initial.noise");
  if (noise > 0) {
    std::mt19937_64 rng(static_cast<uint64_t>(c.integer("initial.seed")));
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    std::vector<double> r(f.v.size());
    double mean = 0;
    for (auto& x : r) {
      x = U(rng);
      mean += x;
    }
    mean /= static_cast<double>(r.size());
    // Scale per cell so that the perturbation never leaves [0, 1]: amplitude
    // noise * min(1, headroom / noise). Mean-free up to that local scaling;
    // the residual mean is removed proportionally to the available headroom.
    double added = 0, room_sum = 0;
    for (size_t j = 0; j < r.size(); ++j) {
      const double cj = f.v[j];
      const double room = std::min(cj, 1.0 - cj);
      const double d = (r[j] - mean) * std::min(noise, room);
      f.v[j] = cj + d;
      added += d;
      room_sum += std::min(f.v[j], 1.0 - f.v[j]);
    }
    if (room_sum > 0 && added != 0) {
      // Remove the net change where there is room (keeps bounds: |added| << room_sum).
      for (auto& x : f.v) {
        const double room = std::min(x, 1.0 - x);
        x -= added * room / room_sum;
      }
    }
  }
  return f;
}

}  // namespace granrt::continuum
