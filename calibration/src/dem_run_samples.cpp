// DEM run directory -> calibration samples (see dem_run_samples.hpp).
#include "granrt/calibration/dem_run_samples.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "granrt/errors.hpp"
#include "granrt/h5_file.hpp"
#include "granrt/run_record.hpp"

namespace fs = std::filesystem;

namespace granrt::calibration {

bool DemRunData::single_species() const {
  return std::abs(material.size_ratio - 1.0) < 1e-12 && std::abs(material.density_ratio - 1.0) < 1e-12;
}

DemRunData load_dem_run(const std::string& dir) {
  RunRecord rec = load_run(dir);
  DemRunData r;
  r.dir = dir;
  if (rec.solver != "dem" && rec.solver != "lammps")
    throw InputError("run directory '" + dir + "': solver is '" + rec.solver +
                     "', the calibration needs DEM runs (granrt dem)");
  r.the_case = rec.the_case;
  r.material = continuum::Material::from_case(r.the_case);
  r.series = rec.series;
  if (!r.series.has("mean_downslope_speed"))
    throw InputError("run directory '" + dir + "': timeseries.csv has no column 'mean_downslope_speed'");
  const std::string h5 = (fs::path(dir) / "data.h5").string();
  r.layers = read_layer_history(h5);
  r.seed = r.the_case.integer("initial.seed");
  H5File f(h5, H5File::Mode::Read);
  try {
    r.granrt_version = f.read_string_attribute("/", "granrt_version");
  } catch (const std::exception&) {
    r.granrt_version = "unknown";
  }
  if (r.layers.n_out < 2) throw InputError("run directory '" + dir + "': /layers holds fewer than 2 outputs");
  return r;
}

DemRunData up_to(const DemRunData& run, double t_max) {
  DemRunData r = run;
  LayerHistory& L = r.layers;
  size_t n = 0;
  while (n < L.n_out && L.t[n] <= t_max * (1 + 1e-12)) ++n;
  if (n < 2) {
    std::ostringstream os;
    os << "run directory '" << run.dir << "': fewer than 2 layer outputs at t <= " << t_max << " s (--until)";
    throw InputError(os.str());
  }
  L.t.resize(n);
  L.interval.resize(n);
  for (auto& [name, v] : L.data) v.resize(n * L.n_layers);
  L.n_out = n;
  TimeSeries ts(run.series.columns());
  const auto t = run.series.column("t");
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i] <= t_max * (1 + 1e-12)) ts.add_row(run.series.row(i));
  r.series = ts;
  return r;
}

std::pair<double, double> block_mean(const std::vector<double>& v) {
  const size_t n = v.size();
  if (n == 0) return {0.0, 0.0};
  double m = 0;
  for (double x : v) m += x;
  m /= static_cast<double>(n);
  const size_t nb = std::min<size_t>(5, n);
  if (nb < 2) return {m, 0.0};
  std::vector<double> bm(nb, 0.0);
  for (size_t b = 0; b < nb; ++b) {
    const size_t i0 = b * n / nb, i1 = (b + 1) * n / nb;
    for (size_t i = i0; i < i1; ++i) bm[b] += v[i];
    bm[b] /= static_cast<double>(i1 - i0);
  }
  double s = 0;
  for (double x : bm) s += (x - m) * (x - m);
  return {m, std::sqrt(s / static_cast<double>(nb - 1) / static_cast<double>(nb))};
}

SteadyWindow find_steady_window(const DemRunData& run, const SampleOptions& opt) {
  SteadyWindow w;
  const auto& t = run.layers.t;
  const size_t n = t.size();
  const double t_cut = t.back() - opt.window_fraction * (t.back() - t.front());
  size_t k0 = n;
  while (k0 > 0 && t[k0 - 1] >= t_cut) --k0;
  k0 = std::min(k0, n >= static_cast<size_t>(opt.min_outputs) ? n - static_cast<size_t>(opt.min_outputs) : 0);
  k0 = std::max<size_t>(k0, 1);  // row 0 has no displacement interval
  w.k_begin = k0;
  w.k_end = n;
  w.t_begin = t[std::min(k0, n - 1)];
  w.t_end = t.back();
  std::ostringstream why;
  if (n - k0 < static_cast<size_t>(opt.min_outputs)) {
    why << n - std::min(k0, n) << " outputs in the averaging window (need " << opt.min_outputs << ")";
    w.reason = why.str();
    return w;
  }
  // Mean downslope speed of timeseries.csv at the window's times (same output times).
  const auto ts = run.series.column("t"), U = run.series.column("mean_downslope_speed");
  std::vector<double> tt, uu;
  for (size_t i = 0; i < ts.size(); ++i)
    if (ts[i] >= w.t_begin - 1e-12 && ts[i] <= w.t_end + 1e-12) {
      tt.push_back(ts[i]);
      uu.push_back(U[i]);
    }
  if (tt.size() < 2) {
    w.reason = "timeseries.csv has no rows in the averaging window";
    return w;
  }
  double mt = 0, mu = 0;
  for (size_t i = 0; i < tt.size(); ++i) {
    mt += tt[i];
    mu += uu[i];
  }
  mt /= static_cast<double>(tt.size());
  mu /= static_cast<double>(tt.size());
  double sxy = 0, sxx = 0;
  for (size_t i = 0; i < tt.size(); ++i) {
    sxy += (tt[i] - mt) * (uu[i] - mu);
    sxx += (tt[i] - mt) * (tt[i] - mt);
  }
  const double slope = sxx > 0 ? sxy / sxx : 0.0;
  w.mean_speed = mu;
  w.relative_drift = mu != 0 ? std::abs(slope) * (w.t_end - w.t_begin) / std::abs(mu) : 0.0;
  if (std::abs(mu) < opt.min_speed) {
    why << "the flow has stopped: mean downslope speed " << mu << " m/s over t in [" << w.t_begin << ", " << w.t_end
        << "] s (below " << opt.min_speed << " m/s)";
    w.reason = why.str();
    return w;
  }
  // A trend within the output-to-output fluctuations is not a drift: slow, intermittent flows
  // (plane shear at I ~ 0.01) fluctuate by ~20 % between outputs around a constant mean, and a
  // least-squares line through 10 such outputs changes by ~20 % across the window by chance
  // alone. Such a window is steady when the fitted trend is below 2 standard errors of the slope
  // (the block-mean standard errors of the samples then carry the fluctuation).
  const size_t nw = tt.size();
  double ss = 0;
  for (size_t i = 0; i < nw; ++i) ss += std::pow(uu[i] - mu - slope * (tt[i] - mt), 2);
  const double slope_se = nw > 2 && sxx > 0 ? std::sqrt(ss / static_cast<double>(nw - 2) / sxx) : 0.0;
  w.drift_significance = slope_se > 0 ? std::abs(slope) / slope_se : (slope != 0 ? 1e300 : 0.0);
  const bool within_noise = w.drift_significance < 2.0;
  if (opt.require_steady && w.relative_drift > opt.max_relative_drift && !within_noise) {
    why << "the flow never became steady: mean downslope speed " << (slope > 0 ? "grows" : "falls") << " by "
        << 100.0 * w.relative_drift << "% over the averaging window t in [" << w.t_begin << ", " << w.t_end
        << "] s (mean " << mu << " m/s; tolerance " << 100.0 * opt.max_relative_drift << "%, and the trend is "
        << w.drift_significance << " standard errors of its slope, above the 2 of a fluctuation); run longer "
        << "(run.t_end) or choose a slope where the flow is steady";
    w.reason = why.str();
    return w;
  }
  w.steady = true;
  return w;
}

double layer_inertial_number(const LayerHistory& L, size_t k, size_t j, bool normal_stress_pressure) {
  const double I = L.at("all/inertial_number", k, j);
  if (!normal_stress_pressure) return I;
  // I = gammadot d / sqrt(p / rho): the same grain scale, another pressure.
  const double szz = L.at("all/szz", k, j), p = L.at("all/p", k, j);
  return szz > 0 && p > 0 ? I * std::sqrt(p / szz) : 0.0;
}

CoreLayers core_layers(const DemRunData& run, size_t k0, size_t k1, const SampleOptions& opt) {
  const LayerHistory& L = run.layers;
  const continuum::Material& m = run.material;
  CoreLayers core;
  std::vector<double> phi_avg(L.n_layers);
  double phi_max = 0;
  for (size_t j = 0; j < L.n_layers; ++j) {
    std::vector<double> v;
    for (size_t k = k0; k < k1; ++k) v.push_back(L.at("all/phi", k, j));
    phi_avg[j] = block_mean(v).first;
    phi_max = std::max(phi_max, phi_avg[j]);
  }
  size_t top = 0;
  for (size_t j = 0; j < L.n_layers; ++j)
    if (phi_avg[j] >= 0.5 * phi_max) top = j;
  core.surface_z = L.z[top];
  core.z_lo = opt.base_margin * m.d_small;
  core.z_hi = core.surface_z - opt.surface_margin * m.d_large();
  for (size_t j = 0; j < L.n_layers; ++j)
    if (L.z[j] >= core.z_lo && L.z[j] <= core.z_hi) core.layers.push_back(j);
  return core;
}

RunSamples extract_samples(const DemRunData& run, double pure_phase_c, const SampleOptions& opt) {
  RunSamples s;
  s.window = find_steady_window(run, opt);
  if (!s.window.steady) {
    if (!opt.unsteady_segregation_only) throw InputError("DEM run '" + run.dir + "' rejected: " + s.window.reason);
    s.excluded_reason = s.window.reason;
    if (std::abs(s.window.mean_speed) < opt.min_speed) return s;  // stopped (or too few outputs): nothing local to measure
  }
  const bool local_only = !s.window.steady;
  const LayerHistory& L = run.layers;
  const continuum::Material& m = run.material;
  const size_t k0 = s.window.k_begin, k1 = s.window.k_end;
  auto series = [&](const std::string& gq, size_t j) {
    std::vector<double> v;
    for (size_t k = k0; k < k1; ++k) v.push_back(L.at(gq, k, j));
    return v;
  };
  const CoreLayers core = core_layers(run, k0, k1, opt);
  s.surface_z = core.surface_z;
  s.core_layers = core.layers;
  if (s.core_layers.empty()) {
    std::ostringstream os;
    os << "DEM run '" << run.dir << "' rejected: no core layer between " << core.z_lo << " m above the base and "
       << core.z_hi << " m (free surface at " << s.surface_z << " m): the flow is too thin for the margins";
    throw InputError(os.str());
  }
  const bool single = run.single_species();
  const double floor_rel = 1e-6;
  auto err = [&](double se, double mean) { return std::max({se, floor_rel * std::abs(mean), 1e-12}); };
  const double c_nominal = single ? pure_phase_c : run.the_case.real("initial.large_fraction");
  for (size_t j : s.core_layers) {
    if (local_only) break;  // rheology, packing and diffusion need the steady window
    const std::string origin = run.dir + " layer " + std::to_string(j);
    // mu and I with the pressure the continuum uses (SampleOptions::normal_stress_pressure).
    std::vector<double> I_series = series("all/inertial_number", j), mu_series = series("all/mu", j);
    if (opt.normal_stress_pressure)
      for (size_t k = k0, i = 0; k < k1; ++k, ++i) {
        const double szz = L.at("all/szz", k, j);
        mu_series[i] = szz > 0 ? L.at("all/tau", k, j) / szz : 0.0;
        I_series[i] = layer_inertial_number(L, k, j, true);
      }
    const auto [I, I_se] = block_mean(I_series);
    const auto [mu, mu_se] = block_mean(mu_series);
    const auto [phi, phi_se] = block_mean(series("all/phi", j));
    auto [c, c_se] = block_mean(series("all/c", j));
    if (single) c = pure_phase_c;
    (void)I_se;
    (void)c_se;
    if (!(mu > 0)) {
      std::ostringstream os;
      os << "DEM run '" << run.dir << "' rejected: mu = tau / " << (opt.normal_stress_pressure ? "sigma_zz" : "p") << " = " << mu
         << " <= 0 in core layer " << j
         << " (z = " << L.z[j] << " m): the shear stress must resist the downslope flow (tau = -syz > 0); "
         << "/layers written with the earlier sign convention of granrt dem? rerun the DEM case";
      throw InputError(os.str());
    }
    RheologyPoint rp;
    rp.I = I;
    rp.mu = mu;
    rp.mu_err = err(mu_se, mu);
    rp.phi = phi;
    rp.phi_err = err(phi_se, phi);
    rp.c = c;
    rp.c_group = c_nominal;
    rp.origin = origin;
    rp.shear_cell = run.the_case.str("dem.cell") == "shear";
    s.rheology.push_back(rp);
    PackingPoint pp;
    pp.c = c;
    pp.phi = phi;
    pp.phi_err = rp.phi_err;
    pp.I = I;
    const double ps = block_mean(series("small/phi", j)).first, pl = block_mean(series("large/phi", j)).first;
    pp.density_ratio = m.density_ratio;
    pp.rho_star = single ? 0.0 : m.bulk_density(ps, pl) / m.rho_small;  // single species: no reference density here
    pp.origin = origin;
    s.packing.push_back(pp);
    // Diffusion: one sample per steady output.
    const double gd = block_mean([&] {
                        auto v = series("all/shear_rate", j);
                        for (double& x : v) x = std::abs(x);
                        return v;
                      }()).first;
    const double d_bar = single ? m.d_small : m.d_bar(c);
    for (size_t k = k0; k < k1; ++k) {
      if (!(L.interval[k] > 0)) continue;
      for (int dir = 0; dir < 2; ++dir) {
        const std::string q = dir == 0 ? "x" : "z";
        // Each species about its own mean (the drift between them is segregation, not
        // spreading), pooled: var = sum_g n_g (msd_g - mean_g^2) / (n - groups).
        double ss = 0, n = 0;
        int groups = 0;
        for (const char* g : {"small/", "large/"}) {
          const double ng = L.at(std::string(g) + "count", k - 1, j);
          if (ng < 1) continue;
          const double mean = L.at(std::string(g) + "d" + q + "_mean", k, j);
          ss += ng * (L.at(std::string(g) + "msd_" + q, k, j) - mean * mean);
          n += ng;
          ++groups;
        }
        if (n - groups < 2) continue;
        const double var = ss / (n - groups);
        if (!(var > 0)) continue;
        DisplacementSample d;
        d.lag = L.interval[k];
        d.variance = var;
        d.dof = n - groups;
        d.gammadot = gd;
        d.d_bar = d_bar;
        d.c = single ? -1.0 : c;
        d.origin = origin + " output " + std::to_string(k);
        (dir == 0 ? s.disp_x : s.disp_z).push_back(d);
      }
    }
  }
  // Segregation: the whole run (the transient), core layers. The displacement variance of
  // a species in a layer is pooled over the run's outputs (it changes slowly; a
  // per-interval estimate from a handful of large grains would make the weights noisy
  // and bias the fit towards samples whose scatter came out low).
  if (!single) {
    std::map<std::pair<size_t, int>, double> pooled;  // (layer, species) -> variance
    for (size_t j : s.core_layers)
      for (int sp = 0; sp < 2; ++sp) {
        const std::string g = sp ? "large/" : "small/";
        double sum = 0, w = 0;
        for (size_t k = 1; k < L.n_out; ++k) {
          const double n = L.at(g + "count", k - 1, j);
          if (!(L.interval[k] > 0) || n < 2) continue;
          const double mean = L.at(g + "dz_mean", k, j);
          sum += (L.at(g + "msd_z", k, j) - mean * mean) * n;  // n/(n-1) unbiased, weight n - 1
          w += n - 1;
        }
        pooled[{j, sp}] = w > 0 ? std::max(sum / w, 0.0) : 0.0;
      }
    // The column's segregation index at each interval's middle (the column term of the law,
    // segregation_fit.hpp): the run's SI of timeseries.csv, which for laterally averaged layers
    // is the SI of their mean profile.
    std::vector<double> si_t, si_v;
    if (run.series.has("si")) {
      si_t = run.series.column("t");
      si_v = run.series.column("si");
    }
    auto column_si_at = [&](double t) {
      if (si_t.size() < 2 || t < si_t.front() - 1e-9 || t > si_t.back() + 1e-9) return std::nan("");
      const size_t b = static_cast<size_t>(std::lower_bound(si_t.begin(), si_t.end(), t) - si_t.begin());
      if (b == 0) return si_v.front();
      if (b >= si_t.size()) return si_v.back();
      const double f = (t - si_t[b - 1]) / (si_t[b] - si_t[b - 1]);
      return si_v[b - 1] + f * (si_v[b] - si_v[b - 1]);
    };
    // The height of a layer above the base in the continuum's coordinate: the flow depth H times
    // the fraction of the bed's solid volume below the layer's centre, at the interval's start
    // (the correspondence of diagnostics/solid_volume_map.hpp; the wall term of the law).
    const double H_flow = run.the_case.length_m("geometry.H");
    auto heights_above_base = [&](size_t k) {  // every layer's, at output k: one cumulative sum
      double total = 0;
      for (size_t i = 0; i < L.n_layers; ++i) total += L.at("all/phi", k, i);
      std::vector<double> zeta(L.n_layers, std::nan(""));
      double below = 0;
      for (size_t i = 0; i < L.n_layers; ++i) {
        const double phi = L.at("all/phi", k, i);
        if (total > 0) zeta[i] = H_flow * (below + 0.5 * phi) / total;
        below += phi;
      }
      return zeta;
    };
    for (size_t k = 1; k < L.n_out; ++k) {
      const double dt = L.interval[k];
      if (!(dt > 0) || L.t[k] < opt.segregation_from_s - 1e-9) continue;
      const double si_mid = column_si_at(L.t[k] - 0.5 * dt);
      const std::vector<double> zeta = heights_above_base(k - 1);
      for (size_t j : s.core_layers) {
        const double nl_ = L.at("large/count", k - 1, j), ns = L.at("small/count", k - 1, j);
        if (nl_ < 2 || ns < 2) continue;
        const double c = 0.5 * (L.at("all/c", k - 1, j) + L.at("all/c", k, j));
        if (!(c > opt.c_min && c < 1.0 - opt.c_min)) continue;
        const double ml = L.at("large/dz_mean", k, j), ms = L.at("small/dz_mean", k, j);
        const double vl = pooled[{j, 1}], vs = pooled[{j, 0}];
        SegregationSample a;
        a.c = c;
        a.gammadot = 0.5 * (std::abs(L.at("all/shear_rate", k - 1, j)) + std::abs(L.at("all/shear_rate", k, j)));
        const char* pq = opt.normal_stress_pressure ? "all/szz" : "all/p";
        a.p = 0.5 * (L.at(pq, k - 1, j) + L.at(pq, k, j));
        a.w_rel = (1.0 - c) * (ml - ms) / dt;
        a.w_err = (1.0 - c) * std::sqrt(vl / nl_ + vs / ns) / dt;
        // dc/dz by centred differences over the neighbouring layers at the interval's start (the
        // collective-diffusion term of the drift, segregation_fit.hpp). Not at its end: grains of
        // this layer that drift up raise c above and lower it below, so the end-state gradient
        // carries the very displacement noise it would be regressed against (a bias of the sign
        // of an uphill diffusivity, as large as the effect; docs/calibration.md §15).
        if (j > 0 && j + 1 < L.n_layers)
          a.dc_dz = (L.at("all/c", k - 1, j + 1) - L.at("all/c", k - 1, j - 1)) / (L.z[j + 1] - L.z[j - 1]);
        a.column_si = si_mid;
        a.height_above_base = zeta[j];
        if (!(a.w_err > 0) || !(a.gammadot > 0)) continue;
        a.material = m;
        a.origin = run.dir + " layer " + std::to_string(j) + " output " + std::to_string(k);
        s.segregation.push_back(a);
      }
    }
  }
  return s;
}

}  // namespace granrt::calibration
