// Vertical flux balance of large grains (transport/flux_balance.hpp).
#include "granrt/continuum/transport/flux_balance.hpp"

#include <stdexcept>

namespace granrt::continuum {

FluxBalance flux_balance(const diag::Grid& g, const std::vector<double>& c, const FaceVelocity& uw,
                         const TransportCoefficients& k) {
  const size_t faces = g.size() + static_cast<size_t>(g.nx);
  if (c.size() != g.size() || uw.w.size() != faces || k.ws.size() != faces || k.Dz.size() != faces)
    throw std::invalid_argument("flux_balance: c, w, w_s and D_z are not on the grid");
  FluxBalance b;
  const int nf = g.nz - 1;
  b.advective_m_s.assign(static_cast<size_t>(std::max(nf, 0)), 0.0);
  b.segregation_m_s = b.advective_m_s;
  b.diffusive_m_s = b.advective_m_s;
  for (int f = 1; f < g.nz; ++f) {
    double a = 0, s = 0, d = 0;
    for (int i = 0; i < g.nx; ++i) {
      const double lo = c[g.index(i, f - 1)], hi = c[g.index(i, f)];
      const double cf = 0.5 * (lo + hi);
      const size_t q = static_cast<size_t>(i) + static_cast<size_t>(g.nx) * f;
      a += uw.w[q] * cf;
      s += k.ws[q] * cf * (1 - cf);
      d -= k.Dz[q] * (hi - lo) / g.dz();
    }
    const size_t j = static_cast<size_t>(f - 1);
    b.advective_m_s[j] = a / g.nx;
    b.segregation_m_s[j] = s / g.nx;
    b.diffusive_m_s[j] = d / g.nx;
    b.advective_m2_s += b.advective_m_s[j] * g.dz();
    b.segregation_m2_s += b.segregation_m_s[j] * g.dz();
    b.diffusive_m2_s += b.diffusive_m_s[j] * g.dz();
  }
  return b;
}

}  // namespace granrt::continuum
