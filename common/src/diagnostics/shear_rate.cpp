// Local shear rate of the downslope flow (shear_rate.hpp).
#include "granrt/diagnostics/shear_rate.hpp"

#include <algorithm>
#include <cmath>

namespace granrt::diag {

double shear_rate(const Field& v, int i, int k) {
  const Grid& g = v.grid;
  const int lo = std::max(0, k - 1), hi = std::min(g.nz - 1, k + 1);
  if (hi == lo) return 0.0;
  return std::fabs((v(i, hi) - v(i, lo)) / ((hi - lo) * g.dz()));
}

}  // namespace granrt::diag
