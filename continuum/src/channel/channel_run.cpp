// The steady channel driver (see channel/channel_run.hpp for the numbered steps).
#include "granrt/continuum/channel/channel_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include "granrt/continuum/channel/channel_carrier.hpp"
#include "granrt/continuum/channel/channel_positions.hpp"
#include "granrt/continuum/drivers/continuum_model.hpp"
#include "granrt/continuum/drivers/continuum_run.hpp"
#include "granrt/continuum/transport/initial_condition.hpp"
#include "granrt/diagnostics/bands.hpp"
#include "granrt/diagnostics/profiles.hpp"
#include "granrt/diagnostics/segregation.hpp"
#include "granrt/diagnostics/spectrum.hpp"
#include "granrt/errors.hpp"
#include "granrt/h5_file.hpp"
#include "granrt/progress.hpp"
#include "granrt/run_directory.hpp"
#include "granrt/run_output.hpp"
#include "granrt/signals.hpp"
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

  ImexIntegrator integ(model.problem, imex);
  integ.initialize(0.0, inlet.c.v);
  const double flux0 = carrier.large_flux(inlet.c.v);

  // 3.–4. March and stations ---------------------------------------------------------------
  RunOutput out(dir, c, g, "channel");
  TimeSeries series(kChannelColumns);
  diag::SpaceTime spacetime(g.W);  // c_bar(x, y): its "t" axis is y (m)
  std::vector<double> station_y, surface;  // surface: c of the top cells, one row of nx per station
  const double threshold = c.real("diagnostics.onset_threshold");
  bool onset_seen = false;
  double max_flux_error = 0;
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
    const auto st = integ.stats();
    series.add_row({y, y / carrier.v_mean, diag::segregation_index(cf, &phi), A, ts.vrms, ts.max_speed, *cmin, *cmax,
                    flux, (flux - flux0) / flux0, static_cast<double>(bands), st.last_dt, static_cast<double>(st.steps),
                    static_cast<double>(model.flow.stats().solves), wall()});
    spacetime.add(y, c_bar);
    station_y.push_back(y);
    for (int i = 0; i < g.nx; ++i) surface.push_back(cc[g.index(i, g.nz - 1)]);
    out.write_fields(y, {{"c", &cf}, {"phi", &phi}, {"u", &uc}, {"w", &wc}, {"v", &vf}, {"eta", &eta}});
    out.update(series, spacetime, [&](H5File& f) {
      f.write("/channel/y", station_y, {station_y.size()});
      f.write("/channel/c_surface", surface, {station_y.size(), static_cast<size_t>(g.nx)});
      f.write("/channel/v", carrier.v, {static_cast<size_t>(g.nz), static_cast<size_t>(g.nx)});
      f.write_attribute("/channel", "length_m", L);
      f.write_attribute("/channel", "velocity", c.str("channel.velocity"));
      f.write_attribute("/channel", "axis", std::string("/spacetime/t and /snapshots/t hold y (m) along the channel"));
    });
  };

  install_interrupt_handlers();
  Progress progress("channel", 0.0, L, c.real("run.progress_interval_s"), opt.quiet, "steps/s",
                    "y = %.4g m / %.4g m");
  record(0.0, inlet.c.v);
  bool interrupted = false;
  for (long s = 1; s <= n_stations; ++s) {
    const double y = L * static_cast<double>(s) / static_cast<double>(n_stations);
    try {
      integ.advance(y);
    } catch (const RunError& e) {
      Json fail = Json::object();
      fail["solver"] = std::string("channel");
      fail["case"] = c.name;
      fail["failed"] = std::string(e.what()) + " (t is y along the channel, m)";
      fail["last_station_y_m"] = station_y.back();
      out.finish(fail, false);
      throw RunError(std::string("channel march: ") + e.what() + " (the integrator's t is y along the channel, m)");
    }
    record(y, integ.state());
    progress.update(y, static_cast<double>(integ.stats().steps),
                    "SI " + std::to_string(series.column("si").back()).substr(0, 6) + "  A " +
                        std::to_string(series.column("lateral_rms").back()).substr(0, 6));
    if (interrupt_requested()) {
      interrupted = true;
      break;
    }
  }

  // 5. Summary and figures -------------------------------------------------------------------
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
  const auto st = integ.stats();
  s["integrator"]["steps"] = st.steps;
  s["stokes"]["solves"] = model.flow.stats().solves;
  s["wall_time_s"] = wall();
  out.finish(s, false);
  make_figures(dir.path(), "plot_channel.py");
  dir.log("finished at y = " + std::to_string(station_y.back()) + " m after " + std::to_string(wall()) + " s wall");
  if (!opt.quiet)
    std::cout << "[channel] done: " << dir.path() << "/summary.json  (wall " << Progress::format_duration(wall()) << ", "
              << st.steps << " steps, " << model.flow.stats().solves << " Stokes solves)\n";
  if (interrupted) {
    std::cerr << "granrt: interrupted by signal " << interrupt_signal() << " at y = " << station_y.back() << " m\n";
    return kExitRunFailed;
  }
  return kExitOk;
}

}  // namespace granrt::continuum
