// Pair coefficients from t_c and e with each pair's nominal effective mass:
//   k_n = m_eff (pi^2 + ln^2 e) / t_c^2 [N/m],  gamma_n = -2 m_eff ln e / t_c [kg/s],
//   m_eff = m_i m_j / (m_i + m_j), base infinite -> m_eff = m_moving.
#include "granrt/dem/pair_coefficients.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace granrt::dem {

namespace {
bool interacting(int a, int b) { return !(a == kBase && b == kBase); }

double smallest_mass(const SpeciesProperties& s) {
  double d = s.diameter * (1.0 - s.polydispersity);
  return s.density * std::numbers::pi * d * d * d / 6.0;
}
}  // namespace

double effective_mass(const std::array<SpeciesProperties, kNumSpecies>& species, int a, int b) {
  if (a == kBase && b == kBase) return 0.0;
  if (a == kBase) return species[b].nominal_mass();
  if (b == kBase) return species[a].nominal_mass();
  const double ma = species[a].nominal_mass(), mb = species[b].nominal_mass();
  return ma * mb / (ma + mb);
}

PairCoefficients PairCoefficients::from_contact_time(const std::array<SpeciesProperties, kNumSpecies>& species,
                                                     double t_c, double restitution, double mu, double kt_over_kn,
                                                     double tangential_damping) {
  PairCoefficients pc;
  const double lne = std::log(restitution);
  const double pi2 = std::numbers::pi * std::numbers::pi;
  for (int a = 0; a < kNumSpecies; ++a)
    for (int b = 0; b < kNumSpecies; ++b) {
      PairCoefficient& c = pc(a, b);
      if (!interacting(a, b)) continue;
      c.m_eff = effective_mass(species, a, b);
      c.k_n = c.m_eff * (pi2 + lne * lne) / (t_c * t_c);
      c.gamma_n = -2.0 * c.m_eff * lne / t_c;
      c.k_t = kt_over_kn * c.k_n;
      c.gamma_t = tangential_damping * c.gamma_n;
      c.mu = mu;
    }
  return pc;
}

PairCoefficients PairCoefficients::explicit_values(const std::array<SpeciesProperties, kNumSpecies>& species,
                                                   double k_n, double gamma_n, double mu, double kt_over_kn,
                                                   double tangential_damping) {
  PairCoefficients pc;
  for (int a = 0; a < kNumSpecies; ++a)
    for (int b = 0; b < kNumSpecies; ++b) {
      PairCoefficient& c = pc(a, b);
      if (!interacting(a, b)) continue;
      c.m_eff = effective_mass(species, a, b);
      c.k_n = k_n;
      c.gamma_n = gamma_n;
      c.k_t = kt_over_kn * k_n;
      c.gamma_t = tangential_damping * gamma_n;
      c.mu = mu;
    }
  return pc;
}

double PairCoefficients::max_angular_frequency(const std::array<SpeciesProperties, kNumSpecies>& species) const {
  double w = 0;
  for (int a = 0; a < kNumSpecies; ++a)
    for (int b = 0; b < kNumSpecies; ++b) {
      if (!interacting(a, b)) continue;
      double m;
      if (a == kBase) m = smallest_mass(species[b]);
      else if (b == kBase) m = smallest_mass(species[a]);
      else {
        const double ma = smallest_mass(species[a]), mb = smallest_mass(species[b]);
        m = ma * mb / (ma + mb);
      }
      // Normal mode sqrt(k_n/m); the tangential mode with rolling has an effective mass
      // 2 m / 7 per sphere (1/m + r^2/I = 7/(2m)), i.e. sqrt(3.5 k_t / m).
      const PairCoefficient& c = (*this)(a, b);
      w = std::max({w, std::sqrt(c.k_n / m), std::sqrt(3.5 * c.k_t / m)});
    }
  return w;
}

}  // namespace granrt::dem
