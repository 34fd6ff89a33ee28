#pragma once
// Structure-of-arrays particle store. Moving particles occupy [0, n_moving), the
// frozen base particles [n_moving, size()): loops over moving particles need no
// branch, and a pair (i < j) with i frozen is a base–base pair (never interacts).
//
// Units: positions m (x, y wrapped into the periodic box at each neighbour-list
// rebuild; image_x/image_y count the wraps, so x + image_x W is the unwrapped
// position), velocities m/s, angular velocities rad/s, forces N, torques N m,
// masses kg, moments of inertia kg m^2 (solid sphere I = 2/5 m r^2).
#include <cstdint>
#include <vector>

#include "granrt/dem/species.hpp"

namespace granrt::dem {

struct Particles {
  std::vector<double> x, y, z;
  std::vector<double> vx, vy, vz;
  std::vector<double> wx, wy, wz;      ///< angular velocity
  std::vector<double> fx, fy, fz;      ///< force at the current positions
  std::vector<double> tx, ty, tz;      ///< torque
  std::vector<double> radius, mass, inv_mass, inv_inertia;
  std::vector<double> x0, y0, z0;      ///< positions at the last neighbour-list build
  std::vector<double> hwx, hwy, hwz;   ///< tangential spring of the contact with the flat floor
  std::vector<std::int32_t> image_x, image_y;
  std::vector<std::int64_t> id;        ///< permanent identity (survives sorting)
  std::vector<std::int8_t> species;
  std::size_t n_moving = 0;

  std::size_t size() const { return x.size(); }

  /// Insert a particle (at the end of the moving range, or at the end for the base).
  /// The mass and inertia follow from the radius and density; base particles get
  /// inv_mass = inv_inertia = 0. Returns the index.
  std::size_t add(std::int8_t species_code, double radius, double density, double px, double py, double pz,
                  std::int64_t id);

  /// Reorder the moving particles: new index k holds old index order[k] (all fields).
  void permute_moving(const std::vector<std::size_t>& order);

  /// Remove the base particles (the range [n_moving, size())).
  void remove_base();

  /// Remove all particles.
  void clear();
};

}  // namespace granrt::dem
