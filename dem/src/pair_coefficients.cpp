// Pair coefficients from t_c and e with each pair's nominal effective mass:
//   k_n = m_eff (pi^2 + ln^2 e) / t_c^2 [N/m],  gamma_n = -2 m_eff ln e / t_c [kg/s],
//   m_eff = m_i m_j / (m_i + m_j), base infinite -> m_eff = m_moving;
// or, for hertz, from t_c at the reference speed (pair_coefficients.hpp, tsuji_damping.hpp).
#include "granrt/dem/pair_coefficients.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "granrt/dem/tsuji_damping.hpp"

namespace granrt::dem {

namespace {
bool interacting(int a, int b) { return !(a == kBase && b == kBase); }

double smallest_mass(const SpeciesProperties& s) {
  double d = s.diameter * (1.0 - s.polydispersity);
  return s.density * std::numbers::pi * d * d * d / 6.0;
}

// Nominal effective radius of a sphere pair (the base: small grains of nominal size).
double effective_radius(const std::array<SpeciesProperties, kNumSpecies>& species, int a, int b) {
  const double ra = 0.5 * species[a].diameter, rb = 0.5 * species[b].diameter;
  return ra * rb / (ra + rb);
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
      c.x_gamma_t = tangential_damping;
      c.mu = mu;
    }
  return pc;
}

PairCoefficients PairCoefficients::hertz(const std::array<SpeciesProperties, kNumSpecies>& species, double t_c,
                                         double k_n_explicit, double restitution, double reference_speed, double mu,
                                         double kt_over_kn, double tangential_damping) {
  PairCoefficients pc;
  pc.model_.normal = contact::NormalModel::kHertz;
  // eta: LAMMPS's polynomial at the input e' nearest the exact eta, so that both engines use
  // the same eta (it differs from the exact one by round-off); the exact one if no e' reaches it.
  const double eta_exact = tsuji_eta(restitution);
  const double e_lammps = lammps_tsuji_input(eta_exact);
  const bool representable =
      std::isfinite(e_lammps) && std::fabs(lammps_tsuji_eta(e_lammps) - eta_exact) <= 1e-12 * std::max(eta_exact, 1e-3);
  const double eta = representable ? lammps_tsuji_eta(e_lammps) : eta_exact;
  const TsujiCollision tau = tsuji_collision(eta);
  for (int a = 0; a < kNumSpecies; ++a)
    for (int b = 0; b < kNumSpecies; ++b) {
      PairCoefficient& c = pc(a, b);
      if (!interacting(a, b)) continue;
      c.m_eff = effective_mass(species, a, b);
      const double r_eff = effective_radius(species, a, b);
      c.k_n = k_n_explicit > 0 ? k_n_explicit
                               : c.m_eff * std::pow(tau.duration / t_c, 2.5) / std::sqrt(reference_speed) / std::sqrt(r_eff);
      const double K = c.k_n * std::sqrt(r_eff);
      const double time_scale = std::pow(c.m_eff / K, 0.4) * std::pow(reference_speed, -0.2);
      const double delta_ref = tau.max_overlap * reference_speed * time_scale;
      c.gamma_n = eta;
      c.k_t = kt_over_kn * c.k_n * std::sqrt(r_eff * delta_ref);
      c.gamma_t = tangential_damping;
      c.x_gamma_t = tangential_damping;
      c.tsuji_input = representable ? e_lammps : std::numeric_limits<double>::quiet_NaN();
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
      c.x_gamma_t = tangential_damping;
      c.mu = mu;
    }
  return pc;
}

double PairCoefficients::max_angular_frequency(const std::array<SpeciesProperties, kNumSpecies>& species,
                                               double max_overlap) const {
  const bool hertz = model_.normal == contact::NormalModel::kHertz;
  auto largest_radius = [&](int a) { return 0.5 * species[a].diameter * (1.0 + species[a].polydispersity); };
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
      double k_n = c.k_n;
      if (hertz) {  // tangent stiffness dF/d delta at the abort overlap; sphere-base pairs cover the floor (r_eff = R)
        const double r_eff = (a == kBase || b == kBase) ? largest_radius(a == kBase ? b : a)
                                                        : largest_radius(a) * largest_radius(b) /
                                                              (largest_radius(a) + largest_radius(b));
        k_n = 1.5 * c.k_n * std::sqrt(r_eff * max_overlap);
      }
      w = std::max({w, std::sqrt(k_n / m), std::sqrt(3.5 * c.k_t / m)});
    }
  return w;
}

}  // namespace granrt::dem
