#pragma once
// The transverse flow on the staggered grid and the derived fields the rest of the
// model needs (cell-centred velocity for transport/plots, vorticity, streamfunction).
//
//   u_c(i,j)   = (u(i,j) + u(i+1,j)) / 2,   w_c(i,j) = (w(i,j) + w(i,j+1)) / 2
//   omega(i,j) = du/dz - dw/dx at vertices (second order; at a wall du/dz uses the wall
//                value u = 0 for no_slip, and the mirror value for free_slip, where omega = 0)
//   psi(i,j)   : u = dpsi/dz, w = -dpsi/dx, psi = 0 on the bottom wall,
//                psi(i,j+1) = psi(i,j) + u(i,j) dz (exact discrete integral of u; -dpsi/dx = w
//                then holds to round-off because the discrete divergence of (u, w) vanishes).
//                psi on the top wall equals the net horizontal flux Q = int u dz (the same for
//                every x); psi is periodic in x only if Q = 0.
#include <vector>

#include "granrt/continuum/stokes/staggered_grid.hpp"

namespace granrt::continuum {

struct StokesFlow {
  StaggeredGrid grid;
  std::vector<double> u;  ///< x-faces, grid.x_faces()
  std::vector<double> w;  ///< z-faces, grid.z_faces() (zero at j = 0 and j = nz)
  std::vector<double> p;  ///< cell centres, grid.cells(); dynamic pressure, mean zero

  /// u and w interpolated to cell centres (each of size grid.cells()).
  void centre_velocity(std::vector<double>& u_centre, std::vector<double>& w_centre) const;
  /// Vorticity du/dz - dw/dx at vertices (grid.vertices()); needs the wall conditions.
  std::vector<double> vorticity(WallBc bottom, WallBc top) const;
  /// Streamfunction at vertices (grid.vertices()), zero on the bottom wall.
  std::vector<double> streamfunction() const;
  /// Largest |u| over x-faces and |w| over z-faces.
  double max_speed() const;
  /// Root-mean-square speed over cell centres (centre-interpolated velocity).
  double rms_speed() const;
};

/// The flow on one rank's x-slab of a distributed solve: u, w, p of the own columns
/// [first, first + columns), index (i - first) + columns j (w: nz + 1 rows, zero on the walls).
struct SlabStokesFlow {
  int first = 0, columns = 0;
  std::vector<double> u, w, p;
};

}  // namespace granrt::continuum
