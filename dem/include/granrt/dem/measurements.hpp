#pragma once
// Measured quantities of the particle state (moving particles unless stated):
//   kinetic energy  E_k = sum 1/2 m |v|^2 + 1/2 I |w|^2                  (J)
//   elastic energy  E_e = sum over contacts 1/2 k_n delta^2 + 1/2 k_t |xi|^2 (J; pairs and floor)
//   momentum        P = sum m v                                         (kg m/s)
//   mean velocity   sum m v / sum m                                     (m/s)
//   contact moment  W_i = 1/2 sum_c l_c (x) F_c per particle (N m), l_c = r_i - r_j the
//                   branch vector, F_c the force on i; each particle of a pair gets half
//                   (floor contacts: l = (0, 0, z_i), all to i). Component (a, b) = l_a F_b,
//                   stored at 9 i + 3 a + b. The contact stress of a volume V is
//                   sum_i W_i / V, positive in compression.
// All sums run in index order (deterministic).
#include <array>
#include <vector>

#include "granrt/dem/contact_forces.hpp"
#include "granrt/dem/contact_history.hpp"
#include "granrt/dem/neighbor_list.hpp"
#include "granrt/dem/pair_coefficients.hpp"
#include "granrt/dem/particles.hpp"
#include "granrt/dem/periodic_box.hpp"

namespace granrt::dem {

double kinetic_energy(const Particles& p);
double translational_kinetic_energy(const Particles& p);
std::array<double, 3> momentum(const Particles& p);
std::array<double, 3> mean_velocity(const Particles& p);
double elastic_energy(const Particles& p, const NeighborList& list, const ContactHistory& hist, const PeriodicBox& box,
                      const PairCoefficients& coef, bool floor);
/// Per-particle contact moment W_i (9 per particle, all particles incl. base), from the
/// pair forces of the last force pass and the floor forces recomputed from the state.
std::vector<double> contact_moments(const Particles& p, const NeighborList& list, const ContactForces& forces,
                                    const PeriodicBox& box, bool floor);

}  // namespace granrt::dem
