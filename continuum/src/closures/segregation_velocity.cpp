// Segregation velocity laws (see closures/segregation_velocity.hpp).
//
//   w_s = gammadot l [S_size(c) f_p - S_dens(c) f_p^dens] f_I
//
// with f_p the pressure weakening (1 when off), f_p^dens = f_p, or 1 when only the size
// term is weakened, and f_I the inertial-number factor (1 when off).
#include "granrt/continuum/closures/segregation_velocity.hpp"

#include <algorithm>
#include <cmath>

#include "granrt/continuum/closures/material.hpp"

namespace granrt::continuum {

namespace {

struct Term {
  double v = 0, dv = 0;  // value and c-derivative
};

// The size term (lifts the large grains) and the density term (sinks them), each with its
// concentration dependence. ln R is passed in: w_s is evaluated at every face and RHS call.
Term size_term(const SegregationVelocity& s, double c, double lnRd) {
  switch (s.law) {
    case SegregationLaw::fan: return {s.C_size * lnRd, 0.0};
    case SegregationLaw::duan: return {(s.C_size + c * s.C_size_c) * lnRd, s.C_size_c * lnRd};
    case SegregationLaw::asymmetric: {
      const double v = s.C_size * lnRd * std::exp(s.beta_size * (c - 0.5));
      return {v, s.beta_size * v};
    }
  }
  return {};
}

Term density_term(const SegregationVelocity& s, double c, double lnRr) {
  switch (s.law) {
    case SegregationLaw::fan: return {s.C_dens * lnRr, 0.0};
    case SegregationLaw::duan: return {(s.C_dens + c * s.C_dens_c) * lnRr, s.C_dens_c * lnRr};
    case SegregationLaw::asymmetric: {
      const double v = s.C_dens * lnRr * std::exp(s.beta_dens * (c - 0.5));
      return {v, s.beta_dens * v};
    }
  }
  return {};
}

double length_scale(SegregationLength len, double c, const Material& m) {
  return len == SegregationLength::d_small ? m.d_small : m.d_bar(c);
}

// 1 / (1 + p / p_ref), p_ref = C_p rho_p(c) g d_bar(c), and its c-derivative at fixed p.
Term pressure_factor(const SegregationVelocity& s, double c, double p, const Material& m) {
  if (!s.pressure_weakening) return {1.0, 0.0};
  const double p_ref = s.C_p * m.rho_p(c) * m.gravity * m.d_bar(c);  // Pa
  const double dp_ref =
      s.C_p * m.gravity * ((m.rho_large() - m.rho_small) * m.d_bar(c) + m.rho_p(c) * (m.d_large() - m.d_small));
  const double f = 1.0 / (1.0 + p / p_ref);
  return {f, f * f * p * dp_ref / (p_ref * p_ref)};
}

// (I / I_ref)^(-n_I), I = gammadot d_bar(c) / sqrt(p / rho_p(c)) clamped, and its c-derivative
// at fixed gammadot and p.
Term inertial_factor(const SegregationVelocity& s, double c, double gammadot, double p, const Material& m) {
  using SV = SegregationVelocity;
  if (!s.inertial_dependence || s.n_I == 0.0) return {1.0, 0.0};
  if (!(p > 0.0) || !(gammadot > 0.0))  // free surface / no shear: the clamp's end
    return {std::pow((p > 0.0 ? SV::I_min : SV::I_max) / SV::I_ref, -s.n_I), 0.0};
  const double I = gammadot * m.d_bar(c) / std::sqrt(p / m.rho_p(c));
  const double Ic = std::clamp(I, SV::I_min, SV::I_max);
  const double f = std::pow(Ic / SV::I_ref, -s.n_I);
  if (Ic != I) return {f, 0.0};
  // dI/dc = I (d_bar'/d_bar + rho_p'/(2 rho_p))
  const double dlnI = (m.d_large() - m.d_small) / m.d_bar(c) + 0.5 * (m.rho_large() - m.rho_small) / m.rho_p(c);
  return {f, -s.n_I * f * dlnI};
}

}  // namespace

double SegregationVelocity::S(double c, const Material& m) const {
  return size_term(*this, c, std::log(m.size_ratio)).v - density_term(*this, c, std::log(m.density_ratio)).v;
}

double SegregationVelocity::dS_dc(double c, const Material& m) const {
  return size_term(*this, c, std::log(m.size_ratio)).dv - density_term(*this, c, std::log(m.density_ratio)).dv;
}

double SegregationVelocity::w_s(double c, double gammadot, double p, const Material& m) const {
  const double size = size_term(*this, c, std::log(m.size_ratio)).v;
  const double dens = density_term(*this, c, std::log(m.density_ratio)).v;
  double bracket = size - dens;
  if (pressure_weakening) {
    const double f = 1.0 / (1.0 + p / (C_p * m.rho_p(c) * m.gravity * m.d_bar(c)));
    bracket = weaken_size_only ? size * f - dens : bracket * f;
  }
  const double w = gammadot * length_scale(length, c, m) * bracket;
  return inertial_dependence ? w * inertial_factor(*this, c, gammadot, p, m).v : w;
}

double SegregationVelocity::dws_dc(double c, double gammadot, double p, const Material& m) const {
  // Analytic derivative of the product gammadot l(c) [S_size f_p - S_dens f_p^dens] f_I.
  const double l = length_scale(length, c, m);
  const double dl = length == SegregationLength::d_small ? 0.0 : m.d_large() - m.d_small;
  const Term a = size_term(*this, c, std::log(m.size_ratio)), b = density_term(*this, c, std::log(m.density_ratio));
  const Term fp = pressure_factor(*this, c, p, m);
  const Term fd = weaken_size_only ? Term{1.0, 0.0} : fp;
  const Term fi = inertial_factor(*this, c, gammadot, p, m);
  const double bracket = a.v * fp.v - b.v * fd.v;
  const double dbracket = a.dv * fp.v + a.v * fp.dv - b.dv * fd.v - b.v * fd.dv;
  return gammadot * ((dl * bracket + l * dbracket) * fi.v + l * bracket * fi.dv);
}

double SegregationVelocity::column_coefficient(const Material& m) const {
  return C_SI_rho == 0.0 ? C_SI : C_SI + C_SI_rho * std::log(m.density_ratio);
}

double SegregationVelocity::column_drift(double si_column, const Material& m) const {
  const double C = column_coefficient(m);
  if (C == 0.0) return 0.0;
  const double gap = std::max(1.0 - std::max(si_column, 0.0), kColumnGapMin);
  return C * std::sqrt(m.gravity * m.d_small) * std::log(gap);
}

double SegregationVelocity::dcolumn_drift_dsi(double si_column, const Material& m) const {
  const double C = column_coefficient(m);
  if (C == 0.0 || si_column < 0.0) return 0.0;
  const double gap = 1.0 - si_column;
  if (gap < kColumnGapMin) return 0.0;  // clamped
  return -C * std::sqrt(m.gravity * m.d_small) / gap;
}

double SegregationVelocity::wall_drift(double height_above_base, const Material& m) const {
  if (C_wall == 0.0) return 0.0;
  return C_wall * std::sqrt(m.gravity * m.d_small) * std::exp(-std::max(height_above_base, 0.0) / (l_wall * m.d_small));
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
