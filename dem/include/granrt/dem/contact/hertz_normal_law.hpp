// Hertz normal contact law with Tsuji damping, `hertz` (LAMMPS `pair_style granular ...
// hertz k_n eta ... damping tsuji`):
//   a = sqrt(r_eff delta)                         contact radius (m)
//   F_n = k_n a delta - eta sqrt(m_eff k_n a) v_n  [N], along n
// k_n in Pa (N/m^2), eta dimensionless, r_eff and m_eff of this contact (contact_partners.hpp).
// The spring is K delta^{3/2} with K = k_n sqrt(r_eff), the damping coefficient
// eta sqrt(m_eff K) delta^{1/4} (Tsuji, Tanaka & Ishida 1992): in units of the impact speed
// v both scale alike, so the restitution depends on eta alone, not on v, while the contact
// lasts t_c ∝ (m_eff / K)^{2/5} v^{-1/5} (pair_coefficients.hpp: eta from e, k_n from t_c at
// the reference speed). Both terms vanish at delta = 0 (no jump at the start and end of a
// contact, unlike hooke's dashpot); near the end the damping term wins, so F_n is slightly
// attractive there, as in LAMMPS (no limit_damping).
// The tangential damping is x_gamma_t times this contact's normal damping coefficient
// (LAMMPS: damp_tangential = x_gamma_t damp_normal_prefactor); k.gamma_t holds x_gamma_t.
// Operation order as LAMMPS 29 Sep 2021 pair_granular.cpp, so both engines agree to round-off.
// Written over a lane type L (scalar_lane.hpp): double, or eight contacts at once.
#ifndef GRANRT_CONTACT_LAW_PASS
#error "part of the contact law: include granrt/dem/contact/contact_law.hpp"
#endif

template <>
struct NormalLaw<NormalModel::kHertz> {
  static constexpr bool kUsesPartners = true;
  /// F_n (N); gamma_t receives the tangential damping of this contact (kg/s).
  /// k.k_n in Pa, k.gamma_n = eta, k.gamma_t = x_gamma_t.
  template <class L>
  static GRANRT_CONTACT_INLINE L force(const ContactCoefficients<L>& k, const ContactPartners<L>& p, L delta, L v_n,
                                       L& gamma_t) {
    const L a = sqrt(delta * p.r_eff);
    const L k_a = k.k_n * a;  // secant stiffness F_elastic / delta (N/m)
    const L damping = k.gamma_n * sqrt(p.m_eff * k_a);
    gamma_t = k.gamma_t * damping;
    return k.k_n * delta * a - damping * v_n;
  }
  /// Elastic energy stored in the normal spring, the integral of K delta^{3/2} (J).
  static inline double energy(double k_n, double r_eff, double delta) {
    return 0.4 * k_n * std::sqrt(r_eff * delta) * delta * delta;
  }
};
using HertzNormalLaw = NormalLaw<NormalModel::kHertz>;
