// Windowed rolls and bands of the compared runs (see compare_convection.hpp).
#include "compare_convection.hpp"

#include <algorithm>
#include <cmath>

#include "granrt/diagnostics/segregation.hpp"
#include "granrt/field_snapshots.hpp"

namespace granrt::cmd {

std::vector<MatchedTime> matched_times(const Json& s, double reference_t_last_s) {
  std::vector<MatchedTime> out;
  if (const auto t = json_number(s, "onset_time_s")) out.push_back({"onset", "onset", *t});
  if (const auto t = json_number(s, "si.t_max_s")) out.push_back({"SI peak", "si_peak", *t});
  out.push_back({"end", "end", reference_t_last_s});
  return out;
}

RunConvection run_convection(const RunRecord& run, const std::vector<MatchedTime>& times, const diag::NoiseWindow& window) {
  RunConvection c;
  // One read of the snapshots when they hold c, phi, u and w (every DEM, LAMMPS and continuum
  // snapshot); otherwise the flow and the composition from the snapshots that have them.
  // Only the snapshots within the compared time span (cmd_compare.cpp, step 4: the run may have
  // been cut to the common span of an unfinished run).
  const double t_max = run.series.rows() ? run.series.column("t").back() : 0.0;
  auto within = [&](std::vector<FieldSnapshot> v) {
    const double tol = 1e-9 * std::max(1.0, std::abs(t_max));
    v.erase(std::remove_if(v.begin(), v.end(), [&](const FieldSnapshot& f) { return f.t_s > t_max + tol; }), v.end());
    return v;
  };
  std::vector<FieldSnapshot> snaps = within(read_field_snapshots(run.dir, {"c", "phi", "u", "w"}, {"surface_height"}));
  const bool complete = !snaps.empty();
  std::vector<FieldSnapshot> flow_only;
  if (!complete) {
    flow_only = within(read_field_snapshots(run.dir, {"u", "w"}));
    snaps = within(read_field_snapshots(run.dir, {"c", "phi"}, {"surface_height"}));
  }
  const std::vector<FieldSnapshot>& flow_snaps = complete ? snaps : flow_only;
  c.has_flow = !flow_snaps.empty();
  const bool particles = run.solver == "dem" || run.solver == "lammps";
  std::vector<const diag::Field*> u, w, cf, phi;
  for (const auto& s : flow_snaps) {
    c.snapshot_times.push_back(s.t_s);
    u.push_back(&s.fields.at("u"));
    w.push_back(&s.fields.at("w"));
    if (!complete) continue;
    cf.push_back(&s.fields.at("c"));
    // The continuum's z is the flow depth and its flow incompressible: no solid-fraction weight.
    phi.push_back(particles ? &s.fields.at("phi") : nullptr);
  }
  auto flux_at = [&](double t) {
    return complete ? diag::windowed_convective_flux(c.snapshot_times, cf, w, phi, t, window)
                    : diag::WindowedConvectiveFlux{};
  };
  std::vector<const std::vector<double>*> rows;
  for (const auto& r : run.spacetime.rows()) rows.push_back(&r);
  // The free surface: the snapshots' own /surface_height; DEM and LAMMPS snapshots written
  // without it have their surface in phi.
  std::vector<std::vector<double>> heights, c_bars;
  {
    const double H = run.the_case.length_m("geometry.H");
    for (const auto& s : snaps) {
      std::vector<double> h;
      if (const auto it = s.profiles.find("surface_height"); it != s.profiles.end())
        h = it->second;
      else if (particles)
        h = diag::free_surface_height(s.fields.at("phi"), H);
      if (h.empty()) continue;
      c.surface_times.push_back(s.t_s);
      heights.push_back(std::move(h));
      c_bars.push_back(diag::depth_average(s.fields.at("c"), &s.fields.at("phi")));
    }
  }
  auto surface_at = [&](double t) {
    return c.surface_times.empty() ? diag::WindowedSurface{}
                                   : diag::windowed_surface(c.surface_times, heights, c_bars, t, window);
  };
  diag::WindowedRollOptions ro;
  ro.window = window;
  diag::WindowedBandOptions bo;
  bo.window = window;
  auto bands_at = [&](double t) {
    return rows.empty() ? diag::WindowedBandReport{}
                        : diag::windowed_bands(run.spacetime.times(), rows, run.spacetime.W(), t, bo);
  };
  for (const auto& m : times) {
    ConvectionAt a;
    a.when = m;
    if (c.has_flow) {
      a.rolls = diag::windowed_rolls(c.snapshot_times, u, w, m.t_s, ro);
      a.flux = flux_at(m.t_s);
    }
    a.bands = bands_at(m.t_s);
    a.surface = surface_at(m.t_s);
    c.at.push_back(std::move(a));
  }
  if (c.has_flow && window.width_s > 0) {
    const double t0 = c.snapshot_times.front(), t1 = c.snapshot_times.back(), step = 0.5 * window.width_s;
    for (int j = 0;; ++j) {
      const double t = std::min(t1, t0 + 0.5 * window.width_s + j * step);
      auto r = diag::windowed_rolls(c.snapshot_times, u, w, t, ro);
      // The last windows are shifted inside the run and can repeat the one before.
      if (c.along.empty() || r.window.members != c.along.back().window.members) {
        c.along_bands.push_back(bands_at(r.window.mean_time_s));
        c.along_surface.push_back(surface_at(r.window.mean_time_s));
        c.along_flux.push_back(flux_at(r.window.mean_time_s));
        c.along.push_back(std::move(r));
      }
      if (t >= t1 || t1 - t0 <= window.width_s) break;
    }
  }
  return c;
}

namespace {

Json rolls_json(const diag::WindowedRollReport& r) {
  Json j = Json::object();
  j["snapshots"] = r.snapshots;
  Json win = Json::array();
  if (r.snapshots > 0) {
    win.push_back(r.window.t_begin_s);
    win.push_back(r.window.t_end_s);
  }
  j["window_s"] = win;
  j["mean_time_s"] = r.snapshots > 0 ? Json(r.window.mean_time_s) : Json(nullptr);
  j["noise_known"] = r.noise_known;
  const bool ok = r.noise_known;
  j["count"] = ok ? Json(r.rolls.count()) : Json(nullptr);
  j["max_strength_m2_s"] = ok ? Json(r.rolls.max_strength_m2_s) : Json(nullptr);
  j["max_strength_noise_m2_s"] = ok && r.rolls.count() ? Json(r.max_strength_noise_m2_s()) : Json(nullptr);
  j["alternating"] = ok ? Json(r.rolls.alternating) : Json(nullptr);
  j["streamfunction_residual"] = r.snapshots > 0 ? Json(r.rolls.residual) : Json(nullptr);
  j["flow_rms_m_s"] = r.snapshots > 0 ? Json(r.flow_rms_m_s) : Json(nullptr);
  j["flow_standard_error_m_s"] = ok ? Json(r.flow_standard_error_m_s) : Json(nullptr);
  Json rolls = Json::array();
  for (size_t k = 0; k < r.rolls.rolls.size(); ++k) {
    const auto& x = r.rolls.rolls[k];
    Json e = Json::object();
    e["x_centre_m"] = x.x_centre_m;
    e["z_centre_m"] = x.z_centre_m;
    e["strength_m2_s"] = x.strength_m2_s;
    e["noise_m2_s"] = r.roll_noise_m2_s[k];
    e["sense"] = x.sense;
    rolls.push_back(e);
  }
  j["rolls"] = rolls;
  j["candidates"] = static_cast<int>(r.candidates.size());
  const int s = r.strongest_candidate();
  j["strongest_candidate_m2_s"] = s >= 0 ? Json(r.candidates[static_cast<size_t>(s)].strength_m2_s) : Json(nullptr);
  j["strongest_candidate_noise_m2_s"] =
      s >= 0 && ok ? Json(r.candidate_noise_m2_s[static_cast<size_t>(s)]) : Json(nullptr);
  return j;
}

Json surface_json(const diag::WindowedSurface& w) {
  Json j = Json::object();
  j["snapshots"] = w.snapshots;
  j["noise_known"] = w.noise_known;
  const bool any = w.snapshots > 0;
  j["band_dip_m"] = any ? Json(w.band_dip_m) : Json(nullptr);
  j["band_dip_standard_error_m"] = w.noise_known ? Json(w.band_dip_standard_error_m) : Json(nullptr);
  j["correlation_with_c_bar"] = any ? Json(w.correlation) : Json(nullptr);
  j["correlation_standard_error"] = w.noise_known ? Json(w.correlation_standard_error) : Json(nullptr);
  j["height_rms_m"] = any ? Json(w.rms_m) : Json(nullptr);
  return j;
}

Json bands_json(const diag::WindowedBandReport& b) {
  Json j = Json::object();
  j["rows"] = b.rows;
  j["noise_known"] = b.noise_known;
  j["count"] = b.noise_known ? Json(static_cast<int>(b.large_rich.size())) : Json(nullptr);
  j["c_bar_noise"] = b.noise_known ? Json(b.noise) : Json(nullptr);
  j["max_deviation"] = b.rows > 0 ? Json(b.max_deviation) : Json(nullptr);
  Json centres = Json::array();
  for (const auto& x : b.large_rich) centres.push_back(x.centre_m);
  j["large_rich_centres_m"] = centres;
  return j;
}

}  // namespace

Json convection_json(const RunConvection& c, const diag::NoiseWindow& window) {
  Json j = Json::object();
  j["window_width_s"] = window.width_s;
  j["noise_factor"] = window.noise_factor;
  j["min_snapshots"] = window.min_snapshots;
  j["flow_snapshots"] = static_cast<int>(c.snapshot_times.size());
  j["surface_snapshots"] = static_cast<int>(c.surface_times.size());
  Json at = Json::array();
  for (const auto& a : c.at) {
    Json e = Json::object();
    e["label"] = a.when.label;
    e["t_s"] = a.when.t_s;
    e["rolls"] = rolls_json(a.rolls);
    e["bands"] = bands_json(a.bands);
    e["surface"] = surface_json(a.surface);
    Json f = Json::object();
    f["snapshots"] = a.flux.snapshots;
    f["integral_m2_s"] = a.flux.snapshots > 0 ? Json(a.flux.integral_m2_s) : Json(nullptr);
    f["integral_standard_error_m2_s"] = a.flux.noise_known ? Json(a.flux.integral_standard_error_m2_s) : Json(nullptr);
    Json prof = Json::array();
    for (double x : a.flux.profile_m_s) prof.push_back(x);
    f["profile_m_s"] = prof;
    e["convective_flux"] = f;
    at.push_back(e);
  }
  j["at"] = at;
  return j;
}

}  // namespace granrt::cmd
