#pragma once
// Linear spring-dashpot normal contact law (model.md §2):
//   F_n = k_n delta - gamma_n v_n          [N], along n (from the second particle to the first)
// delta > 0 the overlap (m), v_n = (v_i - v_j) . n the normal relative velocity (m/s,
// negative while approaching), k_n in N/m, gamma_n in kg/s (absolute damping, as LAMMPS
// `pair_style granular ... hooke k_n gamma_n ... damping velocity`). F_n is not clipped
// at zero: the tail of the contact is slightly attractive, which is what makes the
// restitution exactly e and the contact last exactly t_c (see pair_coefficients.hpp).
namespace granrt::dem {

struct NormalContactLaw {
  static inline double force(double k_n, double gamma_n, double delta, double v_n) {
    return k_n * delta - gamma_n * v_n;
  }
  /// Elastic energy stored in the normal spring (J).
  static inline double energy(double k_n, double delta) { return 0.5 * k_n * delta * delta; }
};

}  // namespace granrt::dem
