// Surface normal stress and dynamic topography of the flat-lid flow (see stokes/dynamic_topography.hpp).
#include "granrt/continuum/stokes/dynamic_topography.hpp"

#include <string>

#include "granrt/errors.hpp"

namespace granrt::continuum {

std::vector<double> top_normal_stress(const StokesFlow& flow, const std::vector<double>& eta) {
  const StaggeredGrid& g = flow.grid;
  if (eta.size() != g.cells() || flow.p.size() != g.cells() || flow.w.size() != g.z_faces())
    throw RunError("top_normal_stress: field sizes do not match the grid");
  auto sigma_zz = [&](int i, int j) {
    const double dw_dz = (flow.w[g.z_face(i, j + 1)] - flow.w[g.z_face(i, j)]) / g.dz();
    return -flow.p[g.cell(i, j)] + 2.0 * eta[g.cell(i, j)] * dw_dz;
  };
  std::vector<double> s(g.nx);
  for (int i = 0; i < g.nx; ++i) s[i] = 1.5 * sigma_zz(i, g.nz - 1) - 0.5 * sigma_zz(i, g.nz - 2);
  return s;
}

std::vector<double> dynamic_topography(const StokesFlow& flow, const std::vector<double>& eta, double rho_top,
                                       double g_cos_theta) {
  return topography_of_normal_stress(top_normal_stress(flow, eta), rho_top, g_cos_theta);
}

std::vector<double> topography_of_normal_stress(std::vector<double> h, double rho_top, double g_cos_theta) {
  const double load = rho_top * g_cos_theta;
  if (!(load > 0.0))
    throw RunError("dynamic_topography: rho_top * g cos(theta) = " + std::to_string(load) + " must be positive");
  double mean = 0.0;
  for (double v : h) mean += v;
  mean /= static_cast<double>(h.size());
  for (double& v : h) v = -(v - mean) / load;
  return h;
}

}  // namespace granrt::continuum
