// DemParameters from a resolved case: lengths to metres (geometry in d_small unless
// length_unit = "m"; DEM keys in d_small), slope to radians, pair coefficients from
// t_c and e (or explicit), dt = dt_over_contact_time t_c.
#include "granrt/dem/parameters.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "granrt/case.hpp"
#include "granrt/errors.hpp"

namespace granrt::dem {

DemParameters DemParameters::from_case(const Case& c) {
  DemParameters p;
  p.mixture = Mixture::from_case(c);
  const double d = p.mixture.d_small;
  const double poly = c.real("material.polydispersity");
  p.species[kSmall] = {d, p.mixture.rho_small, poly};
  p.species[kLarge] = {p.mixture.d_large(), p.mixture.rho_large(), poly};
  p.species[kBase] = p.species[kSmall];
  p.restitution = c.real("material.restitution");
  p.friction = c.real("material.friction");

  p.W = c.length_m("geometry.W");
  p.L = c.length_m("geometry.L");
  p.H = c.length_m("geometry.H");
  p.theta = p.mixture.theta;
  p.gravity = p.mixture.gravity;

  p.contact_time = c.real("dem.contact_time");
  p.dt = c.real("dem.dt_over_contact_time") * p.contact_time;
  const double kt_over_kn = c.real("dem.kt_over_kn");
  const double tdamp = c.real("dem.tangential_damping");
  const bool explicit_stiffness = c.str("dem.stiffness") == "explicit";
  // The contact sub-models (contact/contact_model.hpp); the schema has checked the names.
  const auto normal = contact::normal_model(c.str("dem.contact.normal"));
  const auto tangential = contact::tangential_model(c.str("dem.contact.tangential"));
  if (!normal) throw InputError("key 'dem.contact.normal' = \"" + c.str("dem.contact.normal") + "\" is not a normal contact law");
  if (!tangential)
    throw InputError("key 'dem.contact.tangential' = \"" + c.str("dem.contact.tangential") +
                     "\" is not a tangential contact law");
  if (*normal == contact::NormalModel::kHertz)
    p.coefficients = PairCoefficients::hertz(p.species, p.contact_time, explicit_stiffness ? c.real("dem.k_n") : 0.0,
                                             p.restitution, c.real("dem.contact.reference_speed"), p.friction,
                                             kt_over_kn, tdamp);
  else if (explicit_stiffness)
    p.coefficients = PairCoefficients::explicit_values(p.species, c.real("dem.k_n"), c.real("dem.gamma_n"), p.friction,
                                                       kt_over_kn, tdamp);
  else
    p.coefficients =
        PairCoefficients::from_contact_time(p.species, p.contact_time, p.restitution, p.friction, kt_over_kn, tdamp);
  // Without a spring the tangential force is the viscous one alone (linear_nohistory_tangential_law.hpp).
  if (*tangential == contact::TangentialModel::kLinearNoHistory && !(tdamp > 0))
    throw InputError("key 'dem.contact.tangential' = \"linear_nohistory\" with dem.tangential_damping = 0: no "
                     "tangential force at all (that law's friction is viscous); set dem.tangential_damping > 0");
  p.coefficients.set_tangential_model(*tangential);

  p.skin = c.real("dem.skin") * d;
  p.sort_interval = c.integer("dem.sort_interval");
  p.threads = static_cast<int>(c.integer("dem.threads"));
  p.deterministic = c.flag("dem.deterministic");
  p.base_compacity = c.real("dem.base_compacity");
  p.rough_base = p.base_compacity > 0;
  p.max_overlap = c.real("dem.max_overlap") * d;
  p.escape_height = c.real("dem.escape_height") * p.H;

  p.shear_cell = c.str("dem.cell") == "shear";
  p.shear_pressure = c.real("dem.shear_pressure");
  p.shear_inertial_number = c.real("dem.shear_inertial_number");
  p.lid_compacity = c.real("dem.lid_compacity");
  p.initial_kind = c.str("initial.kind");
  if (p.initial_kind == "fields")
    throw InputError("key 'initial.kind' = \"fields\": the DEM cannot start from a field snapshot (a continuum start; "
                     "the DEM restarts from its own checkpoints with --restart)");
  p.large_fraction = c.real("initial.large_fraction");
  p.interface_height = c.has("initial.interface_height") ? c.real("initial.interface_height") : 1.0 - p.large_fraction;
  p.placement_fraction = c.real("dem.placement_fraction");
  p.solid_fraction = c.real("dem.solid_fraction");
  p.settle_ke_threshold = c.real("dem.settle_ke_threshold");
  p.settle_max_time = c.real("dem.settle_max_time");
  p.seed = static_cast<std::uint64_t>(c.integer("initial.seed"));
  p.validate(c.flag("dem.allow_unstable_dt"));
  return p;
}

double DemParameters::max_radius() const {
  double r = 0;
  for (const auto& s : species) r = std::max(r, 0.5 * s.diameter * (1.0 + s.polydispersity));
  return r;
}

double DemParameters::shear_wall_speed() const {
  // Mixture means of the initial composition, as the layer statistics' "all" group.
  const double c = large_fraction;
  return shear_inertial_number * std::sqrt(shear_pressure / mixture.rho_p(c)) * H / mixture.d_bar(c);
}

double DemParameters::max_cutoff() const { return 2.0 * max_radius() + skin; }

void DemParameters::validate(bool allow_unstable_dt) const {
  for (int s = 0; s < kNumSpecies; ++s)
    if (!(species[s].diameter > 0) || !(species[s].density > 0))
      throw InputError("dem: species " + std::to_string(s) + " needs a positive diameter and density");
  const double cut = max_cutoff();
  if (W < 3.0 * cut || L < 3.0 * cut) {
    std::ostringstream m;
    m << "dem: box too small for the largest particle plus skin: W = " << W << " m and L = " << L
      << " m must both be at least 3 (2 r_max + skin) = " << 3.0 * cut << " m";
    throw InputError(m.str());
  }
  if (!(dt > 0)) throw InputError("dem: time step must be positive");
  const double omega = coefficients.max_angular_frequency(species, max_overlap);
  if (omega * dt >= 2.0 && !allow_unstable_dt) {
    std::ostringstream m;
    m << "dem: dt = " << dt << " s is above the velocity-Verlet stability limit 2/omega_max = " << 2.0 / omega
      << " s of the stiffest pair (set dem.allow_unstable_dt = true to force)";
    throw InputError(m.str());
  }
}

}  // namespace granrt::dem
