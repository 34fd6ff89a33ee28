// Free-surface height and the surface over bands (definitions in free_surface.hpp).
#include "granrt/diagnostics/free_surface.hpp"

#include <cmath>
#include <stdexcept>

namespace granrt::diag {

std::vector<double> free_surface_height(const Field& phi, double H_nominal) {
  const Grid& g = phi.grid;
  if (g.nx <= 0 || g.nz < 2 || phi.v.size() != g.size() || !(H_nominal > 0))
    throw std::invalid_argument("free_surface_height: empty grid or non-positive nominal depth");
  std::vector<double> h(static_cast<size_t>(g.nx));
  for (int i = 0; i < g.nx; ++i) {
    double bulk = 0;
    int n = 0;
    for (int k = 0; k < g.nz; ++k)
      if (g.z(k) >= 0.25 * H_nominal && g.z(k) <= 0.75 * H_nominal) {
        bulk += phi(i, k);
        ++n;
      }
    if (n == 0) {  // a grid coarser than half the depth: the middle cell
      const int k = std::min(g.nz - 1, static_cast<int>(0.5 * H_nominal / g.dz()));
      bulk = phi(i, k);
      n = 1;
    }
    bulk /= n;
    const double half = 0.5 * bulk;
    if (!(bulk > 0) || phi(i, g.nz - 1) >= half) return {};
    int k = g.nz - 2;
    while (k >= 0 && phi(i, k) < half) --k;
    if (k < 0) return {};
    // phi(i, k) >= half > phi(i, k + 1): linear between the two centres.
    const double a = phi(i, k), b = phi(i, k + 1);
    h[static_cast<size_t>(i)] = g.z(k) + (a - half) / (a - b) * g.dz();
  }
  return h;
}

SurfaceOverBands surface_over_bands(const std::vector<double>& h, const std::vector<double>& c_bar) {
  SurfaceOverBands s;
  const size_t n = h.size();
  if (n < 2 || c_bar.size() != n) return s;
  double hm = 0, cm = 0;
  for (size_t i = 0; i < n; ++i) {
    hm += h[i] / static_cast<double>(n);
    cm += c_bar[i] / static_cast<double>(n);
  }
  double shh = 0, scc = 0, shc = 0, h_large = 0, h_small = 0;
  int n_large = 0, n_small = 0;
  for (size_t i = 0; i < n; ++i) {
    const double dh = h[i] - hm, dc = c_bar[i] - cm;
    shh += dh * dh;
    scc += dc * dc;
    shc += dh * dc;
    if (dc > 0) {
      h_large += h[i];
      ++n_large;
    } else {
      h_small += h[i];
      ++n_small;
    }
  }
  s.rms_m = std::sqrt(shh / static_cast<double>(n));
  // Uniform on the scale of round-off: nothing to correlate.
  if (!(scc > 1e-24 * n) || !(shh > 0) || n_large == 0 || n_small == 0) return s;
  s.defined = true;
  s.correlation = shc / std::sqrt(shh * scc);
  s.slope_m = shc / scc;
  s.band_dip_m = h_large / n_large - h_small / n_small;
  return s;
}

WindowedSurface windowed_surface(const std::vector<double>& times_s, const std::vector<std::vector<double>>& h,
                                 const std::vector<std::vector<double>>& c_bar, double t_s, const NoiseWindow& window) {
  if (h.size() != times_s.size() || c_bar.size() != times_s.size())
    throw std::invalid_argument("windowed_surface: times, heights and c_bar differ in count");
  WindowedSurface w;
  w.window = select_window(times_s, t_s, window.width_s);
  std::vector<SurfaceOverBands> s;
  for (size_t j : w.window.members) {
    const auto q = surface_over_bands(h[j], c_bar[j]);
    if (q.defined) s.push_back(q);
  }
  w.snapshots = static_cast<int>(s.size());
  if (s.empty()) return w;
  const double n = static_cast<double>(s.size());
  for (const auto& q : s) {
    w.band_dip_m += q.band_dip_m / n;
    w.correlation += q.correlation / n;
    w.rms_m += q.rms_m / n;
  }
  if (s.size() >= 2) {
    double vd = 0, vc = 0;
    for (const auto& q : s) {
      vd += (q.band_dip_m - w.band_dip_m) * (q.band_dip_m - w.band_dip_m);
      vc += (q.correlation - w.correlation) * (q.correlation - w.correlation);
    }
    w.band_dip_standard_error_m = std::sqrt(vd / (n - 1) / n);
    w.correlation_standard_error = std::sqrt(vc / (n - 1) / n);
  }
  w.noise_known = w.snapshots >= std::max(2, window.min_snapshots);
  return w;
}

}  // namespace granrt::diag
