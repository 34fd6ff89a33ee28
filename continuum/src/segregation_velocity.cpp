// Segregation velocity laws (see closures/segregation_velocity.hpp).
#include "granrt/continuum/closures/segregation_velocity.hpp"

#include <algorithm>
#include <cmath>

#include "granrt/continuum/material.hpp"

namespace granrt::continuum {

double SegregationVelocity::S(double c, const Material& m) const {
  const double lnRd = std::log(m.size_ratio), lnRr = std::log(m.density_ratio);
  switch (law) {  // size lifts, density sinks the large grains
    case SegregationLaw::fan:
      return C_size * lnRd - C_dens * lnRr;
    case SegregationLaw::duan:
      return C_size * lnRd - C_dens * lnRr + c * (C_size_c * lnRd - C_dens_c * lnRr);
    case SegregationLaw::asymmetric:
      return C_size * lnRd * std::exp(beta_size * (c - 0.5)) - C_dens * lnRr * std::exp(beta_dens * (c - 0.5));
  }
  return 0.0;
}

double SegregationVelocity::dS_dc(double c, const Material& m) const {
  const double lnRd = std::log(m.size_ratio), lnRr = std::log(m.density_ratio);
  switch (law) {
    case SegregationLaw::fan:
      return 0.0;
    case SegregationLaw::duan:
      return C_size_c * lnRd - C_dens_c * lnRr;
    case SegregationLaw::asymmetric:
      return beta_size * C_size * lnRd * std::exp(beta_size * (c - 0.5)) -
             beta_dens * C_dens * lnRr * std::exp(beta_dens * (c - 0.5));
  }
  return 0.0;
}

static double length_scale(SegregationLength len, double c, const Material& m) {
  return len == SegregationLength::d_small ? m.d_small : m.d_bar(c);
}

static double weakening(const SegregationVelocity& s, double c, double p, const Material& m) {
  if (!s.pressure_weakening) return 1.0;
  const double p_ref = s.C_p * m.rho_p(c) * m.gravity * m.d_bar(c);  // Pa
  return 1.0 / (1.0 + p / p_ref);
}

// (I / I_ref)^(-n_I) and its c-derivative at fixed gammadot, p (through d_bar(c), rho_p(c)).
static void inertial_factor(const SegregationVelocity& s, double c, double gammadot, double p, const Material& m,
                            double& f, double& df) {
  f = 1.0, df = 0.0;
  if (!s.inertial_dependence || s.n_I == 0.0) return;
  if (!(p > 0.0) || !(gammadot > 0.0)) {  // free surface / no shear: the clamp's end
    f = std::pow((p > 0.0 ? SegregationVelocity::I_min : SegregationVelocity::I_max) / SegregationVelocity::I_ref, -s.n_I);
    return;
  }
  const double I = gammadot * m.d_bar(c) / std::sqrt(p / m.rho_p(c));
  const double Ic = std::clamp(I, SegregationVelocity::I_min, SegregationVelocity::I_max);
  f = std::pow(Ic / SegregationVelocity::I_ref, -s.n_I);
  if (Ic != I) return;
  // dI/dc = I (d_bar'/d_bar + rho_p'/(2 rho_p))
  const double dI = I * ((m.d_large() - m.d_small) / m.d_bar(c) + 0.5 * (m.rho_large() - m.rho_small) / m.rho_p(c));
  df = -s.n_I * f * dI / I;
}

double SegregationVelocity::w_s(double c, double gammadot, double p, const Material& m) const {
  double fi, dfi;
  inertial_factor(*this, c, gammadot, p, m, fi, dfi);
  return gammadot * length_scale(length, c, m) * S(c, m) * weakening(*this, c, p, m) * fi;
}

double SegregationVelocity::dws_dc(double c, double gammadot, double p, const Material& m) const {
  // Analytic derivative of the product gammadot l(c) S(c) f_p(c).
  const double l = length_scale(length, c, m);
  const double dl = length == SegregationLength::d_small ? 0.0 : m.d_large() - m.d_small;
  const double s = S(c, m);
  const double ds = dS_dc(c, m);
  double f = 1.0, df = 0.0;
  if (pressure_weakening) {
    const double p_ref = C_p * m.rho_p(c) * m.gravity * m.d_bar(c);
    const double dp_ref = C_p * m.gravity *
                          ((m.rho_large() - m.rho_small) * m.d_bar(c) + m.rho_p(c) * (m.d_large() - m.d_small));
    f = 1.0 / (1.0 + p / p_ref);
    df = f * f * p * dp_ref / (p_ref * p_ref);
  }
  double fi, dfi;
  inertial_factor(*this, c, gammadot, p, m, fi, dfi);
  return gammadot * ((dl * s * f + l * ds * f + l * s * df) * fi + l * s * f * dfi);
}

const char* to_string(SegregationLaw law) {
  switch (law) {
    case SegregationLaw::fan: return "fan";
    case SegregationLaw::duan: return "duan";
    case SegregationLaw::asymmetric: return "asymmetric";
  }
  return "?";
}
const char* to_string(SegregationLength len) { return len == SegregationLength::d_small ? "d_small" : "d_bar"; }

}  // namespace granrt::continuum
