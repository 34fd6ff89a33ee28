// Run-time guards: overlap limit (m), finiteness, particles below the base plane z = 0.
#include "granrt/dem/guards.hpp"

#include <cmath>
#include <sstream>

#include "granrt/errors.hpp"

namespace granrt::dem {

namespace {
const char* species_name(int s) { return s == kSmall ? "small" : s == kLarge ? "large" : "base"; }
}  // namespace

void check_overlap(const ForceStats& s, const Particles& p, const NeighborList& list, double limit, double d_small,
                   double t, long long step) {
  if (!(s.max_overlap > limit)) return;
  std::ostringstream m;
  m.precision(6);
  m << "dem: overlap " << s.max_overlap << " m = " << s.max_overlap / d_small << " d_small exceeds the limit "
    << limit / d_small << " d_small at t = " << t << " s (step " << step << ") between ";
  if (s.max_pair >= 0) {
    const int i = list.first()[s.max_pair], j = list.second()[s.max_pair];
    m << species_name(p.species[i]) << " particle " << p.id[i] << " and " << species_name(p.species[j]) << " particle "
      << p.id[j];
  } else {
    m << species_name(p.species[s.max_floor]) << " particle " << p.id[s.max_floor] << " and the floor";
  }
  m << " (contacts too soft for this flow, or dt too large)";
  throw RunError(m.str());
}

void report_non_finite(const Particles& p, double t, long long step) {
  for (std::size_t i = 0; i < p.n_moving; ++i) {
    const double a[] = {p.x[i], p.y[i], p.z[i], p.vx[i], p.vy[i], p.vz[i], p.wx[i], p.wy[i], p.wz[i]};
    for (double v : a)
      if (!std::isfinite(v)) {
        std::ostringstream m;
        m << "dem: non-finite position or velocity of particle " << p.id[i] << " at t = " << t << " s (step " << step
          << ")";
        throw RunError(m.str());
      }
  }
  throw RunError("dem: non-finite state at t = " + std::to_string(t) + " s");
}

void check_above_base(const Particles& p, double t, long long step) {
  for (std::size_t i = 0; i < p.n_moving; ++i)
    if (p.z[i] < 0.0) {
      std::ostringstream m;
      m << "dem: " << species_name(p.species[i]) << " particle " << p.id[i] << " is below the base (z = " << p.z[i]
        << " m) at t = " << t << " s (step " << step << ")";
      throw RunError(m.str());
    }
}

std::vector<std::int64_t> particles_above(const Particles& p, double height) {
  std::vector<std::int64_t> ids;
  for (std::size_t i = 0; i < p.n_moving; ++i)
    if (p.z[i] > height) ids.push_back(p.id[i]);
  return ids;
}

}  // namespace granrt::dem
