// mu(I) rheology and its inverse (see closures/mu_of_i.hpp).
#include "granrt/continuum/closures/mu_of_i.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "granrt/errors.hpp"

namespace granrt::continuum {

double MuOfI::inverse(double mu) const {
  if (!(mu > mu_s && mu < mu_2)) {
    std::ostringstream os;
    os << "mu(I) has no inverse at mu = " << mu << ": steady flow needs mu_s = " << mu_s << " < mu < mu_2 = " << mu_2;
    throw InputError(os.str());
  }
  return I_0 * (mu - mu_s) / (mu_2 - mu);
}

double MuOfI::I_of_slope(double theta_rad) const {
  const double t = std::tan(theta_rad);
  if (!(t > mu_s && t < mu_2)) {
    const double deg = 180.0 / std::numbers::pi;
    std::ostringstream os;
    os << "geometry.theta_deg = " << theta_rad * deg << ": a steady mu(I) base flow needs mu_s < tan(theta) < mu_2, i.e. "
       << std::atan(mu_s) * deg << " < theta_deg < " << std::atan(mu_2) * deg << " (mu_s = " << mu_s
       << ", mu_2 = " << mu_2 << "); tan(theta) = " << t;
    throw InputError(os.str());
  }
  return inverse(t);
}

void MuOfI::validate(const std::string& origin) const {
  if (!(mu_s > 0.0 && mu_2 > mu_s && I_0 > 0.0)) {
    std::ostringstream os;
    os << origin << ": mu(I) parameters need 0 < mu_s < mu_2 and I_0 > 0 (mu_s = " << mu_s << ", mu_2 = " << mu_2
       << ", I_0 = " << I_0 << ")";
    throw InputError(os.str());
  }
}

}  // namespace granrt::continuum
