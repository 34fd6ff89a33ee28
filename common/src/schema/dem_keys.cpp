// [dem]: the soft-sphere DEM (model.md §2).
#include "granrt/case_schema.hpp"

namespace granrt {
void add_dem_keys(Schema& s) {
  auto& tc = s.real("dem.contact_time", 1e-4, "s", "Binary contact duration t_c at nominal size (all pairs; hertz: at contact.reference_speed)", 0.0, 1.0);
  tc.min_inclusive = false;
  auto& dt = s.real("dem.dt_over_contact_time", 0.02, "-", "Time step as a fraction of t_c (0.02 = t_c/50)", 0.0, 1.0);
  dt.min_inclusive = false;
  s.choice("dem.stiffness", "from_contact_time", {"from_contact_time", "explicit"},
           "Pair coefficients from t_c and e with each pair's effective mass, or k_n and gamma_n given directly");
  auto& kn = s.real("dem.k_n", 7.32e4, "N/m",
                    "Normal stiffness for stiffness = \"explicit\" (every pair); for contact.normal = \"hertz\" in Pa, "
                    "the k_n of F_n = k_n sqrt(r_eff delta) delta (LAMMPS hertz)",
                    0.0, 1e12);
  kn.min_inclusive = false;
  s.real("dem.gamma_n", 0.206, "kg/s",
         "Normal damping for stiffness = \"explicit\" (every pair; hooke only: hertz damping follows from "
         "material.restitution)",
         0.0, 1e9);
  s.real("dem.kt_over_kn", 2.0 / 7.0, "-", "Tangential over normal stiffness", 0.0, 10.0);
  s.real("dem.tangential_damping", 0.0, "-", "Tangential damping as a fraction of gamma_n (0 = none)", 0.0, 10.0);
  s.real("dem.base_compacity", 0.57, "-", "Areal compacity of the rough base monolayer", 0.0, 0.9);
  s.real("dem.settle_ke_threshold", 1e-9, "J", "Settling ends when the kinetic energy per particle falls below this", 0.0, 1.0);
  s.integer("dem.threads", 0, "-", "OpenMP threads (0 = all cores)", 0, 1024);
  s.boolean("dem.deterministic", true, "Results independent of the thread count (fixed-order force sums)");
  s.real("dem.snapshot_interval", 0.0, "s", "Interval between particle snapshots (0 = at output_interval)", 0.0, 1e7);
  auto& cg = s.real("dem.coarse_grain_width", 1.0, "d_small", "Width of the Gaussian coarse-graining kernel", 0.0, 100.0);
  cg.min_inclusive = false;
  // Engine internals (neighbour search, guards, preparation).
  auto& sk = s.real("dem.skin", 0.25, "d_small", "Verlet-list skin: pairs closer than r_i + r_j + skin are listed", 0.0, 10.0);
  sk.min_inclusive = false;
  s.integer("dem.sort_interval", 2000, "steps",
            "Spatial re-sort of the particles in memory at the first list rebuild after this many steps (0 = never)", 0,
            1000000000LL);
  auto& mo = s.real("dem.max_overlap", 0.05, "d_small", "Abort the run when any overlap exceeds this", 0.0, 1.0);
  mo.min_inclusive = false;
  auto& eh = s.real("dem.escape_height", 3.0, "H", "Particles higher than this above the base are flagged as escaped", 0.0, 1e6);
  eh.min_inclusive = false;
  auto& pf = s.real("dem.placement_fraction", 0.3, "-", "Solid fraction of the random non-overlapping placement", 0.0, 0.45);
  pf.min_inclusive = false;
  auto& sf = s.real("dem.solid_fraction", 0.58, "-",
                    "Expected solid fraction of the settled bed: number of particles = solid_fraction W L H / volume", 0.0,
                    0.74);
  sf.min_inclusive = false;
  auto& sm = s.real("dem.settle_max_time", 20.0, "s", "Settling that has not reached settle_ke_threshold by then fails", 0.0,
                    1e6);
  sm.min_inclusive = false;
  // Calibration of the transverse viscosity (calibration/viscosity_fit.hpp).
  s.real("dem.transverse_forcing", 0.0, "m/s^2",
         "Amplitude A of a body acceleration across the slope during the flow, a_x = A sin(pi/2 min(z/H, 1)) (0 = none)",
         -10.0, 10.0);
  // Plane-shear cell for mu(I), phi(I, c) and kappa over decades of I (dem/shear_lid.hpp).
  s.choice("dem.cell", "chute", {"chute", "shear"},
           "chute: inclined layer under gravity (free surface); shear: no gravity, the settled grains are sheared "
           "between the rough base and a rough lid at imposed pressure moving along the flow (y)");
  auto& sp = s.real("dem.shear_pressure", 1000.0, "Pa", "cell = \"shear\": normal pressure imposed on the lid", 0.0, 1e7);
  sp.min_inclusive = false;
  auto& si = s.real("dem.shear_inertial_number", 0.1, "-",
                    "cell = \"shear\": target I of the lid speed U = I sqrt(P / rho_bar) H / d_bar (before wall slip)", 0.0,
                    2.0);
  si.min_inclusive = false;
  s.real("dem.lid_compacity", 0.7, "-", "cell = \"shear\": areal compacity of the lid monolayer (small grains)", 0.3, 0.85);
  s.boolean("dem.allow_unstable_dt", false, "Accept a time step above the Verlet stability limit of the stiffest pair");
  // The contact sub-models, named as LAMMPS pair granular's (dem/include/granrt/dem/contact/).
  s.choice("dem.contact.normal", "hooke", {"hooke", "hertz"},
           "Normal contact law: hooke = linear spring-dashpot F_n = k_n delta - gamma_n v_n; hertz = Hertz spring with "
           "Tsuji damping F_n = k_n a delta - eta sqrt(m_eff k_n a) v_n, a = sqrt(r_eff delta) (restitution independent of "
           "the impact speed, contact time ~ v^-1/5: contact_time holds at contact.reference_speed)");
  s.choice("dem.contact.tangential", "linear_history", {"linear_history", "linear_nohistory"},
           "Tangential contact law: linear_history = spring k_t with damping and Coulomb limit (Cundall-Strack); "
           "linear_nohistory = viscous gamma_t v_t capped at mu F_n, no spring (needs tangential_damping > 0)");
  auto& vr = s.real("dem.contact.reference_speed", 1.0, "m/s",
                    "contact.normal = \"hertz\": impact speed at which a binary collision at nominal size lasts "
                    "contact_time (slower ones last longer); also sets k_t = kt_over_kn times the secant normal "
                    "stiffness at that collision's largest overlap",
                    0.0, 1000.0);
  vr.min_inclusive = false;
}
}  // namespace granrt
