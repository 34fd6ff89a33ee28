#pragma once
// The two grain species and the slope, as the continuum closures need them.
//
//   d_l = R_d d,  rho_l = R_rho rho_s                       (m, kg/m^3)
//   d_bar(c)  = c d_l + (1 - c) d                           (m)   mixture diameter
//   rho_p(c)  = c rho_l + (1 - c) rho_s                     (kg/m^3) intrinsic (grain) density
//
// c is the volume fraction of large grains among the solids (0 <= c <= 1).
// rho_p is the solid-volume-weighted grain density: the "rho_p" of the inertial
// number I = gammadot d_bar / sqrt(p / rho_p) (model.md §4).
namespace granrt {
class Case;
}

namespace granrt::continuum {

struct Material {
  double d_small = 6e-3;      ///< m
  double size_ratio = 2.0;    ///< R_d = d_l / d
  double rho_small = 1308.0;  ///< kg/m^3, grain (intrinsic) density of the small species
  double density_ratio = 1.5; ///< R_rho = rho_l / rho_s
  double gravity = 9.81;      ///< m/s^2, magnitude
  double theta = 0.0;         ///< rad, slope angle

  double d_large() const { return size_ratio * d_small; }
  double rho_large() const { return density_ratio * rho_small; }
  double d_bar(double c) const { return c * d_large() + (1.0 - c) * d_small; }
  double rho_p(double c) const { return c * rho_large() + (1.0 - c) * rho_small; }
  double g_normal() const;   ///< g cos(theta), m/s^2 (drives the lithostatic pressure)
  double g_downslope() const;///< g sin(theta), m/s^2

  /// From [material] and [geometry] of a resolved case (theta from geometry.theta_deg).
  static Material from_case(const Case& c);
};

}  // namespace granrt::continuum
