// Linear spring-dashpot normal contact law, `hooke` (model.md §2):
//   F_n = k_n delta - gamma_n v_n          [N], along n (from the second particle to the first)
// delta > 0 the overlap (m), v_n = (v_i - v_j) . n the normal relative velocity (m/s,
// negative while approaching), k_n in N/m, gamma_n in kg/s (absolute damping, as LAMMPS
// `pair_style granular ... hooke k_n gamma_n ... damping velocity`). F_n is not clipped
// at zero: the tail of the contact is slightly attractive, which is what makes the
// restitution exactly e and the contact last exactly t_c (see pair_coefficients.hpp).
// The tangential damping is the pair's constant gamma_t.
// Written over a lane type L (scalar_lane.hpp): double, or eight contacts at once.
#ifndef GRANRT_CONTACT_LAW_PASS
#error "part of the contact law: include granrt/dem/contact/contact_law.hpp"
#endif

template <>
struct NormalLaw<NormalModel::kHooke> {
  static constexpr bool kUsesPartners = false;  // r_eff, m_eff not read
  /// F_n (N); gamma_t receives the tangential damping of this contact (kg/s).
  template <class L>
  static GRANRT_CONTACT_INLINE L force(const ContactCoefficients<L>& k, const ContactPartners<L>&, L delta, L v_n,
                                       L& gamma_t) {
    gamma_t = k.gamma_t;
    return k.k_n * delta - k.gamma_n * v_n;
  }
  /// Elastic energy stored in the normal spring (J).
  static inline double energy(double k_n, double /*r_eff*/, double delta) { return 0.5 * k_n * delta * delta; }
};
using HookeNormalLaw = NormalLaw<NormalModel::kHooke>;
