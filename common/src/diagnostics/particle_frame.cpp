// Particle-frame diagnostics shared by the DEM and LAMMPS imports.
#include "granrt/diagnostics/particle_frame.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "granrt/diagnostics/coarse_grain.hpp"
#include "granrt/diagnostics/free_surface.hpp"
#include "granrt/diagnostics/profiles.hpp"
#include "granrt/diagnostics/segregation.hpp"

namespace granrt::diag {

FrameDiagnostics analyze_frame(const ParticleFrame& f, const Grid& grid, double H_nominal, double sigma) {
  const size_t n = f.x.size();
  if (f.y.size() != n || f.z.size() != n || f.vx.size() != n || f.vy.size() != n || f.vz.size() != n ||
      f.radius.size() != n || f.species.size() != n)
    throw std::invalid_argument("analyze_frame: particle arrays differ in length");
  FrameDiagnostics d;
  std::vector<double> z, vol;
  std::vector<bool> large;
  std::vector<ParticleSample> all, lg, mx, my, mz, mass;
  double sum_m = 0, sum_mv = 0;
  for (size_t p = 0; p < n; ++p) {
    if (f.species[p] != 0 && f.species[p] != 1) continue;  // base particles are not part of the flow
    const double V = 4.0 / 3.0 * std::numbers::pi * f.radius[p] * f.radius[p] * f.radius[p];
    const double m = V * (f.species[p] == 1 ? f.density_large : f.density_small);
    z.push_back(f.z[p]);
    vol.push_back(V);
    large.push_back(f.species[p] == 1);
    all.push_back({f.x[p], f.z[p], V});
    if (f.species[p] == 1) lg.push_back({f.x[p], f.z[p], V});
    mass.push_back({f.x[p], f.z[p], m});
    mx.push_back({f.x[p], f.z[p], m * f.vx[p]});
    my.push_back({f.x[p], f.z[p], m * f.vy[p]});
    mz.push_back({f.x[p], f.z[p], m * f.vz[p]});
    sum_m += m;
    sum_mv += m * f.vy[p];
    d.kinetic_energy += 0.5 * m * (f.vx[p] * f.vx[p] + f.vy[p] * f.vy[p] + f.vz[p] * f.vz[p]);
  }
  d.n_flowing = static_cast<long>(z.size());
  d.si = segregation_index(z, vol, large, H_nominal);
  d.mean_downslope_speed = sum_m > 0 ? sum_mv / sum_m : 0.0;
  d.phi = coarse_grain(grid, all, sigma, f.L);
  const Field lf = coarse_grain(grid, lg, sigma, f.L);
  const Field mf = coarse_grain(grid, mass, sigma, f.L);
  const Field px = coarse_grain(grid, mx, sigma, f.L), py = coarse_grain(grid, my, sigma, f.L),
              pz = coarse_grain(grid, mz, sigma, f.L);
  d.c = Field(grid);
  d.u = Field(grid);
  d.v = Field(grid);
  d.w = Field(grid);
  // Cells with almost no solid (above the surface): c and velocities undefined -> 0, and
  // excluded from the velocity statistics.
  const double phi_min = 0.05;
  double s2 = 0, wsum = 0;
  for (size_t j = 0; j < grid.size(); ++j) {
    if (d.phi.v[j] > phi_min) {
      d.c.v[j] = std::clamp(lf.v[j] / d.phi.v[j], 0.0, 1.0);
      d.u.v[j] = px.v[j] / mf.v[j];
      d.v.v[j] = py.v[j] / mf.v[j];
      d.w.v[j] = pz.v[j] / mf.v[j];
      const double q = d.u.v[j] * d.u.v[j] + d.w.v[j] * d.w.v[j];
      s2 += d.phi.v[j] * q;
      wsum += d.phi.v[j];
      d.max_transverse_speed = std::max(d.max_transverse_speed, std::sqrt(q));
    }
  }
  d.vrms = wsum > 0 ? std::sqrt(s2 / wsum) : 0.0;
  d.rho_star = reduced_density(d.c, d.phi, f.density_small > 0 ? f.density_large / f.density_small : 1.0);
  d.c_bar = depth_average(d.c, &d.phi);
  d.lateral_rms = lateral_rms(d.c_bar);
  d.surface_height = free_surface_height(d.phi, H_nominal);
  return d;
}

}  // namespace granrt::diag
