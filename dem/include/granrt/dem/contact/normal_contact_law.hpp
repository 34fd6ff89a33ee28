// Linear spring-dashpot normal contact law (model.md §2):
//   F_n = k_n delta - gamma_n v_n          [N], along n (from the second particle to the first)
// delta > 0 the overlap (m), v_n = (v_i - v_j) . n the normal relative velocity (m/s,
// negative while approaching), k_n in N/m, gamma_n in kg/s (absolute damping, as LAMMPS
// `pair_style granular ... hooke k_n gamma_n ... damping velocity`). F_n is not clipped
// at zero: the tail of the contact is slightly attractive, which is what makes the
// restitution exactly e and the contact last exactly t_c (see pair_coefficients.hpp).
// Written over a lane type L (scalar_lane.hpp): double, or eight contacts at once.
#ifndef GRANRT_CONTACT_LAW_PASS
#error "part of the contact law: include granrt/dem/contact/contact_law.hpp"
#endif

struct NormalContactLaw {
  template <class L>
  static GRANRT_CONTACT_INLINE L force(L k_n, L gamma_n, L delta, L v_n) {
    return k_n * delta - gamma_n * v_n;
  }
  /// Elastic energy stored in the normal spring (J).
  static inline double energy(double k_n, double delta) { return 0.5 * k_n * delta * delta; }
};

