// The steady channel driver (see channel/channel_run.hpp for the numbered steps).
#include "granrt/continuum/channel/channel_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include "granrt/checkpoint.hpp"
#include "granrt/continuum/channel/channel_carrier.hpp"
#include "granrt/continuum/channel/channel_march.hpp"
#include "granrt/continuum/channel/channel_positions.hpp"
#include "granrt/continuum/channel/channel_schedule.hpp"
#include "granrt/continuum/drivers/continuum_model.hpp"
#include "granrt/continuum/drivers/continuum_run.hpp"
#include "granrt/continuum/transport/initial_condition.hpp"
#include "granrt/diagnostics/bands.hpp"
#include "granrt/diagnostics/profiles.hpp"
#include "granrt/diagnostics/segregation.hpp"
#include "granrt/diagnostics/spectrum.hpp"
#include "granrt/errors.hpp"
#include "granrt/h5_file.hpp"
#include "granrt/run_directory.hpp"
#include "granrt/run_loop.hpp"
#include "granrt/run_output.hpp"
#include "granrt/version.hpp"

namespace granrt::continuum {

namespace {

const std::vector<std::string> kChannelColumns = {
    "y", "t_mean_s", "si", "lateral_rms", "vrms", "max_transverse_speed", "c_min", "c_max", "large_flux_m3_s",
    "large_flux_rel_error", "band_count", "dy", "steps", "stokes_solves", "wall_s"};

const char* kSideWalls =
    "neglected: wide-channel approximation (x periodic, no side-wall friction, no lateral shear of v); "
    "fails for channels narrower than a few H";

}  // namespace

void check_channel_inputs(const Case& c) {
  check_continuum_inputs(c);
  const diag::Grid g = continuum_grid(c);
  const double L = c.length_m("channel.length"), cell = std::max(g.dx(), g.dz());
  if (L < cell) {
    std::ostringstream os;
    os << "channel.length = " << c.real("channel.length") << " (" << L
       << " m) is shorter than one transverse cell (max(dx, dz) = " << cell << " m): nothing downstream is resolved";
    throw InputError(os.str());
  }
  const double d = c.real("material.d_small");
  if (g.W < d) {
    std::ostringstream os;
    os << "geometry.W = " << c.real("geometry.W") << " (" << g.W << " m) is below one grain (material.d_small = " << d
       << " m): the channel must be at least one grain wide";
    throw InputError(os.str());
  }
}

int run_channel(const Case& c, const RunOptions& opt) {
  using clock = std::chrono::steady_clock;
  const auto wall0 = clock::now();
  auto wall = [&] { return std::chrono::duration<double>(clock::now() - wall0).count(); };

  // 1. Case, inputs, model -------------------------------------------------------------
  check_channel_inputs(c);
  ContinuumModel model(c, opt.petsc_args, /*always_base=*/true);  // the carrier needs the base flow
  const diag::Grid& g = model.grid;
  const double L = c.length_m("channel.length");
  const long n_stations = c.integer("channel.stations");
  const ChannelVelocity kind = channel_velocity_kind(c.str("channel.velocity"));

  // 2. Inlet state and carrier speed -----------------------------------------------------
  const InitialState inlet = initial_state(c, g, model.calibration.packing.phi(c.real("initial.large_fraction")));
  const ChannelCarrier carrier = channel_carrier(*model.base, inlet.c.v, kind);
  model.problem.rate_weight = carrier.rate_weight();
  ImexOptions imex = model.imex;  // time bounds -> y bounds through the slowest cell (channel/channel_run.hpp)
  imex.max_dt *= carrier.v_min;
  imex.min_dt *= carrier.v_min;

  // The march so far: the inlet, or a checkpoint's (checked against the case before any output).
  const bool fresh = opt.restart.empty();
  ChannelMarch march;
  if (fresh) {
    march.c = inlet.c.v;
    march.series = TimeSeries(kChannelColumns);
    march.spacetime = diag::SpaceTime(g.W);  // c_bar(x, y): its "t" axis is y (m)
  } else {
    march = ChannelMarch::read(opt.restart, c, g);
    if (march.series.columns() != kChannelColumns)
      throw InputError("--restart '" + opt.restart + "': the checkpoint's station series has other columns than " +
                       "this granrt writes");
  }
  const long solves_before = march.stokes_solves;

  RunDirectory dir(opt.out_dir.empty() ? RunDirectory::default_path(c, "channel") : opt.out_dir, opt.force);
  dir.write_case(c);
  dir.log("granrt channel: case " + c.name + " (hash " + c.hash({"run.", "title", "description"}) + "), seed " +
          std::to_string(c.integer("initial.seed")));
  dir.log("calibration: " + model.calibration.describe());
  dir.log("inlet state: " + inlet.source);
  {
    std::ostringstream os;
    os << "carrier speed (" << c.str("channel.velocity") << "): mean " << carrier.v_mean << " m/s, min " << carrier.v_min
       << " m/s, max " << carrier.v_max << " m/s; side walls " << kSideWalls;
    dir.log(os.str());
  }
  if (g.W < 3.0 * g.H) {
    const std::string w = "geometry.W = " + std::to_string(g.W / g.H) +
                          " H: the wide-channel approximation (side walls neglected) needs W of a few H at least";
    dir.log("warning: " + w);
    std::cerr << "granrt channel: warning: " << w << "\n";
  }
  if (!opt.quiet)
    std::cout << "[channel] case " << c.name << ", grid " << g.nx << " x " << g.nz << ", L = " << L << " m, "
              << n_stations << " stations, v " << c.str("channel.velocity") << " (mean " << carrier.v_mean
              << " m/s, min " << carrier.v_min << " m/s)\n";
  if (!fresh) {
    dir.log("restarted from " + opt.restart + " at y = " + std::to_string(march.y) + " m");
    if (!opt.quiet) std::cout << "[channel] restart from " << opt.restart << " at y = " << march.y << " m\n";
  }

  // The integrator from a station's state; dy0 > 0: its first step (a restart point, see below).
  auto make_integrator = [&](double y0, const std::vector<double>& c0, double dy0) {
    ImexOptions o = imex;
    if (dy0 > 0) o.initial_dt = dy0;
    auto integ = std::make_unique<ImexIntegrator>(model.problem, o);
    integ->initialize(y0, c0);
    return integ;
  };
  auto integ = make_integrator(march.y, march.c, march.dy);
  long integ_steps_base = 0;  // the steps of this integrator already in march.steps
  const double flux0 = carrier.large_flux(inlet.c.v);

  // 3.–4. March and stations ---------------------------------------------------------------
  RunOutput out(dir, c, g, "channel");
  Checkpointer ckpt(dir, c, "channel");
  const double threshold = c.real("diagnostics.onset_threshold");
  // The onset and the largest flux error so far follow from the stations (a restart's too).
  bool onset_seen = false;
  double max_flux_error = 0;
  if (!fresh) {
    for (double A : march.series.column("lateral_rms")) onset_seen = onset_seen || A >= threshold;
    for (double e : march.series.column("large_flux_rel_error")) max_flux_error = std::max(max_flux_error, std::fabs(e));
  }
  diag::Field vf(g);
  vf.v = carrier.v;

  auto record = [&](double y, const std::vector<double>& cc) {
    diag::Field cf(g), phi(g), uc(g), wc(g), eta(g);
    cf.v = cc;
    FaceVelocity uw(g);
    model.flow.solve(cc, uw);  // the flow of the recorded state
    for (size_t j = 0; j < g.size(); ++j) {
      phi.v[j] = model.calibration.packing.phi(cc[j]);
      eta.v[j] = model.flow.viscosity()[j];
    }
    model.flow.last_flow().centre_velocity(uc.v, wc.v);
    const auto c_bar = diag::depth_average(cf, &phi);
    const double A = diag::lateral_rms(c_bar);
    onset_seen = onset_seen || A >= threshold;
    const size_t bands = onset_seen ? diag::large_rich_bands(c_bar, g.W).size() : 0;
    const auto ts = diag::transverse_stats(uc, wc);
    const double flux = carrier.large_flux(cc);
    max_flux_error = std::max(max_flux_error, std::fabs(flux - flux0) / flux0);
    const auto [cmin, cmax] = std::minmax_element(cc.begin(), cc.end());
    march.series.add_row({y, y / carrier.v_mean, diag::segregation_index(cf, &phi), A, ts.vrms, ts.max_speed, *cmin,
                          *cmax, flux, (flux - flux0) / flux0, static_cast<double>(bands), integ->stats().last_dt,
                          static_cast<double>(march.steps),
                          static_cast<double>(solves_before + model.flow.stats().solves), wall()});
    march.spacetime.add(y, c_bar);
    march.station_y.push_back(y);
    for (int i = 0; i < g.nx; ++i) march.surface.push_back(cc[g.index(i, g.nz - 1)]);
    out.write_fields(y, {{"c", &cf}, {"phi", &phi}, {"u", &uc}, {"w", &wc}, {"v", &vf}, {"eta", &eta}});
    out.update(march.series, march.spacetime, [&](H5File& f) {
      f.write("/channel/y", march.station_y, {march.station_y.size()});
      f.write("/channel/c_surface", march.surface, {march.station_y.size(), static_cast<size_t>(g.nx)});
      f.write("/channel/v", carrier.v, {static_cast<size_t>(g.nz), static_cast<size_t>(g.nx)});
      f.write_attribute("/channel", "length_m", L);
      f.write_attribute("/channel", "velocity", c.str("channel.velocity"));
      f.write_attribute("/channel", "axis", std::string("/spacetime/t and /snapshots/t hold y (m) along the channel"));
    });
  };

  // The first step of a restart: the last of this integrator (none yet: the one it started with).
  auto last_step = [&] { return integ->stats().steps > 0 ? integ->stats().last_dt : march.dy; };
  auto write_checkpoint = [&](double dy) {
    march.dy = dy;
    march.stokes_solves = solves_before + model.flow.stats().solves;
    const std::string path = ckpt.write(march.y, march.steps, [&](H5File& f) { march.write(f); });
    dir.log("checkpoint " + path + " at y = " + std::to_string(march.y) + " m");
  };

  // The march on the run loop (run_loop.hpp): "time" is y, the outputs are the stations.
  RunLoop loop({.label = "channel", .rate_unit = "steps/s", .quiet = opt.quiet, .coordinate = "y",
                .coordinate_unit = "m", .wall = wall},
               channel_schedule(c), dir, ckpt);
  RunLoop::Driver driver;
  driver.now = [&] { return march.y; };
  driver.advance = [&](double y_next) {
    integ->advance(y_next);
    march.steps += integ->stats().steps - integ_steps_base;
    integ_steps_base = integ->stats().steps;
    march.y = y_next;
    march.c = integ->state();  // the last good station, kept for a failure's checkpoint
    return true;
  };
  driver.output = [&](bool) { record(march.y, march.c); };  // every station has its fields
  driver.checkpoint = [&] {
    write_checkpoint(last_step());
    // Restart point: the continuing march re-creates the integrator exactly as a restarted run
    // does (same state, y and first step, a fresh Stokes solver state), so both are identical.
    model.flow.reset();
    integ = make_integrator(march.y, march.c, march.dy);
    integ_steps_base = 0;
  };
  driver.failed = [&](const RunError& e) {
    write_checkpoint(0.0);  // the last good station (first step after it: ARKODE's estimate)
    Json fail = Json::object();
    fail["solver"] = std::string("channel");
    fail["case"] = c.name;
    fail["failed"] = std::string(e.what()) + " (t is y along the channel, m)";
    fail["last_station_y_m"] = march.station_y.back();
    out.finish(fail, false);
    throw RunError(std::string("channel march: ") + e.what() + " (the integrator's t is y along the channel, m; last " +
                   "good station y = " + std::to_string(march.y) + " m written to " + ckpt.last_path() + ")");
  };
  driver.work = [&] { return static_cast<double>(march.steps); };
  driver.status = [&] {
    return "SI " + std::to_string(march.series.column("si").back()).substr(0, 6) + "  A " +
           std::to_string(march.series.column("lateral_rms").back()).substr(0, 6);
  };

  // 5. Final checkpoint, summary and figures --------------------------------------------------
  driver.finish = [&](bool interrupted) -> std::string {
    write_checkpoint(last_step());
    const TimeSeries& series = march.series;
    const diag::SpaceTime& spacetime = march.spacetime;
    const std::vector<double>& station_y = march.station_y;
    const auto si = series.column("si");
    const ChannelPositions pos = channel_positions(station_y, si, spacetime.rows(), g.W, threshold);
    const double d = c.real("material.d_small"), H = g.H;
    auto at = [&](const std::optional<double>& y) { return y ? Json(*y) : Json(nullptr); };
    auto over_d = [&](const std::optional<double>& y) { return y ? Json(*y / d) : Json(nullptr); };
    Json s = Json::object();
    s["solver"] = std::string("channel");
    s["case"] = c.name;
    s["case_hash"] = c.hash({"run.", "title", "description"});
    s["granrt_version"] = std::string(kVersionString);
    s["seed"] = c.integer("initial.seed");
    s["interrupted"] = interrupted;
    s["calibration"] = model.calibration.describe();
    s["grid"]["nx"] = g.nx;
    s["grid"]["nz"] = g.nz;
    s["channel"]["length_m"] = L;
    s["channel"]["y_end_m"] = station_y.back();
    s["channel"]["stations"] = station_y.size() - 1;
    s["channel"]["velocity"] = c.str("channel.velocity");
    s["base_flow"] = model.base->name();
    s["carrier"]["v_mean_m_s"] = carrier.v_mean;
    s["carrier"]["v_min_m_s"] = carrier.v_min;
    s["carrier"]["v_max_m_s"] = carrier.v_max;
    s["assumptions"]["side_walls"] = std::string(kSideWalls);
    s["assumptions"]["W_over_H"] = g.W / H;
    s["assumptions"]["carrier"] = std::string(
        "v(x, z) of the inlet base flow, frozen along y; closures and viscosity follow the local c");
    s["si"]["inlet"] = pos.si_inlet;
    s["si"]["plateau"] = pos.si_plateau;
    s["si"]["plateau_y_m"] = pos.si_plateau_y_m;
    s["si"]["plateau_reached"] = pos.si_plateau_reached;
    s["segregation_y_m"] = at(pos.segregation_y_m);
    s["segregation_y_over_d"] = over_d(pos.segregation_y_m);
    s["onset_threshold"] = threshold;
    s["onset_y_m"] = at(pos.onset_y_m);
    s["onset_y_over_d"] = over_d(pos.onset_y_m);
    s["bands_y_m"] = at(pos.bands_y_m);
    s["bands_y_over_d"] = over_d(pos.bands_y_m);
    s["bands"]["count_established"] = pos.bands_count;
    s["bands"]["persistence_stations"] = kBandPersistence;
    s["bands"]["final_count"] = series.column("band_count").back();
    {
      Json wl = nullptr;
      if (pos.onset_station) {
        const auto m = diag::dominant_mode(spacetime.rows()[*pos.onset_station], g.W);
        if (m.mode > 0) wl = m.wavelength / H;
      }
      s["wavelength_over_H"] = wl;
    }
    {
      const auto A = series.column("lateral_rms");
      s["lateral_rms"]["max"] = *std::max_element(A.begin(), A.end());
    }
    s["mass"]["large_flux_rel_error_max"] = max_flux_error;
    {
      const auto cmin = series.column("c_min"), cmax = series.column("c_max");
      s["bounds"]["c_min"] = *std::min_element(cmin.begin(), cmin.end());
      s["bounds"]["c_max"] = *std::max_element(cmax.begin(), cmax.end());
    }
    s["integrator"]["steps"] = march.steps;
    s["stokes"]["solves"] = solves_before + model.flow.stats().solves;
    s["wall_time_s"] = wall();
    out.finish(s, false);
    make_figures(dir.path(), "plot_channel.py");
    dir.log("finished at y = " + std::to_string(station_y.back()) + " m after " + std::to_string(wall()) + " s wall");
    return std::to_string(march.steps) + " steps, " + std::to_string(solves_before + model.flow.stats().solves) +
           " Stokes solves";
  };
  return loop.run(driver, fresh);
}

}  // namespace granrt::continuum
