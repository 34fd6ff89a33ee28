// Derived fields of the staggered transverse flow (see stokes/stokes_flow.hpp for the formulas).
#include "granrt/continuum/stokes/stokes_flow.hpp"

#include <algorithm>
#include <cmath>

namespace granrt::continuum {

void StokesFlow::centre_velocity(std::vector<double>& u_centre, std::vector<double>& w_centre) const {
  const auto& g = grid;
  u_centre.assign(g.cells(), 0.0);
  w_centre.assign(g.cells(), 0.0);
  for (int j = 0; j < g.nz; ++j)
    for (int i = 0; i < g.nx; ++i) {
      u_centre[g.cell(i, j)] = 0.5 * (u[g.x_face(i, j)] + u[g.x_face(i + 1, j)]);
      w_centre[g.cell(i, j)] = 0.5 * (w[g.z_face(i, j)] + w[g.z_face(i, j + 1)]);
    }
}

std::vector<double> StokesFlow::vorticity(WallBc bottom, WallBc top) const {
  const auto& g = grid;
  const double dx = g.dx(), dz = g.dz();
  std::vector<double> omega(g.vertices(), 0.0);
  for (int j = 0; j <= g.nz; ++j)
    for (int i = 0; i < g.nx; ++i) {
      double du_dz = 0.0;
      if (j == 0) {
        // no slip: u = 0 at the wall, half a cell below the first u; free slip: du/dz = 0.
        du_dz = bottom == WallBc::no_slip ? 2.0 * u[g.x_face(i, 0)] / dz : 0.0;
      } else if (j == g.nz) {
        du_dz = top == WallBc::no_slip ? -2.0 * u[g.x_face(i, g.nz - 1)] / dz : 0.0;
      } else {
        du_dz = (u[g.x_face(i, j)] - u[g.x_face(i, j - 1)]) / dz;
      }
      const double dw_dx = (w[g.z_face(i, j)] - w[g.z_face(i - 1, j)]) / dx;
      omega[g.vertex(i, j)] = du_dz - dw_dx;
    }
  return omega;
}

std::vector<double> StokesFlow::streamfunction() const {
  const auto& g = grid;
  std::vector<double> psi(g.vertices(), 0.0);
  for (int j = 0; j < g.nz; ++j)
    for (int i = 0; i < g.nx; ++i) psi[g.vertex(i, j + 1)] = psi[g.vertex(i, j)] + u[g.x_face(i, j)] * g.dz();
  return psi;
}

double StokesFlow::max_speed() const {
  double m = 0.0;
  for (double v : u) m = std::max(m, std::abs(v));
  for (double v : w) m = std::max(m, std::abs(v));
  return m;
}

double StokesFlow::rms_speed() const {
  std::vector<double> uc, wc;
  centre_velocity(uc, wc);
  double s = 0.0;
  for (std::size_t k = 0; k < uc.size(); ++k) s += uc[k] * uc[k] + wc[k] * wc[k];
  return uc.empty() ? 0.0 : std::sqrt(s / static_cast<double>(uc.size()));
}

}  // namespace granrt::continuum
