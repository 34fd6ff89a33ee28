// Face velocities on the MAC layout (see transport/face_velocity.hpp).
#include "granrt/continuum/transport/face_velocity.hpp"

#include <algorithm>
#include <cmath>

namespace granrt::continuum {

double FaceVelocity::max_divergence() const {
  const int nx = grid.nx, nz = grid.nz;
  double m = 0.0;
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nx; ++i) {
      const int ip = i == nx - 1 ? 0 : i + 1;
      const double div = (U(ip, k) - U(i, k)) / grid.dx() + (Wz(i, k + 1) - Wz(i, k)) / grid.dz();
      m = std::max(m, std::fabs(div));
    }
  return m;
}

double FaceVelocity::max_speed() const {
  double m = 0.0;
  for (double x : u) m = std::max(m, std::fabs(x));
  for (double x : w) m = std::max(m, std::fabs(x));
  return m;
}

FaceVelocity FaceVelocity::from_streamfunction(const diag::Grid& g, const std::function<double(double, double)>& psi) {
  FaceVelocity f(g);
  const double dx = g.dx(), dz = g.dz();
  // Corner (i, k) at (i dx, k dz): u on x-face (i, k) = (psi(i, k+1) - psi(i, k)) / dz,
  // w on z-face (i, k) = -(psi(i+1, k) - psi(i, k)) / dx. Telescoping makes the
  // discrete divergence vanish identically; periodicity uses psi at i = nx -> i = 0.
  std::vector<double> corner(static_cast<size_t>(g.nx) * (g.nz + 1));
  for (int k = 0; k <= g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) corner[i + static_cast<size_t>(g.nx) * k] = psi(i * dx, k * dz);
  auto P = [&](int i, int k) { return corner[(i % g.nx) + static_cast<size_t>(g.nx) * k]; };
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) f.U(i, k) = (P(i, k + 1) - P(i, k)) / dz;
  for (int k = 0; k <= g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) f.Wz(i, k) = (k == 0 || k == g.nz) ? 0.0 : -(P(i + 1, k) - P(i, k)) / dx;
  return f;
}

}  // namespace granrt::continuum
