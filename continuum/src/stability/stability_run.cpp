// `granrt stability`: run directory, HDF5, summary and figures (see stability_run.hpp).
#include "granrt/continuum/stability/stability_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "granrt/continuum/stability/column_model.hpp"
#include "granrt/continuum/stability/stability_analysis.hpp"
#include "granrt/diagnostics/onset.hpp"
#include "granrt/diagnostics/spacetime.hpp"
#include "granrt/errors.hpp"
#include "granrt/h5_file.hpp"
#include "granrt/json.hpp"
#include "granrt/progress.hpp"
#include "granrt/run_directory.hpp"
#include "granrt/run_output.hpp"
#include "granrt/signals.hpp"
#include "granrt/timeseries.hpp"
#include "granrt/version.hpp"

namespace fs = std::filesystem;

namespace granrt::continuum::stability {

namespace {

std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0, double e = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c, d, e);
  return buf;
}

void write_h5(const std::string& path, const StabilityResult& r, const Case& c, const StabilitySettings& s) {
  H5File h(path);
  const size_t nt = r.times.size(), nk = r.times.front().dispersion.k.size(), nz = r.z_samples.size();
  std::vector<double> t, si, smax, simax, kmax, lmax, interior, k, sig, sigi;
  for (const auto& f : r.times) {
    t.push_back(f.t);
    si.push_back(f.si);
    smax.push_back(f.dispersion.sigma_max);
    simax.push_back(f.dispersion.sigma_max_imag);
    kmax.push_back(f.dispersion.k_max);
    lmax.push_back(f.dispersion.lambda_max_over_H);
    interior.push_back(f.dispersion.interior ? 1.0 : 0.0);
    k.insert(k.end(), f.dispersion.k.begin(), f.dispersion.k.end());
    sig.insert(sig.end(), f.dispersion.sigma.begin(), f.dispersion.sigma.end());
    sigi.insert(sigi.end(), f.dispersion.sigma_imag.begin(), f.dispersion.sigma_imag.end());
  }
  h.write("/t", t, {nt});
  h.write("/si", si, {nt});
  h.write("/k", k, {nt, nk});
  h.write("/sigma", sig, {nt, nk});
  h.write("/sigma_imag", sigi, {nt, nk});
  h.write("/sigma_max", smax, {nt});
  h.write("/sigma_max_imag", simax, {nt});
  h.write("/k_max", kmax, {nt});
  h.write("/lambda_max_over_H", lmax, {nt});
  h.write("/interior", interior, {nt});
  h.write("/accumulated_growth", r.accumulated, {nt});
  h.write("/z", r.z_samples, {nz});
  auto block = [&](const std::string& name, std::vector<double> ProfileSamples::*field) {
    std::vector<double> v;
    for (const auto& f : r.times) v.insert(v.end(), (f.samples.*field).begin(), (f.samples.*field).end());
    h.write(name, v, {nt, nz});
  };
  block("/base/c", &ProfileSamples::c);
  block("/base/rho", &ProfileSamples::rho);
  block("/base/eta", &ProfileSamples::eta);
  block("/base/gammadot", &ProfileSamples::gammadot);
  block("/mode/c_re", &ProfileSamples::c_re);
  block("/mode/c_im", &ProfileSamples::c_im);
  block("/mode/psi_re", &ProfileSamples::psi_re);
  block("/mode/psi_im", &ProfileSamples::psi_im);
  block("/mode/w_re", &ProfileSamples::w_re);
  block("/mode/w_im", &ProfileSamples::w_im);
  h.write_attribute("/", "solver", std::string("stability"));
  h.write_attribute("/", "granrt_version", std::string(kVersionString));
  h.write_attribute("/", "case_name", c.name);
  h.write_attribute("/", "H", c.length_m("geometry.H"));
  h.write_attribute("/", "t_end", s.t_end);
  h.write_attribute("/", "noise_amplitude", s.noise_amplitude);
  h.write_attribute("/", "onset_threshold", s.onset_threshold);
  h.write_attribute("/", "onset_time_s", r.onset_time_s ? *r.onset_time_s : -1.0);
  h.write_attribute("/", "wavelength_over_H", r.wavelength_over_H ? *r.wavelength_over_H : -1.0);
  h.write_attribute("/", "n_cheb", static_cast<double>(s.freeze.n_cheb));
  h.write_attribute("/", "accumulation", std::string(s.accumulate_positive ? "positive" : "signed"));
  h.close();
}

}  // namespace

namespace {
// Debian's python3 (python3-matplotlib, python3-h5py) lives in /usr/bin; a python3 earlier on PATH
// (pyenv, venv) may lack them. The scripts are found next to calibration/ in the source tree.
bool run_plot_script(const std::string& name, const char* env, const std::string& run_dir) {
  std::string py = "/usr/bin/python3";
  if (!fs::exists(py)) py = "python3";
  std::string script = std::string(GRANRT_CALIBRATION_SOURCE_DIR) + "/../scripts/" + name;
  if (const char* e = std::getenv(env)) script = e;
  if (!fs::exists(script)) {
    std::cerr << "granrt: figures skipped: plotting script " << script << " not found\n";
    return false;
  }
  if (std::system((py + " -c 'import matplotlib, h5py' >/dev/null 2>&1").c_str()) != 0) {
    std::cerr << "granrt: figures skipped: " << py << " lacks matplotlib/h5py (install python3-matplotlib python3-h5py)\n";
    return false;
  }
  std::error_code ec;
  fs::create_directories(fs::path(run_dir) / "figures", ec);
  const std::string cmd = py + " '" + script + "' '" + run_dir + "' > '" + run_dir + "/figures/plot.log' 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    std::cerr << "granrt: figures failed; see " << run_dir << "/figures/plot.log\n";
    return false;
  }
  return true;
}
}  // namespace

bool make_stability_figures(const std::string& run_dir) {
  return run_plot_script("plot_stability.py", "GRANRT_STABILITY_PLOT_SCRIPT", run_dir);
}

bool make_map_figures(const std::string& map_dir) {
  return run_plot_script("plot_map.py", "GRANRT_MAP_PLOT_SCRIPT", map_dir);
}

int run_stability(const Case& c, const RunOptions& options) {
  // Everything that can be wrong with the input is found before the directory is touched.
  const StabilitySettings s = StabilitySettings::from_case(c);
  s.validate();
  const ColumnModel model = ColumnModel::from_case(c);
  const auto wall0 = std::chrono::steady_clock::now();

  RunDirectory dir(options.out_dir.empty() ? RunDirectory::default_path(c, "stability") : options.out_dir, options.force);
  dir.write_case(c);
  install_interrupt_handlers();
  auto say = [&](const std::string& line) {
    dir.log(line);
    if (!options.quiet) std::cout << line << "\n";
  };
  say("[stability] case " + c.name + "; calibration " + model.calibration.describe());
  say(fmt("[stability] H = %.6g m, n_cheb = %.0f, n_k = %.0f, n_times = %.0f, base_nz = %.0f", model.H, s.freeze.n_cheb,
          s.dispersion.n_k, s.n_times, s.base_nz));
  Progress progress("stability", 0, s.t_end, c.real("run.progress_interval_s"), options.quiet, "times/s");
  AnalysisOptions ao;
  ao.eigenfunctions = true;
  ao.on_time = [&](size_t j, size_t n, const FrozenTimeResult& f) {
    dir.log(fmt("t = %.6g s  SI = %.6f  sigma_max = %.6e 1/s  lambda_max/H = %.5f", f.t, f.si, f.dispersion.sigma_max,
                f.dispersion.lambda_max_over_H) +
            (f.dispersion.interior ? "" : "  (at the end of the wavelength range)") + (f.cheb_mapped ? "  [clustered]" : ""));
    progress.update(f.t, static_cast<double>(j + 1));
    (void)n;
    return !interrupt_requested();
  };
  const StabilityResult r = analyse_stability(c, s, ao);

  // Time series (one row per frozen time) and data.h5 through the common RunOutput.
  diag::Grid grid;
  grid.nx = 1;
  grid.nz = s.base_nz;
  grid.W = c.length_m("geometry.W");
  grid.H = model.H;
  RunOutput out(dir, c, grid, "stability");
  TimeSeries ts({"t", "si", "sigma_max_per_s", "k_max_per_m", "lambda_max_over_H", "accumulated_growth", "linear_amplitude"});
  const double cap = std::log(10 * s.onset_threshold / s.noise_amplitude);
  for (size_t j = 0; j < r.times.size(); ++j) {
    const auto& f = r.times[j];
    ts.add_row({f.t, f.si, f.dispersion.sigma_max, f.dispersion.k_max, f.dispersion.lambda_max_over_H, r.accumulated[j],
                s.noise_amplitude * std::exp(std::min(r.accumulated[j], cap))});
  }
  out.update(ts, diag::SpaceTime(grid.W));
  write_h5(dir.file("stability.h5"), r, c, s);

  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  Json j = Json::object();
  j["solver"] = "stability";
  j["case"] = c.name;
  j["case_hash"] = c.hash({"run.", "title", "description"});
  j["granrt_version"] = std::string(kVersionString);
  j["seed"] = c.integer("initial.seed");
  j["interrupted"] = r.interrupted;
  j["calibration"] = model.calibration.describe();
  const auto t = ts.column("t"), si = ts.column("si");
  j["t_end_s"] = t.back();
  j["si"]["initial"] = si.front();
  const size_t imax = static_cast<size_t>(std::max_element(si.begin(), si.end()) - si.begin());
  j["si"]["max"] = si[imax];
  j["si"]["t_max_s"] = t[imax];
  j["si"]["final"] = diag::tail_mean(t, si, c.real("diagnostics.final_window"));
  j["unstable"] = r.unstable;
  j["linearly_unstable"] = r.linearly_unstable;
  j["onset_threshold"] = s.onset_threshold;
  j["noise_amplitude"] = s.noise_amplitude;
  j["accumulation"] = s.accumulate_positive ? "positive" : "signed";
  j["onset_time_s"] = r.onset_time_s;
  j["wavelength_over_H"] = r.wavelength_over_H;
  j["growth_rate_max_per_s"] = r.growth_rate_max;
  j["growth_rate_max_time_s"] = r.t_growth_rate_max;
  j["wavelength_at_max_growth_over_H"] = r.wavelength_at_max_growth_over_H;
  j["base_volume_drift"] = r.base_volume_drift;
  j["n_cheb"] = static_cast<long long>(s.freeze.n_cheb);
  j["wall_time_s"] = wall;
  out.finish(j, false);
  make_stability_figures(dir.path());
  say(std::string("[stability] ") + (r.unstable ? "unstable" : "stable") +
      (r.onset_time_s ? fmt(": predicted onset t = %.4g s, lambda/H = %.4g", *r.onset_time_s, *r.wavelength_over_H) : "") +
      fmt("; max growth rate %.4g 1/s at t = %.4g s; wall %.3g s", r.growth_rate_max, r.t_growth_rate_max, wall));
  return r.interrupted ? kExitRunFailed : kExitOk;
}

}  // namespace granrt::continuum::stability
