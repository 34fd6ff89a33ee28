#pragma once
// Velocity Verlet for translation and rotation of spheres (moving particles only; the
// base never moves):
//   v <- v + (dt/2) F / m,   w <- w + (dt/2) T / I,   x <- x + dt v      (kick_drift_range)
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
  /// Opening half kick and drift of the moving particles [begin, end) (serial; for the
  /// caller's own parallel region: Engine::step runs it inside the force pass's region),
  /// preceded by the previous step's closing kick if `close_first` (the same two half kicks
  /// in the same order as kick() then the opening kick). Combine the parts with combine().
  static DriftResult kick_drift_range(Particles& p, double dt, std::size_t begin, std::size_t end,
                                      bool close_first = false);
  static DriftResult combine(const DriftResult& a, const DriftResult& b);
  static void kick(Particles& p, double dt, int threads);
  /// The closing half kick of one particle (h = dt/2).
  static inline void kick_one(double* v, double* w, const double* f, const double* t, double inv_mass,
                              double inv_inertia, double h) {
    const double a = h * inv_mass, b = h * inv_inertia;
    v[0] += a * f[0];
    v[1] += a * f[1];
    v[2] += a * f[2];
    w[0] += b * t[0];
    w[1] += b * t[1];
    w[2] += b * t[2];
  }
};

}  // namespace granrt::dem
