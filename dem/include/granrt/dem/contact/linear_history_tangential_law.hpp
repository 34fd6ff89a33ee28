// Cundall–Strack tangential law with history and a Coulomb limit, `linear_history` (model.md §2):
//   xi <- xi projected onto the contact plane, rescaled to its previous length
//   xi <- xi + v_t dt                               (spring, m)
//   F_t = -k_t xi - gamma_t v_t                     (N)
//   |F_t| > mu |F_n|  ->  F_t <- mu |F_n| F_t / |F_t|,  xi <- -(F_t + gamma_t v_t) / k_t
// (slip resets the spring to the Coulomb limit). v_t is the tangential relative velocity
// of the contact point, k_t in N/m, gamma_t in kg/s. Same sequence as LAMMPS
// `tangential linear_history` so that both engines agree to round-off.
// Written over a lane type L (scalar_lane.hpp): double, or eight contacts at once; the
// branches of the scalar law are selects, so every lane runs the same operations.
#ifndef GRANRT_CONTACT_LAW_PASS
#error "part of the contact law: include granrt/dem/contact/contact_law.hpp"
#endif

template <>
struct TangentialLaw<TangentialModel::kLinearHistory> {
  static constexpr bool kHasHistory = true;  // the spring xi is state (contact_history.hpp)
  /// The Coulomb limit mu |F_n| of the tangential force (N).
  template <class L>
  static GRANRT_CONTACT_INLINE L coulomb_limit(L mu, L f_n) {
    return mu * abs(f_n);
  }
  /// Update the spring (if `update`) and return the tangential force in f[3].
  /// n: unit normal; vt: tangential relative velocity; xi: spring (in/out);
  /// f_crit = mu |F_n|; inv_k_t = 1 / k_t (0 for k_t = 0).
  template <bool update, class L>
  static GRANRT_CONTACT_INLINE void apply(const L n[3], const L vt[3], L xi[3], L dt, L k_t, L inv_k_t, L gamma_t,
                                          L f_crit, L f[3]) {
    if constexpr (update) {
      const L old2 = xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2];
      const L xn = xi[0] * n[0] + xi[1] * n[1] + xi[2] * n[2];
      xi[0] = xi[0] - xn * n[0];
      xi[1] = xi[1] - xn * n[1];
      xi[2] = xi[2] - xn * n[2];
      const L new2 = xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2];
      // A spring with nothing left in the plane (or none yet) restarts from zero.
      const L s = select(new2 > L(0.0), sqrt(old2 / new2), L(0.0));
      xi[0] = xi[0] * s + vt[0] * dt;
      xi[1] = xi[1] * s + vt[1] * dt;
      xi[2] = xi[2] * s + vt[2] * dt;
    }
    const L minus_k_t = -k_t;
    f[0] = minus_k_t * xi[0] - gamma_t * vt[0];
    f[1] = minus_k_t * xi[1] - gamma_t * vt[1];
    f[2] = minus_k_t * xi[2] - gamma_t * vt[2];
    const L f2 = f[0] * f[0] + f[1] * f[1] + f[2] * f[2];
    const auto slip = f2 > f_crit * f_crit;
    if (any(slip)) {  // most contacts stick: skipped unless one of the lanes slips
      const L scale = f_crit / sqrt(f2);
      f[0] = select(slip, f[0] * scale, f[0]);
      f[1] = select(slip, f[1] * scale, f[1]);
      f[2] = select(slip, f[2] * scale, f[2]);
      if constexpr (update) {
        xi[0] = select(slip, -(f[0] + gamma_t * vt[0]) * inv_k_t, xi[0]);
        xi[1] = select(slip, -(f[1] + gamma_t * vt[1]) * inv_k_t, xi[1]);
        xi[2] = select(slip, -(f[2] + gamma_t * vt[2]) * inv_k_t, xi[2]);
      }
    }
  }
  /// Elastic energy stored in the tangential spring (J).
  static inline double energy(double k_t, const double xi[3]) {
    return 0.5 * k_t * (xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2]);
  }
};
using LinearHistoryTangentialLaw = TangentialLaw<TangentialModel::kLinearHistory>;

