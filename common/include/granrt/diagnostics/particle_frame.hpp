#pragma once
// Diagnostics of one particle frame (a DEM step, a LAMMPS dump, ...): the same
// reduction for granrt's DEM and for LAMMPS imports, so "the same case" is
// measured the same way by both engines.
//
//   SI from particle heights (solid-volume weighted), coarse-grained fields on
//   the x–z grid averaged over y (Gaussian kernel, mass-conserving):
//   phi, c, rho* = phi (1 - c + R_rho c), mass-weighted velocities u, v, w;
//   c_bar(x) depth average (solid-volume weighted), lateral rms A,
//   transverse-velocity statistics, mean downslope speed, and the free-surface height
//   h(x) from phi (free_surface.hpp).
#include <cstdint>
#include <vector>

#include "granrt/diagnostics/field.hpp"

namespace granrt::diag {

struct ParticleFrame {
  double t = 0;
  std::vector<double> x, y, z;     ///< m; z measured from the bed reference plane
  std::vector<double> vx, vy, vz;  ///< m/s; y is downslope
  std::vector<double> radius;      ///< m
  std::vector<int32_t> species;    ///< 0 small, 1 large, 2 base (frozen; ignored here)
  double density_small = 0;        ///< material densities, kg/m^3
  double density_large = 0;
  double L = 0;                    ///< box length along y, m (fields are y-averages)
};

struct FrameDiagnostics {
  double si = 0, lateral_rms = 0, vrms = 0, max_transverse_speed = 0, mean_downslope_speed = 0;
  double kinetic_energy = 0;  ///< J, flowing particles
  long n_flowing = 0;
  Field phi, c, rho_star, u, v, w;
  std::vector<double> c_bar;
  std::vector<double> surface_height;  ///< h(x), m (free_surface.hpp); empty when the grid does not hold the flow
};

/// `grid`: the x–z grid for the fields (its H may exceed the nominal depth to hold a dilated flow);
/// `H_nominal`: the flow depth used to normalise SI; `sigma`: kernel width (m).
FrameDiagnostics analyze_frame(const ParticleFrame& f, const Grid& grid, double H_nominal, double sigma);

}  // namespace granrt::diag
