// Convective flux of large grains (convective_flux.hpp).
#include "granrt/diagnostics/convective_flux.hpp"

#include <cmath>
#include <stdexcept>

namespace granrt::diag {

ConvectiveFlux convective_flux(const Field& c, const Field& w, const Field* phi) {
  const Grid& g = c.grid;
  if (w.v.size() != c.v.size() || w.grid.nx != g.nx || w.grid.nz != g.nz || (phi && phi->v.size() != c.v.size()))
    throw std::invalid_argument("convective_flux: c, w and phi are not on one grid");
  ConvectiveFlux out;
  out.profile_m_s.assign(static_cast<size_t>(g.nz), 0.0);
  for (int k = 0; k < g.nz; ++k) {
    double s = 0, sc = 0;
    for (int i = 0; i < g.nx; ++i) {
      const double p = phi ? (*phi)(i, k) : 1.0;
      s += p;
      sc += p * c(i, k);
    }
    if (!(s > 0)) continue;
    const double cbar = sc / s;
    double f = 0;
    for (int i = 0; i < g.nx; ++i) f += (phi ? (*phi)(i, k) : 1.0) * (c(i, k) - cbar) * w(i, k);
    out.profile_m_s[static_cast<size_t>(k)] = f / s;
    out.integral_m2_s += f / s * g.dz();
  }
  return out;
}

WindowedConvectiveFlux windowed_convective_flux(const std::vector<double>& times_s, const std::vector<const Field*>& c,
                                                const std::vector<const Field*>& w, const std::vector<const Field*>& phi,
                                                double t_s, const NoiseWindow& window) {
  if (c.size() != times_s.size() || w.size() != times_s.size() || phi.size() != times_s.size())
    throw std::invalid_argument("windowed_convective_flux: one c, w and phi per time");
  WindowedConvectiveFlux out;
  out.window = select_window(times_s, t_s, window.width_s);
  std::vector<double> q;
  for (size_t n : out.window.members) {
    const ConvectiveFlux f = convective_flux(*c[n], *w[n], phi[n]);
    if (out.profile_m_s.empty()) out.profile_m_s.assign(f.profile_m_s.size(), 0.0);
    for (size_t k = 0; k < f.profile_m_s.size(); ++k) out.profile_m_s[k] += f.profile_m_s[k];
    q.push_back(f.integral_m2_s);
  }
  out.snapshots = static_cast<int>(q.size());
  if (q.empty()) return out;
  for (double& x : out.profile_m_s) x /= static_cast<double>(q.size());
  double m = 0;
  for (double x : q) m += x / static_cast<double>(q.size());
  out.integral_m2_s = m;
  if (q.size() >= 2) {
    double v = 0;
    for (double x : q) v += (x - m) * (x - m) / static_cast<double>(q.size() - 1);
    out.integral_standard_error_m2_s = std::sqrt(v / static_cast<double>(q.size()));
  }
  out.noise_known = out.snapshots >= window.min_snapshots;
  return out;
}

}  // namespace granrt::diag
