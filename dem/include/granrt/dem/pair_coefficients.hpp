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
//
// Hertz normal law with Tsuji damping (contact/hertz_normal_law.hpp; LAMMPS `hertz k_n eta ...
// damping tsuji`), F_n = k_n a delta - eta sqrt(m_eff k_n a) v_n, a = sqrt(r_eff delta):
// its contact time depends on the impact speed, t_c ∝ v^{-1/5} (tsuji_damping.hpp), so t_c is
// given at a reference speed v_ref (dem.contact.reference_speed). With the pair's nominal m_eff
// and r_eff = R_i R_j / (R_i + R_j) (base: a small grain of nominal size), and the scaled
// collision's tau_c(eta) and x_max(eta):
//   eta = tsuji_eta(e)                                  (restitution e at every speed)
//   K = m_eff (tau_c / t_c)^{5/2} v_ref^{-1/2},  k_n = K / sqrt(r_eff)   [Pa]
// or k_n given (dem.stiffness = "explicit", k_n in Pa). The tangential spring of the reference
// collision: k_t = kt_over_kn k_n a_ref, the secant normal stiffness at that collision's
// largest overlap delta_ref = x_max (m_eff / K)^{2/5} v_ref^{4/5} (a_ref = sqrt(r_eff delta_ref));
// the tangential damping is tangential_damping times each contact's normal damping.
// Collisions slower than v_ref last longer than t_c, faster ones shorter: at dt = t_c / 50 every
// collision up to v_ref has at least 50 steps. The floor and the shear lid use the base pair's
// k_n with r_eff = R (a flat partner): stiffer, a contact time 2^{-1/5} = 0.87 of the base pair's.
// Base–base pairs never interact (both frozen).
#include <array>

#include "granrt/dem/contact/contact_model.hpp"
#include "granrt/dem/species.hpp"

namespace granrt::dem {

struct PairCoefficient {
  double k_n = 0;      ///< N/m (hooke); Pa (hertz)
  double gamma_n = 0;  ///< kg/s (hooke); the Tsuji constant eta, dimensionless (hertz)
  double k_t = 0;      ///< N/m
  double gamma_t = 0;  ///< kg/s (hooke); x_gamma_t (hertz: the fraction of each contact's normal damping)
  double mu = 0;       ///< Coulomb friction coefficient
  double m_eff = 0;    ///< nominal effective mass used (kg), for reporting
  double x_gamma_t = 0;  ///< tangential over normal damping (LAMMPS x_gamma_t)
  /// hertz: LAMMPS's `damping tsuji` input e' whose polynomial gives gamma_n
  /// (tsuji_damping.hpp; NaN if none does)
  double tsuji_input = 0;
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
  /// Hertz with Tsuji damping (header): k_n from t_c at reference_speed, or, if k_n_explicit > 0,
  /// that k_n (Pa) for every pair.
  static PairCoefficients hertz(const std::array<SpeciesProperties, kNumSpecies>& species, double t_c,
                                double k_n_explicit, double restitution, double reference_speed, double mu,
                                double kt_over_kn, double tangential_damping);

  /// The contact law these coefficients are for (the normal sub-model is set by the factory).
  const contact::ContactModel& model() const { return model_; }
  void set_tangential_model(contact::TangentialModel t) { model_.tangential = t; }

  const PairCoefficient& operator()(int a, int b) const { return table_[a * kNumSpecies + b]; }
  PairCoefficient& operator()(int a, int b) { return table_[a * kNumSpecies + b]; }
  const PairCoefficient* data() const { return table_.data(); }

  /// Largest sqrt(k_n / m_eff) over interacting pairs, using the smallest masses of the
  /// polydisperse distributions (rad/s): velocity Verlet is stable for omega dt < 2.
  /// hertz: k_n is the tangent stiffness 3/2 k_n sqrt(r_eff delta) at delta = max_overlap (m,
  /// the overlap at which the run aborts), with the largest radii (the floor: r_eff = R).
  double max_angular_frequency(const std::array<SpeciesProperties, kNumSpecies>& species,
                               double max_overlap = 0) const;

 private:
  std::array<PairCoefficient, kNumSpecies * kNumSpecies> table_{};
  contact::ContactModel model_{};
};

/// Nominal effective mass of a pair (base = infinite mass).
double effective_mass(const std::array<SpeciesProperties, kNumSpecies>& species, int a, int b);

}  // namespace granrt::dem
