#pragma once
// The resolved DEM parameters in SI units, read from a granrt::Case (model.md §2).
//
// Coordinates: y downslope (flow), x across the slope, z normal to the bed; the box is
// periodic in x (width W) and y (length L), open at the top. The rough base has its
// particle centres on the plane z = 0, where the flat floor also sits. Gravity during
// the run is g (0, sin theta, -cos theta); during settling it is g (0, 0, -1).
#include <array>
#include <cstdint>
#include <string>

#include "granrt/dem/pair_coefficients.hpp"
#include "granrt/dem/species.hpp"
#include "granrt/mixture.hpp"

namespace granrt {
class Case;
}

namespace granrt::dem {

struct DemParameters {
  // Materials
  Mixture mixture;  ///< the two species' nominal diameters and densities, the slope (granrt/mixture.hpp)
  std::array<SpeciesProperties, kNumSpecies> species{};  ///< small, large, base (= small); from `mixture`
  double restitution = 0.87;
  double friction = 0.7;
  PairCoefficients coefficients;

  // Box and gravity
  double W = 0, L = 0, H = 0;  ///< m
  double theta = 0;            ///< slope angle (rad)
  double gravity = 9.81;       ///< m/s^2

  // Time stepping
  double contact_time = 1e-4;  ///< s
  double dt = 2e-6;            ///< s

  // Neighbour search and threading
  double skin = 0;               ///< m
  long long sort_interval = 0;   ///< steps (0 = never)
  int threads = 0;               ///< 0 = all available
  /// Below this many moving particles per thread the engine runs on one thread (fork/join
  /// and barrier costs exceed the work; results do not depend on the thread count anyway).
  std::size_t min_particles_per_thread = 1000;
  /// The engine has one force path, the fixed-order (thread-count independent) one, so
  /// results are deterministic either way; the flag is kept for a future non-fixed-order
  /// fast path and for the bit-identical checkpoint/restart contract (docs/reliability.md).
  bool deterministic = true;

  // Base, floor and guards
  double base_compacity = 0.57;
  bool rough_base = true;        ///< build the frozen monolayer
  bool floor = true;             ///< flat frictional floor at z = 0 (moving particles only)
  double max_overlap = 0;        ///< m: abort above
  double escape_height = 0;      ///< m above the base: flagged above

  // Plane-shear cell (shear_lid.hpp): instead of the chute, a rough lid at imposed normal
  // pressure moves along y at wall_speed above the settled grains; no gravity during the run.
  bool shear_cell = false;
  double shear_pressure = 1000;      ///< Pa
  double shear_inertial_number = 0.1;  ///< target I of the wall speed (nominal, before wall slip)
  double lid_compacity = 0.7;        ///< areal compacity of the lid monolayer
  /// U = I sqrt(P / rho_bar) H / d_bar with the initial composition's d_bar, rho_bar (m/s).
  double shear_wall_speed() const;

  // Preparation
  std::string initial_kind = "homogeneous";  ///< or "two_layer"
  double large_fraction = 0.5;   ///< solid-volume fraction of large particles
  double interface_height = 0.5; ///< two_layer: fraction of H
  double placement_fraction = 0.3;
  double solid_fraction = 0.58;
  double settle_ke_threshold = 1e-9;  ///< J per particle
  double settle_max_time = 20;        ///< s
  std::uint64_t seed = 1;

  /// Every key from the case, coefficients computed; throws InputError on an unusable
  /// combination (box too small, dt above the stability limit unless allowed, ...).
  static DemParameters from_case(const Case& c);

  /// Check internal consistency (box against the largest particle plus skin, dt stability).
  /// Throws InputError with a message naming the quantities.
  void validate(bool allow_unstable_dt = false) const;

  /// Largest contact cutoff of any pair: 2 r_max + skin (m).
  double max_cutoff() const;
  /// Largest particle radius of any species, polydispersity included (m).
  double max_radius() const;
};

}  // namespace granrt::dem
