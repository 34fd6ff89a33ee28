#pragma once
// Velocity Verlet for translation and rotation of spheres (moving particles only; the
// base never moves):
//   v <- v + (dt/2) F / m,   w <- w + (dt/2) T / I,   x <- x + dt v      (kick_drift)
//   forces and torques at the new positions (with the half-step velocities)
//   v <- v + (dt/2) F / m,   w <- w + (dt/2) T / I                      (kick)
// The same splitting as LAMMPS fix nve/sphere. Orientation is not tracked (spheres).
#include "granrt/dem/particles.hpp"

namespace granrt::dem {

struct DriftResult {
  double max_displacement2 = 0;  ///< max |x - x0|^2 since the last list build (m^2)
  bool finite = true;            ///< every position and velocity finite
  double min_z = 0;              ///< lowest moving-particle centre (m)
  double max_z = 0;              ///< highest moving-particle centre (m)
};

struct VelocityVerlet {
  static DriftResult kick_drift(Particles& p, double dt, int threads);
  static void kick(Particles& p, double dt, int threads);
};

}  // namespace granrt::dem
