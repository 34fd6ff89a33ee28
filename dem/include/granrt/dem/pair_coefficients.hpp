#pragma once
// Contact coefficients per species pair (model.md §2).
//
// Linear spring-dashpot normal law F_n = k_n delta - gamma_n v_n and Cundall–Strack
// tangential spring k_t with damping gamma_t. From a contact time t_c and a
// restitution e at the pair's nominal effective mass m_eff = m_i m_j / (m_i + m_j)
// (base = infinite mass, so m_eff = the moving particle's mass):
//   k_n = m_eff (pi^2 + ln^2 e) / t_c^2     [N/m]
//   gamma_n = -2 m_eff ln e / t_c           [kg/s]
// which make the damped oscillator m_eff delta'' + gamma_n delta' + k_n delta = 0 last
// exactly t_c (damped frequency pi / t_c) and return the speed ratio e.
//   k_t = kt_over_kn k_n,  gamma_t = tangential_damping gamma_n.
// Base–base pairs never interact (both frozen).
#include <array>

#include "granrt/dem/species.hpp"

namespace granrt::dem {

struct PairCoefficient {
  double k_n = 0;      ///< N/m
  double gamma_n = 0;  ///< kg/s
  double k_t = 0;      ///< N/m
  double gamma_t = 0;  ///< kg/s
  double mu = 0;       ///< Coulomb friction coefficient
  double m_eff = 0;    ///< nominal effective mass used (kg), for reporting
};

class PairCoefficients {
 public:
  /// Every pair from t_c and e at nominal masses.
  static PairCoefficients from_contact_time(const std::array<SpeciesProperties, kNumSpecies>& species, double t_c,
                                            double restitution, double mu, double kt_over_kn,
                                            double tangential_damping);
  /// The same k_n and gamma_n for every pair.
  static PairCoefficients explicit_values(const std::array<SpeciesProperties, kNumSpecies>& species, double k_n,
                                          double gamma_n, double mu, double kt_over_kn, double tangential_damping);

  const PairCoefficient& operator()(int a, int b) const { return table_[a * kNumSpecies + b]; }
  PairCoefficient& operator()(int a, int b) { return table_[a * kNumSpecies + b]; }
  const PairCoefficient* data() const { return table_.data(); }

  /// Largest sqrt(k_n / m_eff) over interacting pairs, using the smallest masses of the
  /// polydisperse distributions (rad/s): velocity Verlet is stable for omega dt < 2.
  double max_angular_frequency(const std::array<SpeciesProperties, kNumSpecies>& species) const;

 private:
  std::array<PairCoefficient, kNumSpecies * kNumSpecies> table_{};
};

/// Nominal effective mass of a pair (base = infinite mass).
double effective_mass(const std::array<SpeciesProperties, kNumSpecies>& species, int a, int b);

}  // namespace granrt::dem
