#pragma once
// Run-time guards of the DEM (each throws granrt::RunError with particles, time and values):
//   overlap  — the largest overlap of any pair or floor contact above max_overlap
//              (default 5% of d_small): the contacts are too soft or dt too large;
//   finite   — a NaN or Inf in positions or velocities;
//   base     — a moving particle centre below the base plane z = 0 (fell through it).
// Particles higher than escape_height above the base are not an error: they are
// flagged (ids listed) so the driver can log them.
#include <cstdint>
#include <vector>

#include "granrt/dem/contact_forces.hpp"
#include "granrt/dem/neighbor_list.hpp"
#include "granrt/dem/particles.hpp"

namespace granrt::dem {

void check_overlap(const ForceStats& s, const Particles& p, const NeighborList& list, double limit, double d_small,
                   double t, long long step);
/// Called when the integrator saw a non-finite value: throws naming the first bad particle.
[[noreturn]] void report_non_finite(const Particles& p, double t, long long step);
void check_above_base(const Particles& p, double t, long long step);
/// Ids of moving particles with z > height (m).
std::vector<std::int64_t> particles_above(const Particles& p, double height);

}  // namespace granrt::dem
