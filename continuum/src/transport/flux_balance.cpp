// Vertical flux balance of large grains (transport/flux_balance.hpp).
#include "granrt/continuum/transport/flux_balance.hpp"

#include <algorithm>
#include <stdexcept>

namespace granrt::continuum {

FluxRowSums flux_row_sums(const diag::Grid& g, const std::vector<double>& c, const FaceVelocity& uw,
                          const TransportCoefficients& k, int first, int columns) {
  const size_t faces = g.size() + static_cast<size_t>(g.nx);
  if (c.size() != g.size() || uw.w.size() != faces || k.ws.size() != faces || k.Dz.size() != faces)
    throw std::invalid_argument("flux_balance: c, w, w_s and D_z are not on the grid");
  if (first < 0 || columns < 0 || first + columns > g.nx) throw std::invalid_argument("flux_balance: columns outside the grid");
  FluxRowSums r;
  const size_t nf = static_cast<size_t>(std::max(g.nz - 1, 0));
  r.advective.assign(nf, 0.0);
  r.segregation.assign(nf, 0.0);
  r.diffusive.assign(nf, 0.0);
  for (int f = 1; f < g.nz; ++f) {
    double a = 0, s = 0, d = 0;
    for (int i = first; i < first + columns; ++i) {
      const double lo = c[g.index(i, f - 1)], hi = c[g.index(i, f)];
      const double cf = 0.5 * (lo + hi);
      const size_t q = static_cast<size_t>(i) + static_cast<size_t>(g.nx) * f;
      a += uw.w[q] * cf;
      s += k.ws[q] * cf * (1 - cf);
      d -= k.Dz[q] * (hi - lo) / g.dz();
    }
    const size_t j = static_cast<size_t>(f - 1);
    r.advective[j] = a;
    r.segregation[j] = s;
    r.diffusive[j] = d;
  }
  return r;
}

FluxBalance flux_balance_of_rows(const FluxRowSums& rows, int nx, double dz) {
  FluxBalance b;
  b.advective_m_s.resize(rows.advective.size());
  b.segregation_m_s.resize(rows.advective.size());
  b.diffusive_m_s.resize(rows.advective.size());
  for (size_t j = 0; j < rows.advective.size(); ++j) {
    b.advective_m_s[j] = rows.advective[j] / nx;
    b.segregation_m_s[j] = rows.segregation[j] / nx;
    b.diffusive_m_s[j] = rows.diffusive[j] / nx;
    b.advective_m2_s += b.advective_m_s[j] * dz;
    b.segregation_m2_s += b.segregation_m_s[j] * dz;
    b.diffusive_m2_s += b.diffusive_m_s[j] * dz;
  }
  return b;
}

FluxBalance flux_balance(const diag::Grid& g, const std::vector<double>& c, const FaceVelocity& uw,
                         const TransportCoefficients& k) {
  return flux_balance_of_rows(flux_row_sums(g, c, uw, k, 0, g.nx), g.nx, g.dz());
}

}  // namespace granrt::continuum
