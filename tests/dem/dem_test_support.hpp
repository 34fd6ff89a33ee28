#pragma once
// Shared set-up for the DEM tests: the paper parameters (model.md §2) from the default
// case, with the base, floor and gravity switched off so that each test builds exactly
// the configuration it needs.
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>

#include "granrt/case.hpp"
#include "granrt/dem/engine.hpp"
#include "granrt/dem/parameters.hpp"
#include "granrt/diagnostics/particle_frame.hpp"

namespace granrt::dem::test {

inline constexpr double kD = 6e-3;  // d_small (m)

/// Paper parameters in a W x L box (in d), no base, no floor, single thread by default.
inline DemParameters paper_parameters(double W_d = 20, double L_d = 20) {
  Case c;
  c.set("geometry.W", W_d);
  c.set("geometry.L", L_d);
  c.set("dem.threads", 1LL);
  DemParameters p = DemParameters::from_case(c);
  p.rough_base = false;
  p.floor = false;
  return p;
}

/// Recompute the pair coefficients after changing e, mu, t_c or damping fractions.
inline void recompute_coefficients(DemParameters& p, double kt_over_kn = 2.0 / 7.0, double tangential_damping = 0.0) {
  p.coefficients = PairCoefficients::from_contact_time(p.species, p.contact_time, p.restitution, p.friction, kt_over_kn,
                                                       tangential_damping);
}

inline double nominal_radius(const DemParameters& p, Species s) { return 0.5 * p.species[s].diameter; }

/// SI and mean downslope speed of a particle frame by the shared diagnostics, on the field grid
/// granrt dem uses (height 1.25 H: room for the dilated flow), 8 x 8 cells (the LAMMPS checks).
struct Observables {
  double si, v;
};
inline Observables observe(const granrt::diag::ParticleFrame& f, const DemParameters& p) {
  granrt::diag::Grid g;
  g.W = p.W;
  g.H = 1.25 * p.H;
  g.nx = 8;
  g.nz = 8;
  const auto d = granrt::diag::analyze_frame(f, g, p.H, p.species[kSmall].diameter);
  return {d.si, d.mean_downslope_speed};
}

/// An executable of that name on PATH (the LAMMPS checks need `lmp`, and `mpirun` for 2 ranks).
inline bool on_path(const std::string& exe) {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::stringstream ss(path);
  for (std::string dir; std::getline(ss, dir, ':');) {
    const std::filesystem::path p = std::filesystem::path(dir.empty() ? "." : dir) / exe;
    if (access(p.c_str(), X_OK) == 0) return true;
  }
  return false;
}

}  // namespace granrt::dem::test
