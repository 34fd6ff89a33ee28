#pragma once
// The staggered (MAC) grid of the transverse x–z plane and the wall conditions.
//
// Domain [0, W] x [0, H], periodic in x, walls at z = 0 (bottom) and z = H (top);
// nx x nz uniform cells of size dx = W/nx, dz = H/nz. Unknowns live where the
// discrete divergence and gradient are exact adjoints of each other:
//   pressure p, viscosity eta, buoyancy   at cell centres  ((i+1/2)dx, (j+1/2)dz), i<nx, j<nz
//   u (x-velocity)                        at x-faces       ( i dx,     (j+1/2)dz), i<nx, j<nz
//   w (z-velocity)                        at z-faces       ((i+1/2)dx,  j dz),     i<nx, j<=nz
//   shear stress, vorticity, streamfunction at vertices    ( i dx,      j dz),     i<nx, j<=nz
// Every field is a flat std::vector, x fastest: index = j*nx + i. Periodicity means
// face/vertex i = nx is face/vertex 0; w at j = 0 and j = nz is zero (impermeable walls).
#include <cstddef>
#include <string>

#include "granrt/diagnostics/field.hpp"

namespace granrt::continuum {

/// Tangential condition at a wall; the normal velocity w is zero at both walls always.
enum class WallBc {
  no_slip,    ///< u = 0 on the wall
  free_slip,  ///< shear stress eta (du/dz + dw/dx) = 0 on the wall
};

/// "no_slip" | "free_slip" -> WallBc (throws granrt::InputError naming `key` otherwise).
WallBc parse_wall_bc(const std::string& text, const std::string& key = "wall_bc");
const char* to_string(WallBc bc);

struct StaggeredGrid {
  int nx = 0;           ///< cells along x (periodic)
  int nz = 0;           ///< cells along z
  double width = 1.0;   ///< W
  double height = 1.0;  ///< H

  double dx() const { return width / nx; }
  double dz() const { return height / nz; }
  std::size_t cells() const { return static_cast<std::size_t>(nx) * nz; }
  std::size_t x_faces() const { return cells(); }
  std::size_t z_faces() const { return static_cast<std::size_t>(nx) * (nz + 1); }
  std::size_t vertices() const { return z_faces(); }

  /// Periodic wrap of an x index into [0, nx).
  int wrap(int i) const { return ((i % nx) + nx) % nx; }
  std::size_t cell(int i, int j) const { return static_cast<std::size_t>(j) * nx + wrap(i); }
  std::size_t x_face(int i, int j) const { return cell(i, j); }
  std::size_t z_face(int i, int j) const { return static_cast<std::size_t>(j) * nx + wrap(i); }
  std::size_t vertex(int i, int j) const { return z_face(i, j); }

  double x_centre(int i) const { return (i + 0.5) * dx(); }
  double z_centre(int j) const { return (j + 0.5) * dz(); }
  double x_node(int i) const { return i * dx(); }
  double z_node(int j) const { return j * dz(); }

  /// Throws granrt::InputError unless nx >= 4, nz >= 4 (smallest grid the stencils and the
  /// top-stress extrapolation make sense on) and W, H > 0.
  void validate() const;
};

/// The staggered grid whose cells are those of a diagnostics grid (same cell indexing i + nx k, so a
/// diag::Field's values are directly a cell-centre array of this grid).
inline StaggeredGrid staggered_grid(const diag::Grid& g) { return StaggeredGrid{g.nx, g.nz, g.W, g.H}; }

}  // namespace granrt::continuum
