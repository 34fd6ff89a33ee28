// Segregation velocity laws (see closures/segregation_velocity.hpp).
#include "granrt/continuum/closures/segregation_velocity.hpp"

#include <cmath>

#include "granrt/continuum/material.hpp"

namespace granrt::continuum {

double SegregationVelocity::S(double c, const Material& m) const {
  const double lnRd = std::log(m.size_ratio), lnRr = std::log(m.density_ratio);
  double s = C_size * lnRd - C_dens * lnRr;  // size lifts, density sinks the large grains
  if (law == SegregationLaw::duan) s += c * (C_size_c * lnRd - C_dens_c * lnRr);
  return s;
}

static double length_scale(SegregationLength len, double c, const Material& m) {
  return len == SegregationLength::d_small ? m.d_small : m.d_bar(c);
}

static double weakening(const SegregationVelocity& s, double c, double p, const Material& m) {
  if (!s.pressure_weakening) return 1.0;
  const double p_ref = s.C_p * m.rho_p(c) * m.gravity * m.d_bar(c);  // Pa
  return 1.0 / (1.0 + p / p_ref);
}

double SegregationVelocity::w_s(double c, double gammadot, double p, const Material& m) const {
  return gammadot * length_scale(length, c, m) * S(c, m) * weakening(*this, c, p, m);
}

double SegregationVelocity::dws_dc(double c, double gammadot, double p, const Material& m) const {
  // Analytic derivative of the product gammadot l(c) S(c) f_p(c).
  const double lnRd = std::log(m.size_ratio), lnRr = std::log(m.density_ratio);
  const double l = length_scale(length, c, m);
  const double dl = length == SegregationLength::d_small ? 0.0 : m.d_large() - m.d_small;
  const double s = S(c, m);
  const double ds = law == SegregationLaw::duan ? C_size_c * lnRd - C_dens_c * lnRr : 0.0;
  double f = 1.0, df = 0.0;
  if (pressure_weakening) {
    const double p_ref = C_p * m.rho_p(c) * m.gravity * m.d_bar(c);
    const double dp_ref = C_p * m.gravity *
                          ((m.rho_large() - m.rho_small) * m.d_bar(c) + m.rho_p(c) * (m.d_large() - m.d_small));
    f = 1.0 / (1.0 + p / p_ref);
    df = f * f * p * dp_ref / (p_ref * p_ref);
  }
  return gammadot * (dl * s * f + l * ds * f + l * s * df);
}

const char* to_string(SegregationLaw law) { return law == SegregationLaw::fan ? "fan" : "duan"; }
const char* to_string(SegregationLength len) { return len == SegregationLength::d_small ? "d_small" : "d_bar"; }

}  // namespace granrt::continuum
