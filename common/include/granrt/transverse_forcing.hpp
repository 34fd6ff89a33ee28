#pragma once
// Weak transverse body forcing used to measure the viscosity the transverse (Stokes) flow sees
// (docs/calibration.md, transverse viscosity; calibration/viscosity_fit.hpp):
//
//   a_x(z) = A sin(pi/2 min(z / H, 1))     (m/s^2; A = dem.transverse_forcing, H = geometry.H)
//
// zero at the base, largest at and above the free surface: with a no-slip base and a
// stress-free surface it is the fundamental mode of the transverse shear. The DEM applies it
// to every moving grain during the flow (dem/engine.cpp); the calibration inverts it.
#include <algorithm>
#include <cmath>
#include <numbers>

namespace granrt {

inline double transverse_forcing_acceleration(double A, double z, double H) {
  return A * std::sin(0.5 * std::numbers::pi * std::clamp(z / H, 0.0, 1.0));
}

}  // namespace granrt
