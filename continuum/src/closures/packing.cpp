// Solid fraction phi(c) and bulk density (see closures/packing.hpp).
#include "granrt/continuum/closures/packing.hpp"

#include <algorithm>
#include <sstream>

#include "granrt/continuum/closures/material.hpp"
#include "granrt/errors.hpp"

namespace granrt::continuum {

double Packing::bulk_density(double c, const Material& m) const { return phi(c) * m.rho_p(c); }

void Packing::validate(const std::string& origin) const {
  // phi is quadratic in c: its extrema on [0, 1] are at the ends or at the vertex.
  double lo = std::min(phi(0.0), phi(1.0)), hi = std::max(phi(0.0), phi(1.0));
  if (mix_excess != 0.0) {
    const double cv = 0.5 + (phi_large - phi_small) / (8.0 * mix_excess);
    if (cv > 0.0 && cv < 1.0) {
      lo = std::min(lo, phi(cv));
      hi = std::max(hi, phi(cv));
    }
  }
  if (!(lo > 0.3 && hi < 0.74)) {
    std::ostringstream os;
    os << origin << ": packing gives phi(c) in [" << lo << ", " << hi
       << "] over 0 <= c <= 1; a flowing granular packing needs 0.3 < phi < 0.74 (phi_small = " << phi_small
       << ", phi_large = " << phi_large << ", mix_excess = " << mix_excess << ")";
    throw InputError(os.str());
  }
}

}  // namespace granrt::continuum
