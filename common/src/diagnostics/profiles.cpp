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

TransverseStats transverse_stats(const Field& u, const Field& w) {
  TransverseStats s;
  double sum = 0;
  for (size_t j = 0; j < u.v.size(); ++j) {
    const double q = u.v[j] * u.v[j] + w.v[j] * w.v[j];
    sum += q;
    s.max_speed = std::max(s.max_speed, std::sqrt(q));
  }
  s.vrms = u.v.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(u.v.size()));
  return s;
}

}  // namespace granrt::diag
