// Export of a granrt DEM case to a LAMMPS deck + data file (see lammps_export.hpp).
// SI units throughout; every real in the deck and data file has 17 significant digits.
#include "granrt/dem/lammps_export.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "granrt/atomic_file.hpp"
#include "granrt/case.hpp"
#include "granrt/dem/engine.hpp"
#include "granrt/dem/lammps_data.hpp"
#include "granrt/dem/preparation.hpp"
#include "granrt/errors.hpp"
#include "granrt/version.hpp"

namespace fs = std::filesystem;

namespace granrt::dem {

namespace {

class Text {
 public:
  template <class... A>
  void operator()(const char* fmt, A... args) {
    char buf[1024];
    std::snprintf(buf, sizeof buf, fmt, args...);
    s_ += buf;
  }
  void raw(const std::string& t) { s_ += t; }
  const std::string& str() const { return s_; }

 private:
  std::string s_;
};

long long steps_of(double t, double dt) { return std::max(0LL, static_cast<long long>(std::llround(t / dt))); }

/// The pair granular sub-model keywords of the case's contact law (contact/contact_model.hpp):
///   hooke k_n gamma_n | hertz k_n e'            (e': the tsuji input giving eta, tsuji_damping.hpp)
///   tangential linear_history k_t x_gamma_t mu | tangential linear_nohistory x_gamma_t mu
///   damping velocity (hooke: absolute gamma_n) | damping tsuji (hertz)
std::string granular_model(const PairCoefficient& q, const contact::ContactModel& m) {
  char buf[512];
  std::string s;
  if (m.normal == contact::NormalModel::kHertz) {
    if (!std::isfinite(q.tsuji_input))
      throw InputError("LAMMPS export: the hertz damping eta = " + std::to_string(q.gamma_n) +
                       " of key 'material.restitution' is below the range of LAMMPS's tsuji polynomial");
    std::snprintf(buf, sizeof buf, "hertz %.17g %.17g", q.k_n, q.tsuji_input);
  } else {
    std::snprintf(buf, sizeof buf, "hooke %.17g %.17g", q.k_n, q.gamma_n);
  }
  s = buf;
  if (m.tangential == contact::TangentialModel::kLinearNoHistory)
    std::snprintf(buf, sizeof buf, " tangential linear_nohistory %.17g %.17g", q.x_gamma_t, q.mu);
  else
    std::snprintf(buf, sizeof buf, " tangential linear_history %.17g %.17g %.17g", q.k_t, q.x_gamma_t, q.mu);
  s += buf;
  s += m.normal == contact::NormalModel::kHertz ? " damping tsuji" : " damping velocity";
  return s;
}

LammpsBox export_box(const Engine& e) {
  const DemParameters& p = e.parameters();
  const Particles& q = e.particles();
  double ztop = 0;
  for (std::size_t i = 0; i < q.n_moving; ++i) ztop = std::max(ztop, q.z[i]);
  LammpsBox b;
  b.xhi = p.W;
  b.yhi = p.L;
  b.zlo = -2.0 * p.max_radius();
  // Room above the bed; `boundary p p m` grows the box if a grain flies higher.
  b.zhi = std::max(ztop + 4.0 * p.max_radius(), 1.5 * p.H);
  return b;
}

}  // namespace

LammpsDeckOptions lammps_deck_options(const Case& c) {
  LammpsDeckOptions o;
  o.t_end = c.real("run.t_end");
  o.output_interval = c.real("run.output_interval");
  o.restart_interval = c.real("run.checkpoint_interval");
  o.skin = kLammpsSkinOverD * c.real("material.d_small");
  o.neighbor_style = kLammpsNeighborStyle;
  return o;
}

void write_lammps_deck(const Engine& e, const Case& c, const std::string& dir, const LammpsDeckOptions& o) {
  const DemParameters& p = e.parameters();
  if (o.neighbor_style != "bin" && o.neighbor_style != "multi")
    throw InputError("LAMMPS export: neighbour style '" + o.neighbor_style + "' is not bin or multi");
  if (!(o.t_end >= 0) || !(o.output_interval > 0 || !o.dumps))
    throw InputError("LAMMPS export: t_end must be >= 0 and output_interval > 0");
  const double dt = p.dt;
  const long long nsteps = steps_of(o.t_end, dt);
  const long long every = std::max(1LL, steps_of(o.output_interval, dt));
  const long long thermo = o.thermo_interval > 0 ? o.thermo_interval : every;
  const long long restart_every = o.restart_interval > 0 ? std::max(1LL, steps_of(o.restart_interval, dt)) : 0;
  const double skin = o.skin > 0 ? o.skin : kLammpsSkinOverD * p.species[kSmall].diameter;
  const bool settle = o.settle;
  // The flow's gravity: the engine's (a prepared engine), or the slope's (a placed engine,
  // settled by the deck first).
  const std::array<double, 3> g = settle ? slope_gravity(p.gravity, p.theta) : e.gravity();
  const double gmag = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  if (!(gmag > 0)) throw InputError("LAMMPS export: the engine has no gravity set (call prepare() first)");
  const LammpsBox box = export_box(e);
  const LammpsData data = lammps_data_of(e, box);

  // The pieces both decks carry (in.granrt and the continuation in.granrt.continue): a LAMMPS
  // restart file holds the particles, the pair history and the timestep, not the pair
  // coefficients, the neighbour settings, the fixes, variables or dumps.
  auto neighbour_lines = [&](Text& t) {
    t("neighbor %.17g %s\n", skin, o.neighbor_style.c_str());
    t("neigh_modify delay 0 every 1 check yes exclude type 3 3\n");
  };
  const contact::ContactModel& model = p.coefficients.model();
  auto pair_lines = [&](Text& t) {
    t("pair_style granular\n");
    for (int a = 0; a < kNumSpecies; ++a)
      for (int b = a; b < kNumSpecies; ++b) {
        // Base-base pairs are excluded from the neighbour list; LAMMPS still needs a
        // coefficient: the small-base one (never evaluated).
        const PairCoefficient& q = (a == kBase && b == kBase) ? p.coefficients(kSmall, kBase) : p.coefficients(a, b);
        t("pair_coeff %d %d %s%s\n", lammps_type(static_cast<std::int8_t>(a)), lammps_type(static_cast<std::int8_t>(b)),
          granular_model(q, model).c_str(), (a == kBase && b == kBase) ? "  # excluded" : "");
      }
  };
  auto floor_and_integration_lines = [&](Text& t) {
    if (p.floor) {
      t("# Flat frictional floor at the base's centre plane, felt by moving particles only.\n");
      t("fix floor_small small wall/gran granular %s zplane 0.0 NULL\n",
        granular_model(p.coefficients(kSmall, kBase), model).c_str());
      t("fix floor_large large wall/gran granular %s zplane 0.0 NULL\n",
        granular_model(p.coefficients(kLarge, kBase), model).c_str());
    }
    if (model.normal == contact::NormalModel::kHertz)  // Tsuji damping reads m_eff (contact/contact_partners.hpp)
      t("fix freeze_base base freeze  # base = infinite mass: pair granular takes m_eff = m_moving for base contacts\n");
    t("fix integrate flow nve/sphere  # the base is never integrated: frozen\n\n");
    t("thermo_style custom step time atoms ke cpu\nthermo_modify norm no\nthermo %lld\n", thermo);
  };
  auto tilted_gravity_line = [&](Text& t) {
    t("fix gravity flow gravity %.17g vector %.17g %.17g %.17g\n", gmag, g[0] / gmag, g[1] / gmag, g[2] / gmag);
  };
  // The outputs and restart files of the flow run; `first`: also dump the step it starts at.
  auto flow_output_lines = [&](Text& t, bool first) {
    if (o.dumps) {
      // The outputs of `granrt dem`: steps round(k T / dt), k = 1, 2, ..., and the last step (not
      // every round(T / dt) steps, which drifts from them and can miss t_end): the next output
      // after `step` is k = floor((step + 1/2) dt / T) + 1, capped at the last step.
      const double r = dt / o.output_interval;
      t("variable granrt_k equal \"round((floor((step + 0.5) * %.17g) + 1) / %.17g)\"\n", r, r);
      t("variable granrt_next equal \"(step < %lld) * (v_granrt_k - (v_granrt_k > %lld) * (v_granrt_k - %lld)) + "
        "(step >= %lld) * (step + 1000000000)\"\n",
        nsteps, nsteps, nsteps, nsteps);
      t("dump granrt all custom 1 dump.granrt.* id type radius x y z vx vy vz\n");
      t("dump_modify granrt format float %%.17g sort id first %s every v_granrt_next\n", first ? "yes" : "no");
    }
    if (o.dumps && o.profiles) {
      // Instantaneous layer profiles at every multiple of the output steps (= the dump steps when
      // T / dt is an integer), bins of d_small from the bed up to the box top at export.
      const double dz = p.species[kSmall].diameter;
      const int nbins = std::max(1, static_cast<int>(std::ceil(box.zhi / dz)));
      t("# Layer profiles per species every output: bins of %.6g m from z = 0 (%d bins), number density (1/m^3)\n", dz, nbins);
      t("# and mean velocity (m/s); grains above the top bin are left out (granrt analyze reads them).\n");
      for (const char* sp : {"small", "large"}) {
        t("compute granrt_layers_%s %s chunk/atom bin/1d z 0.0 %.17g bound z 0.0 %.17g discard yes units box\n", sp, sp, dz,
          nbins * dz);
        t("fix granrt_profiles_%s %s ave/chunk 1 1 %lld granrt_layers_%s density/number vx vy vz format \" %%.9g\" file profiles.%s.granrt%s\n",
          sp, sp, every, sp, sp, first ? "" : ".from$(step)");
      }
    }
    if (restart_every > 0) {
      t("# Restart files every %lld steps (run.checkpoint_interval), the newest two kept (a, b alternate);\n", restart_every);
      t("# continue with in.granrt.continue (granrt dem CASE --engine lammps --out DIR --restart DIR/restart.granrt.a|b).\n");
      t("restart %lld restart.granrt.a restart.granrt.b\n", restart_every);
    }
  };

  Text d;
  d("# granrt %s -> LAMMPS (29 Sep 2021, GRANULAR package): case '%s', seed %lld\n", granrt::kVersionString,
    c.name.c_str(), static_cast<long long>(p.seed));
  if (settle)
    d("# Exported: granrt's random placement at rest (no contacts, so no tangential springs); the deck\n"
      "# settles it as granrt's preparation does, then tilts gravity: t = 0.\n"
      "# %zu moving + %zu base particles.\n",
      e.n_moving(), e.n_base());
  else
    d("# Exported at granrt t = %.17g s (step %lld after tilting); %zu moving + %zu base particles.\n"
      "# Tangential springs start at zero (a data file carries no pair history).\n",
      e.time(), e.steps(), e.n_moving(), e.n_base());
  d("# Coordinates are granrt's: x across, y downslope, z normal to the bed (base centres at z = 0).\n");
  d("# Run from this directory: lmp -in in.granrt   or   mpirun -np 2 lmp -in in.granrt\n\n");
  d("units si\natom_style sphere\ndimension 3\nboundary p p m\nnewton on\n");
  d("processors * * 1  # the box is tall and mostly empty: decompose in x and y only\n");
  d("comm_modify vel yes  # granular pair forces need ghost velocities\n");
  d("read_data data.granrt\n\n");
  d("group flow type 1 2\ngroup small type 1\ngroup large type 2\ngroup base type 3\n\n");
  d("# Neighbour list: skin %.17g m (%.3g d), rebuilt when any particle moved more than skin/2\n", skin,
    skin / p.species[kSmall].diameter);
  neighbour_lines(d);
  d("\n");
  if (model.normal == contact::NormalModel::kHertz)
    d("# Hertz spring with Tsuji damping (restitution e = %.6g at every speed; LAMMPS's tsuji input is the e'\n"
      "# whose polynomial gives granrt's exact eta), t_c = %.6g s at nominal masses and the reference speed;\n",
      p.restitution, p.contact_time);
  else
    d("# Linear spring-dashpot (t_c = %.6g s, e = %.6g at nominal masses; absolute damping);\n", p.contact_time,
      p.restitution);
  d("# tangential: %s with Coulomb limit, per species pair (base = infinite mass).\n",
    model.tangential == contact::TangentialModel::kLinearNoHistory ? "viscous, no history" : "Cundall-Strack spring");
  pair_lines(d);
  d("\ntimestep %.17g\n", dt);
  floor_and_integration_lines(d);
  if (settle) {
    const long long check = Engine::kSettleCheckSteps, lo = e.settle_min_steps(), hi = e.settle_max_steps();
    d("# Settling, as granrt's preparation: untilted gravity on the moving particles (the base feels none),\n");
    d("# stopped at the first multiple of %lld steps from %lld on (the highest grain's free fall) where the\n", check, lo);
    d("# kinetic energy per moving particle (translation + rotation) is below %.17g J; at most %lld steps\n",
      p.settle_ke_threshold, hi);
    d("# (granrt fails beyond: compare the step count printed below).\n");
    d("fix gravity flow gravity %.17g vector 0 0 -1\n", gmag);
    d("compute settle_ket flow ke\ncompute settle_ker flow erotate/sphere\n");
    d("variable settled equal \"(step >= %lld) && ((c_settle_ket + c_settle_ker) / count(flow) < %.17g)\"\n", lo,
      p.settle_ke_threshold);
    d("fix settle all halt %lld v_settled == 1 error continue\n", check);
    d("run %lld\nunfix settle\nunfix gravity\n", hi);
    d("print \"granrt-settling-steps $(step)\"\n\n");
  }
  d("# Gravity tilted by theta = %.6g deg in the y-z plane; the base feels none.\n", p.theta * 180.0 / std::numbers::pi);
  tilted_gravity_line(d);
  d("reset_timestep 0  # t = 0: the instant granrt tilted gravity\n");
  flow_output_lines(d, true);
  if (o.trace_steps > 0) {
    d("# Per-step trace of the first %lld steps (cross-check)\n", o.trace_steps);
    d("variable trace_next equal \"step + 1 + (step >= %lld) * 1000000000\"\n", o.trace_steps);
    d("dump trace all custom 1 dump.trace id x y z vx vy vz fx fy fz omegax omegay omegaz tqx tqy tqz\n");
    d("dump_modify trace format float %%.17g sort id first yes every v_trace_next\n");
  }
  d("run %lld  # t_end = %.17g s\n", nsteps, o.t_end);

  // The continuation: the flow run from a restart file of it, to the same last step.
  Text r;
  r("# granrt %s -> LAMMPS: continuation of in.granrt (case '%s', seed %lld) from one of its restart files.\n",
    granrt::kVersionString, c.name.c_str(), static_cast<long long>(p.seed));
  r("# Run from this directory: lmp -in in.granrt.continue -var restart_file restart.granrt.a (or .b: the newer).\n");
  r("# The restart file holds the particles, the timestep and the pair springs (fix NEIGH_HISTORY); LAMMPS\n");
  r("# 29 Sep 2021 writes no state of fix wall/gran, so the springs of grains touching the floor restart at\n");
  r("# zero (docs/performance-dem.md: a kick of ~1e-5 m/s to those few grains).\n");
  r("variable restart_file index restart.granrt.a\n");
  r("read_restart ${restart_file}\n");
  r("comm_modify vel yes\n");
  neighbour_lines(r);
  pair_lines(r);
  floor_and_integration_lines(r);
  tilted_gravity_line(r);
  flow_output_lines(r, false);
  r("run %lld upto  # t_end = %.17g s\n", nsteps, o.t_end);

  fs::create_directories(dir);
  write_file_atomic((fs::path(dir) / "data.granrt").string(),
                    format_lammps_data(data, "granrt particles (atom_style sphere) for in.granrt"));
  write_file_atomic((fs::path(dir) / "in.granrt").string(), d.str());
  write_file_atomic((fs::path(dir) / "in.granrt.continue").string(), r.str());
  write_file_atomic((fs::path(dir) / "case.resolved.toml").string(), c.to_toml());
}

void export_lammps(const Case& c, const std::string& dir, bool force) {
  if (c.str("dem.cell") != "chute")
    throw InputError("--export-lammps: dem.cell = \"" + c.str("dem.cell") +
                     "\" is not exported (only chutes: the deck has no pressure-controlled moving lid)");
  if (c.real("dem.transverse_forcing") != 0)
    throw InputError("--export-lammps: dem.transverse_forcing = " + std::to_string(c.real("dem.transverse_forcing")) +
                     " is not exported (the deck has no z-dependent body force); export the case without it");
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw InputError("--export-lammps '" + dir + "' exists and is not a directory");
    if (!fs::is_empty(dir, ec) && !force)
      throw InputError("--export-lammps '" + dir + "' is not empty; refusing to overwrite it (use --force)");
  }
  // The placement at rest is exported; the deck settles and tilts it (header).
  Engine e(c);
  e.place();
  LammpsDeckOptions o = lammps_deck_options(c);
  o.settle = true;
  fs::create_directories(dir, ec);
  if (ec) throw InputError("--export-lammps '" + dir + "': cannot create directory: " + ec.message());
  // Stale LAMMPS output would be mixed into `granrt analyze DIR`.
  for (const auto& f : fs::directory_iterator(dir)) {
    const std::string n = f.path().filename().string();
    if (n.rfind("dump.granrt.", 0) == 0 || n.rfind("restart.granrt.", 0) == 0 ||
        n.rfind("profiles.", 0) == 0 || n == "dump.trace" || n == "log.lammps")
      fs::remove(f.path());
  }
  write_lammps_deck(e, c, dir, o);
}

}  // namespace granrt::dem
