#pragma once
// The bidisperse mixture: the two grain species and the slope they flow down. One model of it,
// built once from the case's [material] and [geometry] sections, for the DEM, the calibration,
// the continuum and the diagnostics (docs/model.md §4).
//
//   d_l = R_d d,  rho_l = R_rho rho_s                        (m, kg/m^3)
//   d_bar(c)     = c d_l + (1 - c) d                         (m)   mixture diameter
//   rho_p(c)     = c rho_l + (1 - c) rho_s                   (kg/m^3) grain (intrinsic) density
//   rho_bulk     = phi rho_p(c) = rho_s phi_s + rho_l phi_l  (kg/m^3) bulk density
//   rho*(c, phi) = phi (1 - c + R_rho c) = phi_s + R_rho phi_l    reduced bulk density rho_bulk / rho_s
//   v = pi d^3 / 6, m = rho v                                (m^3, kg) nominal grain volume and mass
//   I = gammadot d_bar / sqrt(p / rho_p)                     inertial number
//
// c is the volume fraction of large grains among the solids (0 <= c <= 1), phi the solid
// fraction, phi_s = phi (1 - c) and phi_l = phi c those of each species. rho_p is the
// solid-volume-weighted grain density: the "rho_p" of the inertial number.
namespace granrt {

class Case;

struct Mixture {
  double d_small = 6e-3;       ///< m
  double size_ratio = 2.0;     ///< R_d = d_l / d
  double rho_small = 1308.0;   ///< kg/m^3, grain (intrinsic) density of the small species
  double density_ratio = 1.5;  ///< R_rho = rho_l / rho_s
  double gravity = 9.81;       ///< m/s^2, magnitude
  double theta = 0.0;          ///< rad, slope angle

  double d_large() const { return size_ratio * d_small; }
  double rho_large() const { return density_ratio * rho_small; }
  double d_bar(double c) const { return c * d_large() + (1.0 - c) * d_small; }
  double rho_p(double c) const { return c * rho_large() + (1.0 - c) * rho_small; }
  /// rho_s phi_s + rho_l phi_l (kg/m^3) from the species' solid fractions.
  double bulk_density(double phi_small, double phi_large) const { return rho_small * phi_small + rho_large() * phi_large; }
  /// rho* = phi (1 - c + R_rho c) (-).
  double reduced_density(double c, double phi) const { return reduced_density(c, phi, density_ratio); }
  static double reduced_density(double c, double phi, double density_ratio) {
    return phi * (1.0 - c + density_ratio * c);
  }
  double grain_volume_small() const;  ///< pi d^3 / 6, m^3
  double grain_volume_large() const;  ///< pi d_l^3 / 6, m^3
  /// I = gammadot d_bar(c) / sqrt(p / rho_p(c)); 0 for p <= 0.
  double inertial_number(double gammadot, double p, double c) const;
  double g_normal() const;     ///< g cos(theta), m/s^2 (drives the lithostatic pressure)
  double g_downslope() const;  ///< g sin(theta), m/s^2

  /// From [material] and [geometry] of a resolved case (theta from geometry.theta_deg).
  static Mixture from_case(const Case& c);
};

}  // namespace granrt
