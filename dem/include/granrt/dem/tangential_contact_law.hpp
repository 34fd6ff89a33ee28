#pragma once
// Cundall–Strack tangential law with history and a Coulomb limit (model.md §2):
//   xi <- xi projected onto the contact plane, rescaled to its previous length
//   xi <- xi + v_t dt                               (spring, m)
//   F_t = -k_t xi - gamma_t v_t                     (N)
//   |F_t| > mu |F_n|  ->  F_t <- mu |F_n| F_t / |F_t|,  xi <- -(F_t + gamma_t v_t) / k_t
// (slip resets the spring to the Coulomb limit). v_t is the tangential relative velocity
// of the contact point, k_t in N/m, gamma_t in kg/s. Same sequence as LAMMPS
// `tangential linear_history` so that both engines agree to round-off.
#include <cmath>

namespace granrt::dem {

struct TangentialContactLaw {
  /// Update the spring (if `update`) and return the tangential force in f[3].
  /// n: unit normal; vt: tangential relative velocity; xi: spring (in/out).
  template <bool update>
  static inline void apply(const double n[3], const double vt[3], double xi[3], double dt, double k_t, double inv_k_t,
                           double gamma_t, double f_crit, double f[3]) {
    if constexpr (update) {
      const double old2 = xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2];
      const double xn = xi[0] * n[0] + xi[1] * n[1] + xi[2] * n[2];
      xi[0] -= xn * n[0];
      xi[1] -= xn * n[1];
      xi[2] -= xn * n[2];
      const double new2 = xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2];
      const double s = new2 > 0.0 ? std::sqrt(old2 / new2) : 0.0;
      xi[0] = xi[0] * s + vt[0] * dt;
      xi[1] = xi[1] * s + vt[1] * dt;
      xi[2] = xi[2] * s + vt[2] * dt;
    }
    f[0] = -k_t * xi[0] - gamma_t * vt[0];
    f[1] = -k_t * xi[1] - gamma_t * vt[1];
    f[2] = -k_t * xi[2] - gamma_t * vt[2];
    const double f2 = f[0] * f[0] + f[1] * f[1] + f[2] * f[2];
    if (f2 > f_crit * f_crit) {
      const double scale = f_crit / std::sqrt(f2);
      f[0] *= scale;
      f[1] *= scale;
      f[2] *= scale;
      if constexpr (update) {
        xi[0] = -(f[0] + gamma_t * vt[0]) * inv_k_t;
        xi[1] = -(f[1] + gamma_t * vt[1]) * inv_k_t;
        xi[2] = -(f[2] + gamma_t * vt[2]) * inv_k_t;
      }
    }
  }
  /// Elastic energy stored in the tangential spring (J).
  static inline double energy(double k_t, const double xi[3]) {
    return 0.5 * k_t * (xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2]);
  }
};

}  // namespace granrt::dem
