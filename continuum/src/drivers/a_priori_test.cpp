// A priori test of the continuum on a particle run (drivers/a_priori_test.hpp).
#include "granrt/continuum/drivers/a_priori_test.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <tuple>
#include <utility>

#include "granrt/continuum/drivers/continuum_model.hpp"
#include "granrt/continuum/drivers/continuum_run.hpp"
#include "granrt/continuum/transport/imex_integrator.hpp"
#include "granrt/diagnostics/convective_flux.hpp"
#include "granrt/diagnostics/free_surface.hpp"
#include "granrt/diagnostics/rolls.hpp"
#include "granrt/diagnostics/segregation.hpp"
#include "granrt/diagnostics/shear_rate.hpp"
#include "granrt/diagnostics/solid_volume_map.hpp"
#include "granrt/diagnostics/species_drift.hpp"
#include "granrt/diagnostics/spacetime.hpp"
#include "granrt/errors.hpp"
#include "granrt/field_snapshots.hpp"
#include "granrt/json.hpp"
#include "granrt/run_directory.hpp"
#include "granrt/run_output.hpp"
#include "granrt/run_record.hpp"
#include "granrt/timeseries.hpp"

namespace granrt::continuum {

namespace {

// Least-squares slope of y(t).
double slope(const std::vector<double>& t, const std::vector<double>& y) {
  double tm = 0, ym = 0;
  for (size_t n = 0; n < t.size(); ++n) tm += t[n] / t.size(), ym += y[n] / t.size();
  double sty = 0, stt = 0;
  for (size_t n = 0; n < t.size(); ++n) sty += (t[n] - tm) * (y[n] - ym), stt += (t[n] - tm) * (t[n] - tm);
  return stt > 0 ? sty / stt : 0.0;
}

// Mean of n samples and its standard error s / sqrt(n) (0 for n < 2).
std::pair<double, double> mean_and_standard_error(const std::vector<double>& x) {
  if (x.empty()) return {0.0, 0.0};
  double m = 0, v = 0;
  for (double a : x) m += a / static_cast<double>(x.size());
  if (x.size() < 2) return {m, 0.0};
  for (double a : x) v += (a - m) * (a - m) / static_cast<double>(x.size() - 1);
  return {m, std::sqrt(v / static_cast<double>(x.size()))};
}

struct SiA {
  double si = 0, a = 0;
};

// SI and the lateral rms of c_bar of a continuum-grid state, as the continuum measures its own
// (phi of the calibrated packing).
SiA measure(const diag::Grid& g, const std::vector<double>& c, const CalibrationFile& cal) {
  diag::Field cf(g), phi(g);
  cf.v = c;
  for (size_t j = 0; j < g.size(); ++j) phi.v[j] = cal.packing.phi(c[j]);
  return {diag::segregation_index(cf, &phi), diag::lateral_rms(diag::depth_average(cf, &phi))};
}

}  // namespace

// The mean of the cell's two z-faces; the wall faces carry no flux, so the bottom and top cells
// take their interior face.
diag::Field cell_segregation_velocity(const ContinuumModel& m, const std::vector<double>& c, double t) {
  const diag::Grid& g = m.grid;
  diag::Field ws(g);
  if (!m.segregation || !m.closures) return ws;
  TransportCoefficients tc;
  tc.resize(g);
  (*m.closures)(c, t, tc);
  auto face = [&](int i, int k) { return tc.ws[static_cast<size_t>(i) + static_cast<size_t>(g.nx) * static_cast<size_t>(k)]; };
  for (int i = 0; i < g.nx; ++i)
    for (int k = 0; k < g.nz; ++k) {
      if (g.nz == 1) ws(i, k) = 0.0;
      else if (k == 0) ws(i, k) = face(i, 1);
      else if (k == g.nz - 1) ws(i, k) = face(i, k);
      else ws(i, k) = 0.5 * (face(i, k) + face(i, k + 1));
    }
  return ws;
}

namespace {

std::vector<DriftBin> drift_bins() {
  std::vector<DriftBin> b(10);
  for (size_t j = 0; j < b.size(); ++j) b[j].lo = 0.1 * j, b[j].hi = 0.1 * (j + 1);
  return b;
}

DriftBin& bin_of(std::vector<DriftBin>& bins, double x) {
  const long j = std::clamp(static_cast<long>(std::floor(x * static_cast<double>(bins.size()))), 0L,
                            static_cast<long>(bins.size()) - 1);
  return bins[static_cast<size_t>(j)];
}

// The bin of x among the 10 c bins starting at `first`.
DriftBin& bin_of_range(std::vector<DriftBin>& bins, size_t first, double x) {
  const long j = std::clamp(static_cast<long>(std::floor(x * 10.0)), 0L, 9L);
  return bins[first + static_cast<size_t>(j)];
}

}  // namespace

void DriftBin::add(double w, double wd, double wc, double wl, bool law_defined) {
  weight += w;
  if (law_defined) {
    law += w * wl;
    law_weight += w;
  }
  run += w * wd;
  run_sq += w * wd * wd;
  continuum += w * wc;
  ++cells;
}

double DriftBin::run_standard_error() const {
  if (cells < 2 || !(weight > 0)) return 0.0;
  const double m = run / weight;
  const double sigma2 = std::max(0.0, run_sq - weight * m * m) / static_cast<double>(cells - 1);
  return std::sqrt(sigma2 / weight);
}

std::vector<APrioriInterval> a_priori_intervals(const std::string& run_dir, const Case& c, const APrioriOptions& o,
                                                const std::vector<std::string>& petsc_args, bool quiet,
                                                DriftTables* tables) {
  if (!(o.window_s > 0) || !std::isfinite(o.window_s)) throw InputError("apriori: --window must be > 0 (s)");
  const double every = o.every_s > 0 ? o.every_s : o.window_s;
  const RunRecord rec = load_run(run_dir);
  const bool flow_depth_grid = rec.solver == "continuum";  // its z is the flow depth: no dilation, no voids
  const auto snaps = read_field_snapshots(run_dir, {"c", "phi", "u", "w"}, {},
                                          {"w_large", "w_small", "n_large", "n_small", "v", "szz"});
  if (snaps.size() < 3)
    throw InputError("apriori: " + run_dir + " has " + std::to_string(snaps.size()) +
                     " field snapshots with c, phi, u and w; at least 3 are needed");
  const diag::Grid rg = snaps.front().fields.at("c").grid;
  const double H = c.length_m("geometry.H");

  ContinuumModel model(c, petsc_args);
  Case c_off = c;
  c_off.set("continuum.model.segregation", Value(false));
  ContinuumModel model_off(c_off, petsc_args);
  const diag::Grid& g = model.grid;
  if (std::fabs(g.W - rg.W) > 1e-6 * g.W)
    throw InputError("apriori: the run is " + std::to_string(rg.W) + " m wide, the case " + std::to_string(g.W) +
                     " m (geometry.W)");

  std::vector<double> times;
  for (const auto& s : snaps) times.push_back(s.t_s);
  const double spacing = output_spacing(snaps);  // a snapshot's drift needs the previous output as its start
  auto phi_of = [&](const FieldSnapshot& s) { return flow_depth_grid ? diag::Field(rg, 1.0) : s.fields.at("phi"); };
  auto mapped = [&](const FieldSnapshot& s) {
    try {
      return diag::map_by_solid_volume(s.fields.at("c"), phi_of(s), g);
    } catch (const std::invalid_argument& e) {
      throw InputError("apriori: the snapshot at t = " + std::to_string(s.t_s) + " s cannot be mapped (" + e.what() + ")");
    }
  };

  if (tables) {
    tables->by_c = drift_bins();
    tables->by_height = drift_bins();
    tables->by_height_and_c.clear();
    for (int zb = 0; zb < 5; ++zb) {
      const auto row = drift_bins();
      tables->by_height_and_c.insert(tables->by_height_and_c.end(), row.begin(), row.end());
    }
  }
  // The solid-height fraction zeta of the run's cells is the sampled field zeta(z) = z / H.
  diag::Field zeta_c(g);
  for (int i = 0; i < g.nx; ++i)
    for (int k = 0; k < g.nz; ++k) zeta_c(i, k) = g.z(k) / g.H;

  std::vector<APrioriInterval> out;
  for (int j = 0;; ++j) {
    const double t0 = times.front() + j * every, t1 = t0 + o.window_s;
    if (t1 > times.back() + 1e-9) break;
    std::vector<size_t> members;
    for (size_t n = 0; n < times.size(); ++n)
      if (times[n] >= t0 - 1e-9 && times[n] <= t1 + 1e-9) members.push_back(n);
    if (members.size() < 3) continue;
    APrioriInterval iv;
    iv.t_begin_s = times[members.front()];
    iv.t_end_s = times[members.back()];
    iv.snapshots = static_cast<int>(members.size());

    // The run's surface over the interval: the mean phi's (free_surface.hpp).
    diag::Field phi_mean(rg);
    for (size_t n : members) {
      const diag::Field p = phi_of(snaps[n]);
      for (size_t q = 0; q < rg.size(); ++q) phi_mean.v[q] += p.v[q] / members.size();
    }
    std::vector<double> h(static_cast<size_t>(rg.nx), H);
    if (!flow_depth_grid) {
      const auto hs = diag::free_surface_height(phi_mean, H);
      if (hs.empty()) throw InputError("apriori: no free surface in the run's phi over " + std::to_string(iv.t_begin_s) + "-" +
                                       std::to_string(iv.t_end_s) + " s (the field grid does not hold the flow)");
      h = hs;
    }
    iv.depth_ratio = 0;
    for (double x : h) iv.depth_ratio += x / H / rg.nx;
    std::vector<char> below(rg.size(), 0);
    for (int i = 0; i < rg.nx; ++i)
      for (int k = 0; k < rg.nz; ++k) below[rg.index(i, k)] = flow_depth_grid || rg.z(k) < h[static_cast<size_t>(i)];

    // 1. Stokes response, snapshot by snapshot.
    iv.psi_run = diag::Field(rg);
    iv.psi_continuum = diag::Field(rg);
    iv.c_run = diag::Field(rg);
    diag::Field u_run_mean(rg), w_run_mean(rg), u_cont_mean(rg), w_cont_mean(rg);
    double num = 0, den = 0, flux_cont = 0;
    std::vector<double> flux_run;
    std::vector<double> ratios, run_times, si_run, a_run;
    std::vector<std::vector<double>> states;
    iv.ws_run = diag::Field(rg);
    iv.ws_continuum = diag::Field(rg);
    diag::Field ws_weight(rg);
    std::vector<double> drift_snapshot_means;
    double drift_w = 0, drift_d = 0, drift_c = 0, drift_l = 0, drift_lw = 0;  // drift_lw: the law's weight
    for (size_t n : members) {
      const FieldSnapshot& s = snaps[n];
      const diag::Field cm = mapped(s);
      FaceVelocity uw(g);
      model.flow.solve(cm.v, uw);
      diag::Field uc(g), wc(g);
      model.flow.last_flow().centre_velocity(uc.v, wc.v);
      // The continuum's velocity at the run's cells: u as it is, w scaled by h/H (the same
      // streamfunction shape over the dilated depth h: u_D = u_C, w_D = (h/H) w_C).
      const diag::Field phi_s = phi_of(s);
      diag::Field u_c = diag::sample_by_solid_height(uc, phi_s, 0.0, std::nan(""));
      diag::Field w_c = diag::sample_by_solid_height(wc, phi_s, 0.0, 0.0);
      diag::Field psi_c = diag::sample_by_solid_height(diag::streamfunction(uc, wc).psi, phi_s, 0.0, 0.0);
      for (int i = 0; i < rg.nx; ++i)
        for (int k = 0; k < rg.nz; ++k) {
          psi_c(i, k) *= h[static_cast<size_t>(i)] / H;
          w_c(i, k) *= h[static_cast<size_t>(i)] / H;
        }
      const diag::Field& u_d = s.fields.at("u");
      const diag::Field& w_d = s.fields.at("w");
      const diag::Field psi_d = diag::streamfunction(u_d, w_d).psi;
      double nn = 0, dd = 0;
      for (size_t q = 0; q < rg.size(); ++q) {
        if (!below[q]) continue;
        nn += u_d.v[q] * u_c.v[q] + w_d.v[q] * w_c.v[q];
        dd += u_c.v[q] * u_c.v[q] + w_c.v[q] * w_c.v[q];
      }
      num += nn;
      den += dd;
      const diag::Field phi_f = flow_depth_grid ? diag::Field(rg, 1.0) : phi_s;
      flux_run.push_back(diag::convective_flux(s.fields.at("c"), w_d, &phi_f).integral_m2_s);
      flux_cont += diag::convective_flux(s.fields.at("c"), w_c, &phi_f).integral_m2_s / members.size();
      if (dd > 0) ratios.push_back(nn / dd);
      for (size_t q = 0; q < rg.size(); ++q) {
        u_run_mean.v[q] += u_d.v[q] / members.size();
        w_run_mean.v[q] += w_d.v[q] / members.size();
        u_cont_mean.v[q] += u_c.v[q] / members.size();
        w_cont_mean.v[q] += w_c.v[q] / members.size();
        iv.psi_run.v[q] += psi_d.v[q] / members.size();
        iv.psi_continuum.v[q] += psi_c.v[q] / members.size();
        iv.c_run.v[q] += s.fields.at("c").v[q] / members.size();
      }
      // 3. Segregation drift over the interval this snapshot closes, against the state the grains
      // started in (the previous snapshot): binning by the end state would select cells by the
      // displacements being measured (a cell that large grains left ends small-rich).
      const bool has_start = n > 0 && s.t_s - times[n - 1] <= 1.5 * spacing;
      if (has_start && s.fields.count("w_large") && s.fields.count("n_small")) {
        const FieldSnapshot& s0 = snaps[n - 1];
        const diag::Field& c0 = s0.fields.at("c");
        const diag::Field phi0 = phi_of(s0);
        diag::SpeciesDrift sd{s.fields.at("w_large"), s.fields.at("w_small"), s.fields.at("n_large"),
                              s.fields.at("n_small"), {}, {}, {}, {}, 0.0};
        const diag::Field ws_c = diag::sample_by_solid_height(cell_segregation_velocity(model, mapped(s0).v, s0.t_s), phi0,
                                                              std::nan(""), std::nan(""));
        const diag::Field zeta = diag::sample_by_solid_height(zeta_c, phi0, 0.0, 1.0);
        // The law at the run's own local shear rate and normal stress (calibration/cell_drift_samples.hpp).
        const bool law_here = s0.fields.count("v") && s0.fields.count("szz");
        const SegregationVelocity& law = model.calibration.segregation;
        // The law's column term reads the column's SI: that of the state mapped on the continuum grid.
        std::vector<double> column_drift;
        if (law_here && law.has_column_term()) {
          const diag::Field cm = mapped(s0);
          diag::Field phi_m(cm.grid);
          for (size_t q = 0; q < cm.v.size(); ++q) phi_m.v[q] = model.calibration.packing.phi(std::clamp(cm.v[q], 0.0, 1.0));
          for (double si : diag::column_segregation_index(cm, &phi_m)) column_drift.push_back(law.column_drift(si, model.material));
        }
        auto law_at = [&](int i, int k) {
          if (!law_here) return 0.0;
          const double gd = diag::shear_rate(s0.fields.at("v"), i, k);
          const double p = std::max(0.0, s0.fields.at("szz")(i, k));
          double w = law.w_s(std::clamp(c0(i, k), 0.0, 1.0), gd, p, model.material);
          w += law.wall_drift(zeta(i, k) * H, model.material);  // the height above the base, solid-volume coordinate
          if (!column_drift.empty()) {
            const int nxc = static_cast<int>(column_drift.size());
            w += column_drift[static_cast<size_t>(std::min(nxc - 1, static_cast<int>(rg.x(i) / rg.W * nxc)))];
          }
          return w;
        };
        if (law_here) iv.drift_law_defined = true;
        double sw = 0, swd = 0;
        for (int i = 0; i < rg.nx; ++i)
          for (int k = 0; k < rg.nz; ++k) {
            const size_t q = rg.index(i, k);
            if (!below[q]) continue;
            const diag::CellDrift cd = diag::relative_drift(sd, i, k);
            if (!(cd.weight > 0)) continue;
            sw += cd.weight;
            swd += cd.weight * cd.w_s;
            drift_c += cd.weight * ws_c.v[q];
            const double wl = law_at(i, k);
            if (law_here) {
              drift_l += cd.weight * wl;
              drift_lw += cd.weight;
            }
            iv.ws_run.v[q] += cd.weight * cd.w_s;
            iv.ws_continuum.v[q] += cd.weight * ws_c.v[q];
            ws_weight.v[q] += cd.weight;
            if (tables) {
              bin_of(tables->by_c, c0.v[q]).add(cd.weight, cd.w_s, ws_c.v[q], wl, law_here);
              bin_of(tables->by_height, zeta.v[q]).add(cd.weight, cd.w_s, ws_c.v[q], wl, law_here);
              const size_t zb = static_cast<size_t>(std::clamp(static_cast<int>(zeta.v[q] * 5), 0, 4));
              bin_of_range(tables->by_height_and_c, 10 * zb, c0.v[q]).add(cd.weight, cd.w_s, ws_c.v[q], wl, law_here);
            }
          }
        if (sw > 0) {
          drift_w += sw;
          drift_d += swd;
          drift_snapshot_means.push_back(swd / sw);
        }
      }
      const SiA m = measure(g, cm.v, model.calibration);
      run_times.push_back(s.t_s);
      si_run.push_back(m.si);
      a_run.push_back(m.a);
      states.push_back(cm.v);
    }
    iv.projection_run = num;
    iv.projection_continuum = den;
    std::tie(iv.flux_run_m2_s, iv.flux_run_standard_error_m2_s) = mean_and_standard_error(flux_run);
    iv.flux_continuum_m2_s = flux_cont;
    iv.response_defined = den > 0 && ratios.size() >= 2;
    if (iv.response_defined) {
      iv.mobility_ratio = num / den;
      iv.mobility_ratio_standard_error = mean_and_standard_error(ratios).second;
      double dc = 0, cc = 0, rr = 0;
      for (size_t q = 0; q < rg.size(); ++q) {
        if (!below[q]) continue;
        dc += u_run_mean.v[q] * u_cont_mean.v[q] + w_run_mean.v[q] * w_cont_mean.v[q];
        cc += u_cont_mean.v[q] * u_cont_mean.v[q] + w_cont_mean.v[q] * w_cont_mean.v[q];
        rr += u_run_mean.v[q] * u_run_mean.v[q] + w_run_mean.v[q] * w_run_mean.v[q];
        iv.psi_max_run_m2_s = std::max(iv.psi_max_run_m2_s, std::fabs(iv.psi_run.v[q]));
        iv.psi_max_continuum_m2_s = std::max(iv.psi_max_continuum_m2_s, std::fabs(iv.psi_continuum.v[q]));
      }
      iv.correlation = cc > 0 && rr > 0 ? dc / std::sqrt(cc * rr) : 0.0;
    }

    for (size_t q = 0; q < rg.size(); ++q)
      if (ws_weight.v[q] > 0) {
        iv.ws_run.v[q] /= ws_weight.v[q];
        iv.ws_continuum.v[q] /= ws_weight.v[q];
      }
    iv.drift_weight = drift_w;
    iv.drift_defined = drift_w > 0 && drift_snapshot_means.size() >= 2;
    if (iv.drift_defined) {
      iv.drift_run_m_s = drift_d / drift_w;
      iv.drift_continuum_m_s = drift_c / drift_w;
      iv.drift_law_run_state_m_s = drift_lw > 0 ? drift_l / drift_lw : 0.0;
      iv.drift_run_standard_error_m_s = mean_and_standard_error(drift_snapshot_means).second;
      if (iv.drift_continuum_m_s != 0) {
        iv.drift_ratio = iv.drift_run_m_s / iv.drift_continuum_m_s;
        iv.drift_ratio_standard_error = iv.drift_run_standard_error_m_s / std::fabs(iv.drift_continuum_m_s);
      }
    }

    // 2. Tendency from the state at t_begin, with and without segregation.
    iv.si_run = si_run.front();
    iv.a_run = a_run.front();
    iv.si_rate_run = slope(run_times, si_run);
    iv.a_rate_run = slope(run_times, a_run);
    for (int variant = 0; variant < 2; ++variant) {
      ContinuumModel& m = variant == 0 ? model : model_off;
      ImexIntegrator integ(m.problem, m.imex);
      integ.initialize(run_times.front(), states.front());
      std::vector<double> si, a;
      for (size_t n = 0; n < run_times.size(); ++n) {
        if (n > 0) integ.advance(run_times[n]);
        const SiA x = measure(g, integ.state(), m.calibration);
        si.push_back(x.si);
        a.push_back(x.a);
      }
      (variant == 0 ? iv.si_rate_continuum : iv.si_rate_no_segregation) = slope(run_times, si);
      (variant == 0 ? iv.a_rate_continuum : iv.a_rate_no_segregation) = slope(run_times, a);
    }
    if (!quiet) {
      std::ostringstream os;
      os.precision(3);
      os << "[apriori] " << iv.t_begin_s << "-" << iv.t_end_s << " s (" << iv.snapshots << " snapshots): mobility ratio "
         << iv.mobility_ratio << " +- " << iv.mobility_ratio_standard_error << " (r " << iv.correlation << "), dSI/dt run "
         << iv.si_rate_run << " continuum " << iv.si_rate_continuum << " without segregation " << iv.si_rate_no_segregation
         << " 1/s";
      if (iv.drift_defined)
        os << "; drift run " << iv.drift_run_m_s << " +- " << iv.drift_run_standard_error_m_s << " continuum "
           << iv.drift_continuum_m_s << " m/s (ratio " << iv.drift_ratio << ")";
      if (iv.drift_law_defined) os << ", law at the run's shear rate and stress " << iv.drift_law_run_state_m_s << " m/s";
      os << "\n";
      std::cout << os.str() << std::flush;
    }
    out.push_back(std::move(iv));
  }
  if (out.empty())
    throw InputError("apriori: no interval of " + std::to_string(o.window_s) + " s with 3 snapshots fits in the run's " +
                     std::to_string(times.front()) + "-" + std::to_string(times.back()) + " s");
  return out;
}

int run_a_priori(const std::string& run_dir, const std::vector<std::string>& sets, const APrioriOptions& o,
                 const RunOptions& run) {
  namespace fs = std::filesystem;
  const std::string case_file = (fs::path(run_dir) / "case.resolved.toml").string();
  if (!fs::is_regular_file(case_file)) throw InputError("apriori: " + run_dir + " is not a run directory (no case.resolved.toml)");
  const Case c = load_case(case_file, sets);
  check_continuum_inputs(c);
  DriftTables tables;
  const auto intervals = a_priori_intervals(run_dir, c, o, run.petsc_args, run.quiet, &tables);

  RunDirectory dir(run.out_dir.empty() ? RunDirectory::default_path(c, "apriori") : run.out_dir, run.force);
  dir.write_case(c);
  dir.log("granrt apriori: the continuum (calibration " + c.str("continuum.calibration") + ", " +
          std::to_string(c.integer("continuum.nx")) + " x " + std::to_string(c.integer("continuum.nz")) +
          ") on the states of " + run_dir + ", intervals of " + std::to_string(o.window_s) + " s");
  const diag::Grid rg = intervals.front().psi_run.grid;
  RunOutput out(dir, c, rg, "apriori");
  TimeSeries series({"t", "t_end", "snapshots", "mobility_ratio", "mobility_ratio_standard_error", "correlation",
                     "psi_max_run_m2_s", "psi_max_continuum_m2_s", "depth_ratio", "si_run", "si_rate_run",
                     "si_rate_continuum", "si_rate_no_segregation", "lateral_rms_run", "lateral_rms_rate_run",
                     "lateral_rms_rate_continuum", "lateral_rms_rate_no_segregation", "convective_flux_run_m2_s",
                     "convective_flux_run_standard_error_m2_s", "convective_flux_continuum_m2_s", "drift_run_m_s",
                     "drift_run_standard_error_m_s", "drift_continuum_m_s", "drift_ratio", "drift_ratio_standard_error",
                     "drift_law_run_state_m_s"});
  Json list = Json::array();
  double pooled_num = 0, pooled_den = 0;
  std::vector<double> interval_ratios, drift_ratios;
  double drift_w = 0, drift_d = 0, drift_c = 0, drift_l = 0;
  bool law_defined = true;
  for (const auto& iv : intervals) {
    series.add_row({iv.t_begin_s, iv.t_end_s, static_cast<double>(iv.snapshots), iv.mobility_ratio,
                    iv.mobility_ratio_standard_error, iv.correlation, iv.psi_max_run_m2_s, iv.psi_max_continuum_m2_s,
                    iv.depth_ratio, iv.si_run, iv.si_rate_run, iv.si_rate_continuum, iv.si_rate_no_segregation, iv.a_run,
                    iv.a_rate_run, iv.a_rate_continuum, iv.a_rate_no_segregation, iv.flux_run_m2_s,
                    iv.flux_run_standard_error_m2_s, iv.flux_continuum_m2_s, iv.drift_run_m_s,
                    iv.drift_run_standard_error_m_s, iv.drift_continuum_m_s, iv.drift_ratio, iv.drift_ratio_standard_error,
                    iv.drift_law_run_state_m_s});
    out.write_fields(0.5 * (iv.t_begin_s + iv.t_end_s),
                     {{"psi_run", &iv.psi_run}, {"psi_continuum", &iv.psi_continuum}, {"c", &iv.c_run},
                      {"ws_run", &iv.ws_run}, {"ws_continuum", &iv.ws_continuum}});
    Json e = Json::object();
    e["t_begin_s"] = iv.t_begin_s;
    e["t_end_s"] = iv.t_end_s;
    e["snapshots"] = iv.snapshots;
    e["mobility_ratio"] = iv.response_defined ? Json(iv.mobility_ratio) : Json(nullptr);
    e["mobility_ratio_standard_error"] = iv.response_defined ? Json(iv.mobility_ratio_standard_error) : Json(nullptr);
    e["correlation"] = iv.response_defined ? Json(iv.correlation) : Json(nullptr);
    e["psi_max_run_m2_s"] = iv.psi_max_run_m2_s;
    e["psi_max_continuum_m2_s"] = iv.psi_max_continuum_m2_s;
    e["depth_ratio"] = iv.depth_ratio;
    e["si_run"] = iv.si_run;
    e["si_rate_run_1_s"] = iv.si_rate_run;
    e["si_rate_continuum_1_s"] = iv.si_rate_continuum;
    e["si_rate_no_segregation_1_s"] = iv.si_rate_no_segregation;
    e["lateral_rms_run"] = iv.a_run;
    e["lateral_rms_rate_run_1_s"] = iv.a_rate_run;
    e["lateral_rms_rate_continuum_1_s"] = iv.a_rate_continuum;
    e["lateral_rms_rate_no_segregation_1_s"] = iv.a_rate_no_segregation;
    e["convective_flux_run_m2_s"] = iv.flux_run_m2_s;
    e["convective_flux_run_standard_error_m2_s"] = iv.flux_run_standard_error_m2_s;
    e["convective_flux_continuum_m2_s"] = iv.flux_continuum_m2_s;
    e["drift_run_m_s"] = iv.drift_defined ? Json(iv.drift_run_m_s) : Json(nullptr);
    e["drift_run_standard_error_m_s"] = iv.drift_defined ? Json(iv.drift_run_standard_error_m_s) : Json(nullptr);
    e["drift_continuum_m_s"] = iv.drift_defined ? Json(iv.drift_continuum_m_s) : Json(nullptr);
    e["drift_ratio"] = iv.drift_defined && iv.drift_continuum_m_s != 0 ? Json(iv.drift_ratio) : Json(nullptr);
    e["drift_ratio_standard_error"] =
        iv.drift_defined && iv.drift_continuum_m_s != 0 ? Json(iv.drift_ratio_standard_error) : Json(nullptr);
    e["drift_law_run_state_m_s"] = iv.drift_defined && iv.drift_law_defined ? Json(iv.drift_law_run_state_m_s) : Json(nullptr);
    list.push_back(e);
    if (iv.drift_defined) {
      drift_w += iv.drift_weight;
      drift_d += iv.drift_weight * iv.drift_run_m_s;
      drift_c += iv.drift_weight * iv.drift_continuum_m_s;
      drift_l += iv.drift_weight * iv.drift_law_run_state_m_s;
      law_defined = law_defined && iv.drift_law_defined;
      if (iv.drift_continuum_m_s != 0) drift_ratios.push_back(iv.drift_ratio);
    }
    if (iv.response_defined) {
      pooled_num += iv.projection_run;
      pooled_den += iv.projection_continuum;
      interval_ratios.push_back(iv.mobility_ratio);
    }
  }
  out.update(series, diag::SpaceTime(rg.W));
  Json s = Json::object();
  s["solver"] = "apriori";
  s["run"] = fs::absolute(run_dir).string();
  s["calibration"] = c.str("continuum.calibration");
  s["window_s"] = o.window_s;
  s["every_s"] = o.every_s > 0 ? o.every_s : o.window_s;
  // Pooled over the intervals: sum of projections over sum of norms; its standard error from
  // the scatter of the interval ratios (each interval's grain noise independent).
  const bool pooled = pooled_den > 0 && interval_ratios.size() >= 2;
  const double se = mean_and_standard_error(interval_ratios).second;
  s["mobility_ratio_pooled"] = pooled ? Json(pooled_num / pooled_den) : Json(nullptr);
  s["mobility_ratio_pooled_standard_error"] = pooled ? Json(se) : Json(nullptr);
  // The drift ratio pooled likewise (sum of weighted run drifts over sum of weighted continuum drifts),
  // and the pooled tables by c and by solid height.
  const bool drift_pooled = drift_w > 0 && drift_c != 0 && drift_ratios.size() >= 2;
  s["drift_ratio_pooled"] = drift_pooled ? Json(drift_d / drift_c) : Json(nullptr);
  s["drift_ratio_pooled_standard_error"] = drift_pooled ? Json(mean_and_standard_error(drift_ratios).second) : Json(nullptr);
  // The run's drift over the law at its own shear rate and stress: the law's error alone.
  s["drift_ratio_law_at_run_state_pooled"] = drift_pooled && law_defined && drift_l != 0 ? Json(drift_d / drift_l) : Json(nullptr);
  auto table = [&](const std::vector<DriftBin>& bins, const char* what, const std::string& file) {
    Json rows = Json::array();
    std::ostringstream csv;
    csv.precision(8);
    csv << what << "_lo," << what << "_hi,cells,weight,drift_run_m_s,drift_run_standard_error_m_s,drift_continuum_m_s,"
           "drift_law_run_state_m_s\n";
    for (const DriftBin& b : bins) {
      if (b.cells == 0) continue;
      Json r = Json::object();
      r[std::string(what) + "_lo"] = b.lo;
      r[std::string(what) + "_hi"] = b.hi;
      r["cells"] = b.cells;
      r["drift_run_m_s"] = b.run_mean();
      r["drift_run_standard_error_m_s"] = b.run_standard_error();
      r["drift_continuum_m_s"] = b.continuum_mean();
      r["drift_law_run_state_m_s"] = b.law_mean();
      rows.push_back(r);
      csv << b.lo << "," << b.hi << "," << b.cells << "," << b.weight << "," << b.run_mean() << ","
          << b.run_standard_error() << "," << b.continuum_mean() << "," << b.law_mean() << "\n";
    }
    if (drift_w > 0) dir.write_text(file, csv.str());
    return rows;
  };
  s["drift_by_c"] = table(tables.by_c, "c", "drift_by_c.csv");
  s["drift_by_height"] = table(tables.by_height, "zeta", "drift_by_height.csv");
  if (drift_w > 0) {
    std::ostringstream csv;
    csv.precision(8);
    csv << "zeta_lo,zeta_hi,c_lo,c_hi,cells,weight,drift_run_m_s,drift_run_standard_error_m_s,drift_continuum_m_s,"
           "drift_law_run_state_m_s\n";
    for (size_t j = 0; j < tables.by_height_and_c.size(); ++j) {
      const DriftBin& b = tables.by_height_and_c[j];
      if (b.cells == 0) continue;
      csv << 0.2 * static_cast<double>(j / 10) << "," << 0.2 * static_cast<double>(j / 10 + 1) << "," << b.lo << "," << b.hi
          << "," << b.cells << "," << b.weight << "," << b.run_mean() << "," << b.run_standard_error() << ","
          << b.continuum_mean() << "," << b.law_mean() << "\n";
    }
    dir.write_text("drift_by_height_and_c.csv", csv.str());
  }
  s["intervals"] = list;
  out.finish(s, false);
  if (!make_figures(dir.path(), "plot_apriori.py")) dir.log("figures: not made (see stderr)");
  if (!run.quiet && pooled)
    std::cout << "[apriori] mobility ratio (pooled over " << interval_ratios.size() << " intervals) "
              << pooled_num / pooled_den << " +- " << se << "; written to " << dir.path() << "\n";
  if (!run.quiet && drift_pooled)
    std::cout << "[apriori] drift ratio (pooled over " << drift_ratios.size() << " intervals) " << drift_d / drift_c
              << " +- " << mean_and_standard_error(drift_ratios).second << "\n";
  return kExitOk;
}

}  // namespace granrt::continuum
