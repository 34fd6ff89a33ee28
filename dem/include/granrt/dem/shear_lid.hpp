#pragma once
// The moving rough lid of the plane-shear cell (`dem.cell = "shear"`), the standard DEM
// route to mu(I) and phi(I) over decades of I (GDR MiDi 2004; da Cruz et al. 2005):
//
//   lid (frozen monolayer of small grains, rigid)   moves at (0, U, w)      z = z_lid
//   grains, no gravity                               simple shear dv_y/dz
//   rough base (frozen, at rest) + flat floor                                z = 0
//
// The lid is driven along the flow direction y at the constant speed U and floats in z
// under the imposed normal pressure P: M dw/dt = F_z - P A, with F_z the contact force of
// the grains on the lid grains (A = W L, M = the lid grains' mass at the small-grain
// density). In steady shear the time-averaged F_z / A equals P, the stress is uniform
// (no gravity), and the core of the layer gives I = gammadot d / sqrt(P / rho_p) set by U.
//
// Integration: the lid's w follows the grains' velocity Verlet (half kick with the force of
// the last pass, drift, forces, half kick); its grains are moved rigidly by (U dt, w dt) and
// are part of the neighbour-list displacement criterion (a grain-lid pair can close by the
// grain's displacement plus the lid's).
//
// Ceiling: a lid monolayer has gaps (as the base, model.md §2), and a grain pushed into one
// could pass through. As the base's flat floor, a flat frictionless ceiling at the lid grains'
// centre plane, felt by the moving grains only (normal spring-dashpot of the grain-base pair),
// catches it; its reaction acts on the lid. Its contacts are rare and are not in the
// contact-moment stress (counted in ceiling_contacts).
#include <cstddef>

namespace granrt::dem {

struct Particles;
class NeighborList;
class ContactForces;
class PairCoefficients;

struct ShearLid {
  std::size_t begin = 0, end = 0;  ///< index range of the lid grains in the frozen range
  double speed = 0;                ///< U: imposed velocity along +y (m/s)
  double w = 0;                    ///< normal velocity (m/s)
  double force_z = 0;              ///< contact force of the grains on the lid, last force pass (N)
  double mass = 0;                 ///< kg
  double area = 0;                 ///< W L (m^2)
  double pressure = 0;             ///< imposed normal pressure P (Pa)
  double dy = 0, dz = 0;           ///< displacement since the last neighbour-list build (m)
  double impulse_z = 0;            ///< sum of force_z dt over the steps since t = 0 (N s)
  long long ceiling_contacts = 0;  ///< grains touching the ceiling at the last force pass

  bool active() const { return end > begin; }
  /// Half kick of w with the current force: dw = (F_z - P A) / M * dt_half.
  void kick(double dt_half) { w += (force_z - pressure * area) / mass * dt_half; }
  /// End of a step: the closing half kick, and the force's impulse accumulated (the
  /// interval mean of the lid pressure is the impulse difference over dt A).
  void close_step(double dt) {
    kick(0.5 * dt);
    impulse_z += force_z * dt;
  }
  /// Move the lid grains rigidly by (0, U dt, w dt); their velocity is set to (0, U, w).
  void drift(Particles& p, double dt);
  /// Rigid displacement since the last list build (m).
  double displacement() const;
  /// At a list build: wrap the lid grains into the periodic length L and reset dy, dz.
  void on_rebuild(Particles& p, double L);
  /// z of the lid grains' centre plane (m).
  double height(const Particles& p) const;
  /// Measured normal stress on the lid, F_z / A (Pa).
  double measured_pressure() const { return area > 0 ? force_z / area : 0.0; }
};

/// The ceiling (above): adds its normal force to the moving grains' fz and returns the
/// reaction on the lid (N, +z); counts the grains touching it in lid.ceiling_contacts.
double apply_ceiling(ShearLid& lid, Particles& p, const PairCoefficients& coef);

/// Contact force (z) of the moving grains on the lid grains from the last force pass:
/// minus the pair forces (stored as the force on the first, moving particle) of every
/// listed pair whose second particle is a lid grain, summed in pair order (deterministic).
double lid_contact_force_z(const ShearLid& lid, const NeighborList& list, const ContactForces& forces);

}  // namespace granrt::dem
