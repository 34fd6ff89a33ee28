// The DEM run driver (see dem_run.hpp for the numbered steps).
#include "granrt/dem/dem_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numbers>
#include <sstream>

#include "granrt/checkpoint.hpp"
#include "granrt/dem/engine.hpp"
#include "granrt/dem/engine_checkpoint.hpp"
#include "granrt/dem/layer_statistics.hpp"
#include "granrt/dem/parameters.hpp"
#include "granrt/dem/stress_field.hpp"
#include "granrt/diagnostics/particle_frame.hpp"
#include "granrt/diagnostics/spacetime.hpp"
#include "granrt/diagnostics/summary.hpp"
#include "granrt/errors.hpp"
#include "granrt/h5_file.hpp"
#include "granrt/run_directory.hpp"
#include "granrt/run_loop.hpp"
#include "granrt/run_output.hpp"

namespace granrt::dem {

const std::vector<std::string>& dem_timeseries_columns(bool shear_cell) {
  static const std::vector<std::string> cols = {
      "t",        "si",    "lateral_rms", "vrms",        "max_transverse_speed", "mean_downslope_speed",
      "kinetic_energy", "contacts", "max_overlap_over_d", "virial_zz_ratio", "escaped", "steps", "list_builds",
      "particle_steps_per_s", "wall_s"};
  static const std::vector<std::string> shear = [] {
    std::vector<std::string> c = cols;
    c.insert(c.end() - 2, {"lid_height", "lid_pressure"});
    return c;
  }();
  return shear_cell ? shear : cols;
}

namespace {

using Clock = std::chrono::steady_clock;

// Steps of the driver loop between interrupt, wall-checkpoint and progress checks.
constexpr long long kChunk = 500;

std::string fmt(double v, const char* f = "%.4g") {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

diag::Grid field_grid(const Case& c, const DemParameters& p) {
  const double d = p.species[kSmall].diameter;
  diag::Grid g;
  g.W = p.W;
  g.H = 1.25 * p.H;  // room for the dilated flow above the nominal depth (as lammps_import)
  g.nx = c.integer("diagnostics.field_nx") > 0 ? static_cast<int>(c.integer("diagnostics.field_nx"))
                                               : std::max(4, static_cast<int>(std::lround(g.W / d)));
  g.nz = c.integer("diagnostics.field_nz") > 0 ? static_cast<int>(c.integer("diagnostics.field_nz"))
                                               : std::max(4, static_cast<int>(std::lround(g.H / d)));
  return g;
}

ParticleSnapshot make_snapshot(const diag::ParticleFrame& f) {
  ParticleSnapshot s;
  const std::size_t n = f.x.size();
  s.position.resize(3 * n);
  s.velocity.resize(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    s.position[3 * i] = f.x[i];
    s.position[3 * i + 1] = f.y[i];
    s.position[3 * i + 2] = f.z[i];
    s.velocity[3 * i] = f.vx[i];
    s.velocity[3 * i + 1] = f.vy[i];
    s.velocity[3 * i + 2] = f.vz[i];
  }
  s.radius = f.radius;
  s.species = f.species;
  return s;
}

struct Counts {
  std::size_t small = 0, large = 0, base = 0;
};
Counts count_species(const Particles& p) {
  Counts c;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.species[i] == kSmall) ++c.small;
    else if (p.species[i] == kLarge) ++c.large;
    else ++c.base;
  }
  return c;
}

}  // namespace

diag::ParticleFrame particle_frame(const Engine& e, double t) {
  const Particles& p = e.particles();
  const DemParameters& par = e.parameters();
  diag::ParticleFrame f;
  f.t = t;
  f.L = par.L;
  f.density_small = par.species[kSmall].density;
  f.density_large = par.species[kLarge].density;
  const std::size_t n = p.size();
  f.x.resize(n);
  f.y.resize(n);
  f.z = p.z;
  f.vx = p.vx;
  f.vy = p.vy;
  f.vz = p.vz;
  f.radius = p.radius;
  f.species.assign(p.species.begin(), p.species.end());
  for (std::size_t i = 0; i < n; ++i) {
    f.x[i] = p.x[i] - par.W * std::floor(p.x[i] / par.W);
    f.y[i] = p.y[i] - par.L * std::floor(p.y[i] / par.L);
  }
  return f;
}


int run_dem(const Case& c, const RunOptions& opt) {
  const auto wall0 = Clock::now();
  auto wall = [&] { return std::chrono::duration<double>(Clock::now() - wall0).count(); };

  // 1. Validate (exit 2 before anything is written) -----------------------------------
  const DemParameters par = DemParameters::from_case(c);
  const diag::Grid grid = field_grid(c, par);
  const double d = par.species[kSmall].diameter;
  const double sigma = c.real("dem.coarse_grain_width") * d;
  const int n_layers = std::max(1, static_cast<int>(std::lround(grid.H / d)));
  const double dt_out = c.real("run.output_interval");
  if (!(dt_out > 0)) throw InputError("run.output_interval = " + fmt(dt_out) + " s: must be positive for a DEM run");
  const double snap = c.real("dem.snapshot_interval");
  const long long snap_every = snap > 0 ? std::max<long long>(1, std::llround(snap / dt_out)) : 1;
  if (!opt.restart.empty()) (void)open_checkpoint(opt.restart, c, "dem");
  // A slope steeper than atan(mu_2) has no steady mu(I) flow: the layer accelerates without
  // bound. mu_2 = 0.643 (Jop et al. 2006, calibration/default.toml; DEM spheres of friction
  // 0.5-0.7 are close). A warning, not an error: accelerating flows are legitimate DEM runs.
  constexpr double kMu2Literature = 0.643;
  std::string slope_warning;
  if (!par.shear_cell && std::tan(par.theta) >= kMu2Literature) {
    slope_warning = "warning: geometry.theta_deg = " + fmt(c.real("geometry.theta_deg")) +
                    " deg is at or above atan(mu_2) = " + fmt(std::atan(kMu2Literature) * 180.0 / std::numbers::pi) +
                    " deg (mu_2 = 0.643, Jop et al. 2006): no steady flow exists, the layer will accelerate without bound";
    std::cerr << "granrt: " << slope_warning << "\n";
  }

  // 2. Run directory --------------------------------------------------------------------
  RunDirectory dir(opt.out_dir.empty() ? RunDirectory::default_path(c, "dem") : opt.out_dir, opt.force);
  dir.write_case(c);
  auto say = [&](const std::string& line) {
    dir.log(line);
    if (!opt.quiet) std::cout << "[dem] " << line << "\n";
  };
  say("case " + c.name + " (hash " + c.hash({"run.", "title", "description"}) + "), seed " +
      std::to_string(c.integer("initial.seed")) + ", dt = " + fmt(par.dt) + " s (t_c = " + fmt(par.contact_time) +
      " s), theta = " + fmt(c.real("geometry.theta_deg")) + " deg");
  if (!slope_warning.empty()) dir.log(slope_warning);

  const double forcing_A = c.real("dem.transverse_forcing");
  if (forcing_A != 0)
    say("transverse forcing a_x = " + fmt(forcing_A) + " sin(pi/2 min(z/H, 1)) m/s^2 on every moving grain during the flow");
  if (par.shear_cell)
    say("plane-shear cell: no gravity, rough lid at P = " + fmt(par.shear_pressure) + " Pa moving at U = " +
        fmt(par.shear_wall_speed()) + " m/s (target I = " + fmt(par.shear_inertial_number) + " over H = " +
        fmt(par.H / d) + "d); geometry.theta_deg is not used");
  // 3. Prepare or restore ---------------------------------------------------------------
  Engine engine(par);
  TimeSeries series(dem_timeseries_columns(par.shear_cell));
  diag::SpaceTime spacetime(grid.W);
  LayerStatistics layers(par, grid.H, n_layers);
  double max_overlap_run = 0;
  long long escaped_max = 0;
  RunOutput out(dir, c, grid, "dem");
  if (opt.restart.empty()) {
    const auto tp = Clock::now();
    try {
      engine.prepare();
    } catch (const RunError& e) {
      // Nothing to keep yet: the summary says why preparation failed.
      diag::SummaryInputs si{"dem", &c, &series, &spacetime, wall(), false};
      Json s = diag::build_summary(si);
      s["failed"] = std::string(e.what());
      out.finish(s, false);
      throw RunError(std::string("preparation failed: ") + e.what());
    }
    engine.set_transverse_forcing(forcing_A, par.H);  // during the flow only, not while settling
    engine.step(0);  // forces for the tilted gravity (what the first step does anyway): state() is valid from here
    const auto cn = engine.counters();
    say("prepared: settling took " + fmt(static_cast<double>(cn.prep_steps) * par.dt) + " s simulated (" +
        std::to_string(cn.prep_steps) + " steps, " + fmt(std::chrono::duration<double>(Clock::now() - tp).count()) +
        " s wall); t = 0 is the tilt");
  } else {
    H5File ck = open_checkpoint(opt.restart, c, "dem");
    engine.restore(read_engine_state(ck));
    engine.set_transverse_forcing(forcing_A, par.H);
    series = TimeSeries::from_csv(ck.read_text("/series/csv"));
    if (series.columns() != dem_timeseries_columns(par.shear_cell))
      throw InputError("--restart '" + opt.restart + "': its time series has other columns than this granrt's DEM");
    if (ck.exists("/spacetime/c_bar")) {
      std::vector<size_t> dims;
      const auto flat = ck.read("/spacetime/c_bar", &dims);
      const auto st = ck.read("/spacetime/t");
      for (size_t r = 0; r < dims[0]; ++r)
        spacetime.add(st[r], std::vector<double>(flat.begin() + static_cast<long>(r * dims[1]),
                                                 flat.begin() + static_cast<long>((r + 1) * dims[1])));
    }
    layers.read_checkpoint(ck);
    max_overlap_run = ck.read_double_attribute("/driver", "max_overlap_over_d");
    escaped_max = static_cast<long long>(ck.read_double_attribute("/driver", "escaped_max"));
    say("restarted from " + opt.restart + " at t = " + fmt(engine.time(), "%.9g") + " s (step " +
        std::to_string(engine.steps()) + ")");
  }
  const Counts counts = count_species(engine.particles());
  say("particles: " + std::to_string(counts.small) + " small + " + std::to_string(counts.large) + " large moving, " +
      std::to_string(counts.base) + " base; box W x L = " + fmt(par.W / d) + "d x " + fmt(par.L / d) + "d, H = " +
      fmt(par.H / d) + "d; fields " + std::to_string(grid.nx) + " x " + std::to_string(grid.nz) + ", " +
      std::to_string(n_layers) + " layers");

  // 4.–6. Output loop: outputs on the step grid, checkpoints, interrupts (run_loop.hpp) ------
  Checkpointer ckpt(dir, c, "dem");
  RunLoop::Schedule schedule = RunLoop::Schedule::from_case(c);
  schedule.step = par.dt;
  schedule.snapshot_every = snap_every;
  RunLoop loop({.label = "dem", .rate_unit = "particle-steps/s", .quiet = opt.quiet, .wall = wall}, schedule, dir, ckpt);
  const double n_moving = static_cast<double>(engine.n_moving());
  const long long step0 = engine.steps();
  double step_wall = 0, output_wall = 0;
  double last_out_wall = wall();
  double last_out_impulse = engine.lid().impulse_z, last_out_t = engine.time();  // shear cell: lid pressure
  long long last_out_step = engine.steps();
  std::size_t output_index = 0;  // field snapshots written by this process

  auto write_layers = [&](H5File& f) { layers.write(f); };
  auto write_checkpoint = [&](const EngineState& s, double t) {
    const std::string path = ckpt.write(t, s.step, [&](H5File& f) {
      write_engine_state(f, s);
      f.write_text("/series/csv", series.csv());
      if (!spacetime.rows().empty()) {
        f.write("/spacetime/t", spacetime.times(), {spacetime.times().size()});
        f.write("/spacetime/c_bar", spacetime.flat(), {spacetime.rows().size(), spacetime.nx()});
      }
      layers.write_checkpoint(f);
      f.write_attribute("/driver", "max_overlap_over_d", max_overlap_run);
      f.write_attribute("/driver", "escaped_max", static_cast<double>(escaped_max));
      f.write_attribute("/driver", "settle_time_s", static_cast<double>(s.prep_steps) * par.dt);
    });
    dir.log("checkpoint " + path + " at t = " + fmt(t, "%.9g") + " s");
  };

  auto record = [&](bool particle_snapshot) {
    const auto tw = Clock::now();
    const double t = engine.time();
    const diag::ParticleFrame frame = particle_frame(engine, t);
    const diag::FrameDiagnostics fd = diag::analyze_frame(frame, grid, par.H, sigma);
    const std::vector<double> moments = engine.contact_moments();
    const StressFields st = coarse_grain_stress(engine.particles(), moments, grid, sigma, par.L);
    layers.record(t, engine, moments);
    const diag::SpeciesDrift drift = diag::species_drift(layers.last_displacements(), grid, layers.last_interval_s());
    // Virial check of the stress: int szz dV over sum m z (-g_z); 1 in equilibrium, and
    // on time average in steady flow (dem_run.hpp).
    double szz_int = 0, weight_moment = 0;
    for (double v : st.szz.v) szz_int += v * grid.dx() * grid.dz() * par.L;
    const Particles& pp = engine.particles();
    for (std::size_t i = 0; i < pp.n_moving; ++i) weight_moment -= pp.mass[i] * pp.z[i] * engine.gravity()[2];
    const double virial = weight_moment > 0 ? szz_int / weight_moment : 0.0;
    const StepCounters cn = engine.counters();
    const long long escaped = static_cast<long long>(engine.escaped().size());
    if (escaped > escaped_max) {
      const auto ids = engine.escaped();
      std::string list;
      for (std::size_t k = 0; k < std::min<std::size_t>(ids.size(), 10); ++k) list += " " + std::to_string(ids[k]);
      dir.log("t = " + fmt(t) + " s: " + std::to_string(escaped) + " particles above the escape height (ids" + list +
              (ids.size() > 10 ? " ..." : "") + ")");
    }
    escaped_max = std::max(escaped_max, escaped);
    max_overlap_run = std::max(max_overlap_run, cn.max_overlap / d);
    const double w_now = wall();
    const double rate = w_now > last_out_wall && engine.steps() > last_out_step
                            ? n_moving * static_cast<double>(engine.steps() - last_out_step) / (w_now - last_out_wall)
                            : 0.0;
    std::vector<double> row = {t, fd.si, fd.lateral_rms, fd.vrms, fd.max_transverse_speed, fd.mean_downslope_speed,
                               engine.kinetic_energy(), static_cast<double>(cn.contacts), cn.max_overlap / d, virial,
                               static_cast<double>(escaped), static_cast<double>(engine.steps()),
                               static_cast<double>(cn.list_builds)};
    if (par.shear_cell) {
      // Mean normal stress on the lid over the output interval (instantaneous at t = 0).
      const ShearLid& lid = engine.lid();
      const double dt_int = t - last_out_t;
      row.push_back(lid.height(engine.particles()));
      row.push_back(dt_int > 0 ? (lid.impulse_z - last_out_impulse) / (dt_int * lid.area) : lid.measured_pressure());
      last_out_impulse = lid.impulse_z;
      last_out_t = t;
    }
    row.push_back(rate);
    row.push_back(w_now);
    series.add_row(row);
    spacetime.add(t, fd.c_bar);
    out.write_fields(t, {{"c", &fd.c}, {"phi", &fd.phi}, {"rho_star", &fd.rho_star}, {"u", &fd.u}, {"v", &fd.v},
                         {"w", &fd.w}, {"sxx", &st.sxx}, {"syy", &st.syy}, {"szz", &st.szz}, {"sxy", &st.sxy},
                         {"sxz", &st.sxz}, {"syz", &st.syz}, {"p", &st.p}, {"p_kinetic", &st.p_kinetic},
                         {"tau_yz", &st.tau_yz}, {"w_large", &drift.w_large}, {"w_small", &drift.w_small},
                         {"n_large", &drift.n_large}, {"n_small", &drift.n_small}, {"Dz_large", &drift.Dz_large},
                         {"Dz_small", &drift.Dz_small}, {"Dx_large", &drift.Dx_large}, {"Dx_small", &drift.Dx_small}},
                    {{"surface_height", &fd.surface_height}});
    if (particle_snapshot) out.write_particles(t, make_snapshot(frame));
    out.update(series, spacetime, write_layers);
    ++output_index;
    last_out_wall = w_now;
    last_out_step = engine.steps();
    output_wall += std::chrono::duration<double>(Clock::now() - tw).count();
  };

  EngineState last_good = engine.state();  // the state a failure's checkpoint keeps
  RunLoop::Driver driver;
  driver.now = [&] { return engine.time(); };
  driver.advance = [&](double t_out) {
    // One chunk of steps toward the step of output time t_out (dem_run.hpp, step 4).
    const long long target = std::llround(t_out / par.dt);
    if (engine.steps() < target) {
      const auto ts = Clock::now();
      engine.step(std::min(kChunk, target - engine.steps()));
      step_wall += std::chrono::duration<double>(Clock::now() - ts).count();
    }
    if (engine.steps() >= target) return true;
    last_good = engine.state();
    return false;
  };
  driver.output = [&](bool particle_snapshot) {
    record(particle_snapshot);
    last_good = engine.state();
  };
  driver.checkpoint = [&] { write_checkpoint(last_good, engine.time()); };
  driver.failed = [&](const RunError& e) {
    // Keep the last good state: checkpoint, outputs so far and a summary marked failed.
    const double t_good = static_cast<double>(last_good.step) * par.dt;
    write_checkpoint(last_good, t_good);
    out.update(series, spacetime, write_layers);
    diag::SummaryInputs si{"dem", &c, &series, &spacetime, wall(), false};
    Json s = diag::build_summary(si);
    s["failed"] = std::string(e.what());
    out.finish(s, false);
    throw RunError(std::string(e.what()) + " (last good state at t = " + fmt(t_good, "%.9g") + " s written to " +
                   ckpt.last_path() + ")");
  };
  driver.work = [&] { return n_moving * static_cast<double>(engine.steps() - step0); };
  driver.status = [&] {
    return series.rows() ? "SI " + fmt(series.column("si").back(), "%.3f") + "  v " +
                               fmt(series.column("mean_downslope_speed").back(), "%.3g") + " m/s"
                         : std::string();
  };
  // 7. Final checkpoint, summary and figures ---------------------------------------------
  driver.finish = [&](bool interrupted) {
    write_checkpoint(engine.state(), engine.time());
    if (interrupted) out.update(series, spacetime, write_layers);
    const StepCounters cn = engine.counters();
    diag::SummaryInputs si{"dem", &c, &series, &spacetime, wall(), interrupted};
    Json s = diag::build_summary(si);
    s["particles"]["small"] = counts.small;
    s["particles"]["large"] = counts.large;
    s["particles"]["base"] = counts.base;
    s["particles"]["moving"] = n_moving;
    s["dem"]["dt_s"] = par.dt;
    s["dem"]["contact_time_s"] = par.contact_time;
    s["dem"]["steps"] = engine.steps();
    s["dem"]["steps_this_run"] = engine.steps() - step0;
    s["dem"]["list_builds"] = cn.list_builds;
    const double pss = step_wall > 0 ? n_moving * static_cast<double>(engine.steps() - step0) / step_wall : 0.0;
    s["particle_steps_per_s"] = pss;
    s["settle_time_s"] = static_cast<double>(cn.prep_steps) * par.dt;
    s["settle_steps"] = cn.prep_steps;
    s["max_overlap_over_d"] = max_overlap_run;
    s["escaped_particles"] = series.rows() ? series.column("escaped").back() : 0.0;
    s["escaped_particles_max"] = escaped_max;
    s["profile"]["step_wall_s"] = step_wall;
    s["profile"]["output_wall_s"] = output_wall;
    s["profile"]["force_s"] = cn.wall_force_s;
    s["profile"]["neighbor_s"] = cn.wall_neighbor_s;
    s["profile"]["integrate_s"] = cn.wall_integrate_s;
    if (par.shear_cell) {
      s["shear"]["pressure_Pa"] = par.shear_pressure;
      s["shear"]["wall_speed_m_s"] = par.shear_wall_speed();
      s["shear"]["target_inertial_number"] = par.shear_inertial_number;
    }
    s["restarted_from"] = opt.restart.empty() ? Json(nullptr) : Json(opt.restart);
    out.finish(s, !interrupted);
    dir.log("finished at t = " + fmt(engine.time(), "%.9g") + " s after " + fmt(wall()) + " s wall");
    return std::to_string(engine.steps() - step0) + " steps, " + fmt(pss, "%.3g") + " particle-steps/s";
  };
  return loop.run(driver, opt.restart.empty());
}

}  // namespace granrt::dem
