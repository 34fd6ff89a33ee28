// Viscous tangential law with a Coulomb limit and no memory, `linear_nohistory` (LAMMPS
// `pair_style granular ... tangential linear_nohistory x_gamma_t mu`, the classic
// `pair_style gran/hooke`):
//   F_t = -min(mu |F_n|, gamma_t |v_t|) v_t / |v_t|     (N; 0 when v_t = 0)
// v_t is the tangential relative velocity of the contact point, gamma_t in kg/s. The force
// depends on this instant's v_t only: there is no spring, so a contact at rest carries no
// tangential force (no static friction) and xi is neither read nor written (it stays zero).
// With gamma_t = 0 (dem.tangential_damping = 0) there is no tangential force at all, which is
// why the case refuses that combination (dem/src/parameters.cpp).
// Operation order as LAMMPS 29 Sep 2021 pair_granular.cpp.
// Written over a lane type L (scalar_lane.hpp): double, or eight contacts at once.
#ifndef GRANRT_CONTACT_LAW_PASS
#error "part of the contact law: include granrt/dem/contact/contact_law.hpp"
#endif

template <>
struct TangentialLaw<TangentialModel::kLinearNoHistory> {
  static constexpr bool kHasHistory = false;
  /// The Coulomb limit mu |F_n| of the tangential force (N).
  template <class L>
  static GRANRT_CONTACT_INLINE L coulomb_limit(L mu, L f_n) {
    return mu * abs(f_n);
  }
  /// The tangential force in f[3]; xi, dt, k_t and inv_k_t are not used (no spring).
  template <bool update, class L>
  static GRANRT_CONTACT_INLINE void apply(const L* /*n*/, const L vt[3], L* /*xi*/, L /*dt*/, L /*k_t*/,
                                          L /*inv_k_t*/, L gamma_t, L f_crit, L f[3]) {
    const L v = sqrt(vt[0] * vt[0] + vt[1] * vt[1] + vt[2] * vt[2]);
    const L viscous = gamma_t * v;
    // min(f_crit, gamma_t |v_t|) / |v_t|, and 0 for v_t = 0 (both sides evaluated: a lane never traps)
    const L per_speed = select(v > L(0.0), select(viscous > f_crit, f_crit, viscous) / v, L(0.0));
    const L minus = -per_speed;
    f[0] = minus * vt[0];
    f[1] = minus * vt[1];
    f[2] = minus * vt[2];
  }
  /// No spring, no stored energy.
  static inline double energy(double /*k_t*/, const double* /*xi*/) { return 0.0; }
};
using LinearNoHistoryTangentialLaw = TangentialLaw<TangentialModel::kLinearNoHistory>;
