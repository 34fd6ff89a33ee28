// Reduced density and transverse-velocity statistics.
#include "granrt/diagnostics/profiles.hpp"

#include <algorithm>
#include <cmath>

#include "granrt/mixture.hpp"

namespace granrt::diag {

Field reduced_density(const Field& c, const Field& phi, double density_ratio) {
  Field r(c.grid);
  for (size_t j = 0; j < r.v.size(); ++j) r.v[j] = Mixture::reduced_density(c.v[j], phi.v[j], density_ratio);
  return r;
}

TransverseSums transverse_sums(const Field& u, const Field& w) {
  TransverseSums s;
  for (size_t j = 0; j < u.v.size(); ++j) {
    const double q = u.v[j] * u.v[j] + w.v[j] * w.v[j];
    s.sum_sq += q;
    s.max_speed = std::max(s.max_speed, std::sqrt(q));
  }
  s.cells = static_cast<double>(u.v.size());
  return s;
}

TransverseStats transverse_stats(const TransverseSums& s) {
  TransverseStats t;
  t.max_speed = s.max_speed;
  t.vrms = s.cells > 0 ? std::sqrt(s.sum_sq / s.cells) : 0.0;
  return t;
}

TransverseStats transverse_stats(const Field& u, const Field& w) { return transverse_stats(transverse_sums(u, w)); }

}  // namespace granrt::diag
