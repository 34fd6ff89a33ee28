#pragma once
// Transverse (x-z) velocity on the faces of the cell-centred grid (MAC layout).
//
//   u(i, k): x-face i of row k, at x = i dx (left face of cell i), i = 0..nx-1,
//            periodic (face 0 = face nx), index i + nx k, size nx nz        (m/s)
//   w(i, k): z-face k of column i, at z = k dz, k = 0..nz, index i + nx k,
//            size nx (nz + 1); w = 0 at k = 0 and k = nz (impermeable walls) (m/s)
//
// Discrete divergence of cell (i, k):
//   (u(i+1,k) - u(i,k)) / dx + (w(i,k+1) - w(i,k)) / dz
// A velocity built from a stream function psi at the cell corners,
//   u = d psi / dz,  w = -d psi / dx   (differences of corner values),
// is divergence-free to round-off (from_streamfunction).
#include <functional>
#include <vector>

#include "granrt/diagnostics/field.hpp"

namespace granrt::continuum {

struct FaceVelocity {
  diag::Grid grid;
  std::vector<double> u;  ///< x-faces, size nx nz
  std::vector<double> w;  ///< z-faces, size nx (nz + 1)

  FaceVelocity() = default;
  explicit FaceVelocity(const diag::Grid& g) : grid(g), u(g.size(), 0.0), w(g.size() + g.nx, 0.0) {}
  double& U(int i, int k) { return u[static_cast<size_t>(i) + static_cast<size_t>(grid.nx) * k]; }
  double& Wz(int i, int k) { return w[static_cast<size_t>(i) + static_cast<size_t>(grid.nx) * k]; }
  double U(int i, int k) const { return u[static_cast<size_t>(i) + static_cast<size_t>(grid.nx) * k]; }
  double Wz(int i, int k) const { return w[static_cast<size_t>(i) + static_cast<size_t>(grid.nx) * k]; }

  /// max over cells of |discrete divergence| (1/s).
  double max_divergence() const;
  /// max |u|, max |w| (m/s).
  double max_speed() const;
  /// Exactly divergence-free field from a stream function psi(x, z) (m^2/s) sampled at cell
  /// corners; psi must be periodic in x and constant on z = 0 and z = H for w = 0 there.
  static FaceVelocity from_streamfunction(const diag::Grid& g, const std::function<double(double, double)>& psi);
};

}  // namespace granrt::continuum
