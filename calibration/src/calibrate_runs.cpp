// granrt calibrate RUN_DIR... (see calibrate_runs.hpp).
#include "granrt/calibration/calibrate_runs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <tuple>
#include <set>
#include <optional>
#include <sstream>

#include "granrt/atomic_file.hpp"
#include "granrt/calibration/packing_samples.hpp"
#include "granrt/errors.hpp"
#include "granrt/layer_phi_method.hpp"

namespace fs = std::filesystem;

namespace granrt::calibration {

namespace {

std::string range_text(const char* var, double lo, double hi, const std::string& unit = "") {
  std::ostringstream os;
  os.precision(4);
  os << var << " in [" << lo << ", " << hi << "]" << (unit.empty() ? "" : " " + unit);
  return os.str();
}

continuum::CalibrationEntry measured(const FitResult& f, const std::string& param, const std::string& fit_range,
                                     const std::string& provenance) {
  continuum::CalibrationEntry e;
  e.value = f.value(param);
  e.std_error = f.std_error(param);
  e.source = kDemCalibrationSource;
  e.provenance = provenance;
  std::ostringstream os;
  os.precision(4);
  os << fit_range << "; fit '" << f.what << "': n = " << f.n_points << ", chi2/dof = " << f.residual_variance
     << ", rms residual = " << f.rms_residual;
  e.fit_range = os.str();
  return e;
}

Json vec(const std::vector<double>& v) {
  Json a = Json::array();
  for (double x : v) a.push_back(Json(x));
  return a;
}

}  // namespace

std::set<std::string> parse_fit_list(const std::string& list) {
  std::set<std::string> out;
  std::stringstream ss(list);
  for (std::string item; std::getline(ss, item, ',');) {
    if (item != "rheology" && item != "packing" && item != "diffusion" && item != "segregation")
      throw InputError("granrt calibrate --fit: unknown closure '" + item +
                       "' (allowed: rheology, packing, diffusion, segregation)");
    out.insert(item);
  }
  if (out.empty()) throw InputError("granrt calibrate --fit: empty list (allowed: rheology, packing, diffusion, segregation)");
  return out;
}

CalibrationReport calibrate_runs(const std::vector<std::string>& dirs, const CalibrationOptions& opt) {
  if (dirs.empty()) throw InputError("granrt calibrate: no DEM run directory given");
  const bool do_rheology = opt.fit.count("rheology") > 0, do_diffusion = opt.fit.count("diffusion") > 0,
             do_segregation = opt.fit.count("segregation") > 0;
  // "packing" alone: phi(c, I) from the layer history (packing_samples.hpp), valid in unsteady
  // flows; with "rheology" the packing otherwise comes from the steady window with mu(I).
  const bool do_packing = do_rheology || opt.fit.count("packing") > 0, packing_from_history = opt.fit.count("packing") > 0;
  const bool every_closure = do_rheology && do_diffusion && do_segregation;
  if (!every_closure && opt.base.empty())
    throw InputError("granrt calibrate: --fit without every closure needs --base CALIBRATION for the others");
  // The calibration the closures not fitted here come from (and, without rheology, the mu(I) that
  // places the packing): read once, before any run.
  const std::optional<continuum::CalibrationFile> base =
      opt.base.empty() ? std::nullopt : std::optional<continuum::CalibrationFile>(continuum::load_calibration(opt.base));
  CalibrationReport rep;
  rep.fitted = opt.fit;
  SampleOptions sample_opt = opt.samples;
  if (!do_rheology) sample_opt.require_steady = false;  // only local samples are fitted
  // --from restricts every layer sample fitted here: the packing history and the layer drifts
  // (with --cells the drift comes from the snapshots, restricted there).
  if (!opt.segregation_from_cells) sample_opt.segregation_from_s = opt.from_s;
  std::vector<DemRunData> runs;
  for (const auto& d : dirs) {
    runs.push_back(load_dem_run(d));
    if (std::isfinite(opt.until_s)) {
      runs.back() = up_to(runs.back(), opt.until_s);
      std::ostringstream os;
      os << "run " << d << ": outputs at t <= " << opt.until_s << " s only (--until)";
      rep.notes.push_back(os.str());
    }
  }
  std::vector<double> large_diameters;
  for (const auto& r : runs)
    if (!r.single_species()) large_diameters.push_back(r.material.d_large());
  std::set<std::string> versions;
  for (const auto& r : runs) {
    double phase = 0.0;
    if (r.single_species())
      for (double dl : large_diameters)
        if (std::abs(r.material.d_small - dl) <= 1e-6 * dl) phase = 1.0;
    RunSamples s = extract_samples(r, phase, sample_opt);
    if (sample_opt.segregation_from_s > 0 && do_segregation && !r.single_species()) {
      std::ostringstream os;
      os << "run " << r.dir << ": layer segregation samples at t >= " << sample_opt.segregation_from_s << " s only (--from; "
         << s.segregation.size() << " samples)";
      rep.notes.push_back(os.str());
    }
    if (packing_from_history) {
      PackingSampleOptions po;
      po.from_s = opt.from_s;
      po.until_s = opt.until_s;
      s.packing = layer_packing_samples(r, phase, sample_opt, po);
      std::ostringstream os;
      os << "run " << r.dir << ": packing samples from the layer history in blocks of " << po.block_outputs
         << " outputs at t >= " << po.from_s << " s (" << s.packing.size() << " samples)";
      if (r.layers.phi_method.empty())
        os << "; WARNING: its data.h5 does not record how phi was binned (granrt before 2026-12-18 binned grains "
              "by centre, which alternates with the packing's layering)";
      else if (r.layers.phi_method != kLayerPhiMethodOverlap)
        throw InputError("DEM run '" + r.dir + "': /layers phi_method '" + r.layers.phi_method +
                         "' is not the overlap volumes the packing fit needs");
      rep.notes.push_back(os.str());
    }
    // The cells' window and core: those of the layer samples (used with --cells).
    CellSampleOptions co;
    co.from_s = opt.from_s;
    co.until_s = opt.until_s;
    co.base_margin = sample_opt.base_margin;
    co.surface_margin = sample_opt.surface_margin;
    co.c_min = sample_opt.c_min;
    co.normal_stress_pressure = sample_opt.normal_stress_pressure;
    if (opt.segregation_from_cells && do_segregation && !r.single_species()) {
      s.segregation = cell_drift_samples(r.dir, r.material, r.the_case.length_m("geometry.H"), co);
      if (s.segregation.empty())
        throw InputError("granrt calibrate --cells: run " + r.dir + " has no field snapshot with the per-cell species drift (w_large, w_small, n_large, n_small) and the stress between " +
                         std::to_string(opt.from_s) + " and " + std::to_string(opt.until_s) + " s");
      std::ostringstream os;
      os << "run " << r.dir << ": segregation samples from the per-cell species drift at " << opt.from_s << " <= t <= "
         << opt.until_s << " s (" << s.segregation.size() << " samples)";
      rep.notes.push_back(os.str());
    }
    // With --cells the diffusivities come from the per-cell displacement variance too: after the
    // onset the layer variance holds the rolls' spread of transverse velocity across x.
    if (opt.segregation_from_cells && do_diffusion && !r.single_species()) {
      const CellDiffusionSamples cd = cell_diffusion_samples(r.dir, r.material, r.the_case.length_m("geometry.H"), co);
      s.disp_x = cd.x;
      s.disp_z = cd.z;
      std::ostringstream os;
      os.precision(3);
      if (cd.z.empty())
        os << "run " << r.dir << ": no diffusion samples (no field snapshot with the per-cell variance Dz_*, Dx_* between "
           << opt.from_s << " and " << opt.until_s << " s)";
      else
        os << "run " << r.dir << ": diffusion samples from the per-cell displacement variance (" << cd.z.size()
           << " samples); the species' own D_z: large " << cd.Dz_large << ", small " << cd.Dz_small << " m^2/s; D_x: large "
           << cd.Dx_large << ", small " << cd.Dx_small << " m^2/s";
      rep.notes.push_back(os.str());
    }
    // A plane-shear cell has no gravity, so nothing drives the segregation laws of
    // model.md §4 (their w_s is gravity-driven percolation/buoyancy): its drifts are not used.
    if (r.the_case.str("dem.cell") == "shear") {
      if (!s.segregation.empty() && s.excluded_reason.empty())
        rep.notes.push_back("run " + r.dir + ": plane-shear cell (no gravity): rheology, packing and diffusion only");
      s.segregation.clear();
    }
    if (!s.excluded_reason.empty())
      rep.notes.push_back("run " + r.dir + ": " +
                          (s.segregation.empty() ? std::string("excluded from every fit")
                                                 : std::string("segregation samples only")) +
                          " (" + s.excluded_reason + ")");
    rep.provenance.run_dirs.push_back(repository_relative(r.dir));
    rep.provenance.case_names.push_back(r.the_case.name);
    rep.provenance.seeds.push_back(r.seed);
    rep.provenance.case_hashes.push_back(r.the_case.hash());
    rep.provenance.run_versions.push_back(r.granrt_version);
    versions.insert(r.granrt_version);
    // A transversely forced run measures the transverse viscosity only: its extra cross-slope
    // shear would bias the other fits (|gammadot|, kappa_x).
    if (const double A = r.the_case.real("dem.transverse_forcing"); A != 0) {
      if (!s.excluded_reason.empty()) {
        rep.runs.push_back(std::move(s));
        continue;  // an unsteady forced run: noted above, no viscosity samples
      }
      const auto v = viscosity_samples(r, s, A);
      rep.viscosity.insert(rep.viscosity.end(), v.begin(), v.end());
      rep.runs.push_back(std::move(s));
      continue;
    }
    rep.rheology.insert(rep.rheology.end(), s.rheology.begin(), s.rheology.end());
    rep.packing.insert(rep.packing.end(), s.packing.begin(), s.packing.end());
    rep.disp_x.insert(rep.disp_x.end(), s.disp_x.begin(), s.disp_x.end());
    rep.disp_z.insert(rep.disp_z.end(), s.disp_z.begin(), s.disp_z.end());
    rep.segregation.insert(rep.segregation.end(), s.segregation.begin(), s.segregation.end());
    rep.runs.push_back(std::move(s));
  }
  for (const auto& v : versions) rep.provenance.granrt_version += (rep.provenance.granrt_version.empty() ? "" : ", ") + v;
  rep.provenance.date = utc_now_iso8601();
  rep.provenance.name = opt.name;
  const std::string prov = rep.provenance.summary();

  // Fits: every rejection propagates (nothing is written).
  if (do_rheology) {
  rep.mu_of_i = fit_mu_of_i(rep.rheology, opt.lsq);
  try {
    rep.phi_of_i = fit_phi_of_i(rep.rheology, opt.lsq);
  } catch (const FitRejected& e) {
    rep.notes.push_back(std::string("phi(I, c) not reported: ") + e.what());
  }
  }
  if (do_packing) {
  rep.packing_fit = fit_packing(rep.packing, opt.lsq);
  {
    std::ostringstream os;
    os.precision(4);
    const double mu_ref = std::tan(opt.reference_slope_deg * std::numbers::pi / 180.0);
    // I_ref from the mu(I) the continuum will use: the one fitted here, else the base's.
    double ms = 0, m2 = 0, I0 = 0;
    if (do_rheology) {
      ms = rep.mu_of_i.fit.value("mu_s"), m2 = rep.mu_of_i.fit.value("mu_2"), I0 = rep.mu_of_i.fit.value("I_0");
    } else {
      ms = base->entries.at("rheology.mu_s").value, m2 = base->entries.at("rheology.mu_2").value,
      I0 = base->entries.at("rheology.I_0").value;
    }
    if (!rep.packing_fit.dilatancy) {
      rep.I_ref = rep.packing_fit.I_min;
      os << "single inertial number in the data";
    } else if (mu_ref > ms && mu_ref < m2) {
      rep.I_ref = I0 * (mu_ref - ms) / (m2 - mu_ref);
      os << "I(tan " << opt.reference_slope_deg << " deg) of the " << (do_rheology ? "fitted" : "base calibration's")
         << " mu(I)";
    } else {
      rep.I_ref = 0.0;
      os << "tan " << opt.reference_slope_deg << " deg outside (mu_s, mu_2): no steady flow there; phi at I -> 0";
      rep.notes.push_back("packing written at I -> 0: " + os.str());
    }
    rep.notes_I_ref = os.str();
  }
  }
  if (do_diffusion) {
    if (opt.segregation_from_cells && rep.disp_z.empty())
      throw InputError("granrt calibrate --cells: no run has field snapshots with the per-cell displacement variance "
                       "(Dz_large, Dz_small, Dx_large, Dx_small) in the window, so the diffusion cannot be measured in the "
                       "cells; fit the segregation alone (--fit segregation)");
    rep.kappa_x = fit_kappa("x", rep.disp_x, OffsetMode::automatic, opt.lsq);
    rep.kappa_z = fit_kappa("z", rep.disp_z, OffsetMode::automatic, opt.lsq);
    // The fitted kappa is one number; its c dependence in the data (a table, not a fit).
    for (const auto* set : {&rep.disp_x, &rep.disp_z}) {
      const auto bins = kappa_by_c(*set);
      if (bins.empty()) continue;
      std::ostringstream os;
      os.precision(3);
      os << "kappa_" << (set == &rep.disp_x ? "x" : "z") << " by c (pooled var / 2 gammadot tau d_bar^2):";
      for (const auto& b : bins) os << " " << b.c_lo << "-" << b.c_hi << ": " << b.kappa << ";";
      rep.notes.push_back(os.str());
    }
  }
  if (do_segregation && rep.segregation.empty())
    throw FitRejected("fit 'segregation' rejected: no segregation samples (the runs need both species, R_d or R_rho != 1, "
                      "and layers with " + std::to_string(sample_opt.c_min) + " < c < " +
                      std::to_string(1 - opt.samples.c_min) + ")");
  if (do_segregation) rep.segregation_fit = fit_segregation(rep.segregation, all_segregation_candidates(opt.collective_candidates, opt.column_si_candidates, opt.wall_candidates), opt.lsq);
  const int aicc_best = do_segregation ? rep.segregation_fit.best : -1;
  if (do_segregation && !opt.segregation_law.empty()) {
    auto& f = rep.segregation_fit;
    std::string labels;
    int found = -1;
    for (size_t i = 0; i < f.candidates.size(); ++i) {
      labels += (labels.empty() ? "" : ", ") + f.candidates[i].candidate.label();
      if (f.candidates[i].candidate.label() == opt.segregation_law) found = static_cast<int>(i);
    }
    if (found < 0) throw InputError("granrt calibrate: --law '" + opt.segregation_law + "' is not a candidate law (" + labels + ")");
    if (!f.candidates[static_cast<size_t>(found)].ok)
      throw FitRejected("--law '" + opt.segregation_law + "': " + f.candidates[static_cast<size_t>(found)].rejected);
    f.best = found;
  }

  // Results.
  CalibrationResults& res = rep.results;
  const auto& mf = rep.mu_of_i.fit;
  if (do_rheology) {
  const std::string I_range = range_text("I", rep.mu_of_i.I_min, rep.mu_of_i.I_max) + " (" +
                              std::to_string(mf.n_points) + " core layers)";
  for (const char* p : {"mu_s", "mu_2", "I_0"}) res.entries[std::string("rheology.") + p] = measured(mf, p, I_range, prov);
  }
  if (do_packing) {
    const PackingFit& pf = rep.packing_fit;
    std::ostringstream fr;
    fr.precision(4);
    fr << range_text("c", pf.c_min, pf.c_max) << ", " << range_text("I", pf.I_min, pf.I_max) << "; phi at I_ref = "
       << rep.I_ref << " (" << rep.notes_I_ref << ")";
    for (const char* p : {"phi_small", "phi_large", "mix_excess"}) {
      continuum::CalibrationEntry e = measured(pf.fit, p, fr.str(), prov);
      std::tie(e.value, e.std_error) = pf.coefficient(p, rep.I_ref);
      res.entries[std::string("packing.") + p] = e;
    }
  }
  if (do_diffusion)
  for (const KappaFit* k : {&rep.kappa_x, &rep.kappa_z}) {
    std::string fr = range_text("gammadot tau", k->min_strain, k->max_strain) + ", " +
                     std::to_string(k->distinct_lags) + " lag(s)" +
                     (k->fit.names.size() > 1 ? ", ballistic offset fitted" : "") + ", " +
                     std::to_string(k->dropped_ballistic) + " ballistic samples (gammadot tau < 1) dropped";
    res.entries["diffusion.kappa_" + k->direction] = measured(k->fit, "kappa", fr, prov);
  }
  if (do_segregation) {
  const auto& ch = rep.segregation_fit.chosen();
  res.segregation_law = continuum::to_string(ch.candidate.law);
  res.segregation_length = continuum::to_string(ch.candidate.length);
  res.pressure_weakening = ch.candidate.pressure_weakening;
  res.inertial_dependence = ch.candidate.inertial_dependence;
  res.weaken_size_only = ch.candidate.weaken_size_only;
  {
    double cl = 1, chh = 0, gl = 1e300, gh = 0, pl = 1e300, ph = 0;
    std::set<double> rr;
    for (const auto& a : rep.segregation) {
      cl = std::min(cl, a.c), chh = std::max(chh, a.c);
      gl = std::min(gl, a.gammadot), gh = std::max(gh, a.gammadot);
      pl = std::min(pl, a.p), ph = std::max(ph, a.p);
      rr.insert(a.material.density_ratio);
    }
    std::ostringstream fr;
    fr.precision(4);
    fr << range_text("c", cl, chh) << ", " << range_text("gammadot", gl, gh, "1/s") << ", "
       << range_text("p", pl, ph, "Pa") << ", R_rho in {";
    bool first = true;
    for (double r : rr) {
      fr << (first ? "" : ", ") << r;
      first = false;
    }
    fr << "}";
    for (const auto& n : ch.fit.names)
      res.entries[(n == "kappa_collective" ? "diffusion." : "segregation.") + n] = measured(ch.fit, n, fr.str(), prov);
    std::ostringstream ls;
    ls.precision(5);
    if (rep.segregation_fit.best == aicc_best)
      ls << "granrt DEM calibration: " << ch.candidate.label() << " has the smallest AICc of "
         << rep.segregation_fit.candidates.size() << " candidate laws";
    else
      ls << "granrt DEM calibration: " << ch.candidate.label() << " chosen by the user (--law), AICc "
         << ch.fit.aicc() << " against " << rep.segregation_fit.candidates[static_cast<size_t>(aicc_best)].fit.aicc()
         << " for the AICc choice " << rep.segregation_fit.candidates[static_cast<size_t>(aicc_best)].candidate.label();
    res.law_source = ls.str();
  }
  }
  // Closures not fitted here: copied from the base calibration, value, stderr and provenance.
  if (base && !every_closure) {
    const std::string from = "calibration '" + base->name + "' (" + repository_relative(base->path) + ", fnv1a " +
                             base->content_hash + ")";
    // diffusion.kappa_collective is fitted with the segregation law (segregation_fit.hpp): it
    // goes with the segregation entries, whichever of the two sections is refitted.
    auto copy = [&](const std::string& prefix) {
      for (const auto& [name, e] : base->entries)
        if ((name.rfind(prefix, 0) == 0 && name != "diffusion.kappa_collective") ||
            (prefix == "segregation." && name == "diffusion.kappa_collective")) {
          continuum::CalibrationEntry c = e;
          c.provenance = "from " + from + "; its provenance there";
          res.entries[name] = c;
        }
    };
    if (!do_rheology) copy("rheology.");
    if (!do_packing) copy("packing.");
    if (!do_diffusion) copy("diffusion.");
    if (!do_segregation) {
      copy("segregation.");
      res.segregation_law = base->settings.at("segregation.law");
      res.segregation_length = base->settings.at("segregation.length_scale");
      res.pressure_weakening = base->settings.at("segregation.pressure_weakening") == "true";
      res.inertial_dependence = base->settings.at("segregation.inertial_dependence") == "true";
      res.weaken_size_only = base->settings.at("segregation.pressure_weakens") == "size";
      res.law_source = "from " + from;
    }
    std::string kept;
    for (const char* c : {"rheology", "diffusion", "segregation"})
      if (!opt.fit.count(c))
        kept += std::string(kept.empty() ? "" : ", ") + c + (std::string(c) == "rheology" && !do_packing ? " (with packing)" : "");
    res.notes.push_back(kept + ": not fitted here; copied from " + from);
  }
  // Transverse viscosity: measured when forced runs were given, else the literature default.
  const continuum::CalibrationFile def = continuum::load_calibration("default");
  std::vector<const char*> from_default = {"viscosity.surface_layer"};
  if (!rep.viscosity.empty()) {
    rep.viscosity_fit = fit_viscosity_factor(rep.viscosity);
    const ViscosityFit& vf = *rep.viscosity_fit;
    continuum::CalibrationEntry e;
    e.value = vf.factor;
    e.std_error = vf.factor_err;
    e.units = "-";
    e.source = kDemCalibrationSource;
    e.provenance = prov;
    std::ostringstream os;
    os.precision(4);
    os << "transverse forcing: " << vf.n << " core layers, z in [" << vf.z_min << ", " << vf.z_max
       << "] m, eta_secant in [" << vf.eta_min << ", " << vf.eta_max << "] Pa s; chi2/dof = " << vf.chi2_dof;
    e.fit_range = os.str();
    res.entries["viscosity.factor"] = e;
  } else {
    from_default.push_back("viscosity.factor");
    res.notes.push_back("viscosity.factor: no transversely forced run (dem.transverse_forcing != 0) in the set; "
                        "the plain secant viscosity of default.toml is kept.");
  }
  for (const char* n : from_default) {
    continuum::CalibrationEntry e = def.entries.at(n);
    e.provenance = "not measured by granrt calibrate (" + e.provenance + "; from " + repository_relative(def.path) + ")";
    res.entries[n] = e;
  }
  res.viscosity_law = def.settings.at("viscosity.law");
  // Fit statistics.
  auto stat = [&](const FitResult& f) { return describe(f); };
  if (do_rheology) res.fit_statistics["mu_of_i"] = stat(mf);
  if (do_packing) {
    res.fit_statistics["packing"] = stat(rep.packing_fit.fit);
    std::ostringstream os;
    os.precision(4);
    os << rep.packing_fit.rho_star_rms_residual;
    res.fit_statistics["packing.rho_star_rms_residual"] = os.str();
  }
  if (do_diffusion) {
    res.fit_statistics["kappa_x"] = stat(rep.kappa_x.fit);
    res.fit_statistics["kappa_z"] = stat(rep.kappa_z.fit);
  }
  for (const auto& g : rep.phi_of_i) res.fit_statistics["phi_of_i." + g.fit.what.substr(g.fit.what.find("c = "))] = stat(g.fit);
  for (const auto& cf : rep.segregation_fit.candidates) {
    std::ostringstream os;
    os.precision(6);
    if (cf.ok)
      os << "AICc = " << cf.fit.aicc() << "; " << describe(cf.fit);
    else
      os << "rejected: " << cf.rejected;
    res.fit_statistics["segregation." + cf.candidate.label()] = os.str();
  }
  for (const auto& sc : rep.segregation_fit.sign_changes) {
    std::ostringstream os;
    os.precision(4);
    os << "law: " << (sc.predicted ? "w_s = 0 at c* = " + std::to_string(sc.c_star) + " +- " + std::to_string(sc.c_star_err)
                                   : std::string("no sign change in (0, 1)"))
       << "; data: "
       << (sc.measured ? "binned w_s changes sign at c = " + std::to_string(sc.c_measured)
                       : std::string("no sign change"));
    std::ostringstream key;
    key << "sign_change.R_d=" << sc.size_ratio << ",R_rho=" << sc.density_ratio;
    res.fit_statistics[key.str()] = os.str();
  }
  for (const auto& n : rep.notes) res.notes.push_back(n);
  return rep;
}

Json CalibrationReport::figures_json() const {
  Json j = Json::object();
  if (fitted.count("rheology")) {
    Json m = Json::object();
    std::vector<double> I, mu, err, cc, shear;
    for (const auto& p : rheology) {
      I.push_back(p.I);
      mu.push_back(p.mu);
      err.push_back(p.mu_err);
      cc.push_back(p.c);
      shear.push_back(p.shear_cell ? 1.0 : 0.0);
    }
    m["I"] = vec(I);
    m["mu"] = vec(mu);
    m["mu_err"] = vec(err);
    m["c"] = vec(cc);
    m["shear_cell"] = vec(shear);  // 1: plane-shear cell, 0: chute
    std::vector<double> ci, cm;
    const double lo = std::max(mu_of_i.I_min * 0.5, 1e-4), hi = mu_of_i.I_max * 1.5;
    for (int i = 0; i <= 100; ++i) {
      const double x = lo * std::pow(hi / lo, i / 100.0);
      ci.push_back(x);
      cm.push_back(mu_of_i.mu(x));
    }
    m["curve_I"] = vec(ci);
    m["curve_mu"] = vec(cm);
    m["label"] = describe(mu_of_i.fit);
    j["mu_of_i"] = m;
  }
  if (fitted.count("rheology") || fitted.count("packing")) {
    Json pk = Json::object();
    std::vector<double> c, phi, err, rs, rr;
    for (const auto& p : packing) {
      c.push_back(p.c);
      phi.push_back(p.phi);
      err.push_back(p.phi_err);
      rs.push_back(p.rho_star);
      rr.push_back(p.density_ratio);
    }
    pk["c"] = vec(c);
    pk["phi"] = vec(phi);
    pk["phi_err"] = vec(err);
    pk["rho_star"] = vec(rs);
    pk["density_ratio"] = vec(rr);
    std::vector<double> cc, cp;
    for (int i = 0; i <= 50; ++i) {
      cc.push_back(i / 50.0);
      cp.push_back(packing_fit.packing(I_ref).phi(i / 50.0));
    }
    pk["curve_c"] = vec(cc);
    pk["curve_phi"] = vec(cp);
    Json rsc = Json::array();  // one curve per density ratio (object keys would nest on the dot)
    std::set<double> ratios(rr.begin(), rr.end());
    for (double R : ratios) {
      std::vector<double> v;
      for (double x : cc) v.push_back(packing_fit.rho_star(x, R, I_ref));
      Json cur = Json::object();
      cur["density_ratio"] = Json(R);
      cur["rho_star"] = vec(v);
      rsc.push_back(cur);
    }
    pk["curve_rho_star"] = rsc;
    pk["label"] = describe(packing_fit.fit);
    pk["I_ref"] = Json(I_ref);
    std::vector<double> pi;
    for (const auto& p : packing) pi.push_back(p.I);
    pk["I"] = vec(pi);
    pk["phi_I"] = Json(packing_fit.dilatancy ? packing_fit.fit.value("phi_I") : 0.0);
    j["packing"] = pk;
  }
  if (fitted.count("diffusion"))
  for (const KappaFit* k : {&kappa_x, &kappa_z}) {
    const auto& ds = k->direction == "x" ? disp_x : disp_z;
    Json d = Json::object();
    std::vector<double> X, y, e;
    for (const auto& a : ds) {
      X.push_back(2 * std::abs(a.gammadot) * a.lag);
      const double v = a.variance / (a.d_bar * a.d_bar);
      y.push_back(v);
      e.push_back(v * std::sqrt(2.0 / a.dof));
    }
    d["X"] = vec(X);
    d["y"] = vec(y);
    d["y_err"] = vec(e);
    d["kappa"] = Json(k->fit.value("kappa"));
    d["b"] = Json(k->fit.names.size() > 1 ? k->fit.value("b") : 0.0);
    d["label"] = describe(k->fit);
    j["kappa_" + k->direction] = d;
  }
  if (fitted.count("segregation")) {
    Json s = Json::object();
    const auto& ch = segregation_fit.chosen();
    const continuum::SegregationVelocity sv = ch.closure();
    Json groups = Json::array();
    std::map<std::pair<double, double>, std::vector<const SegregationSample*>> by;
    for (const auto& a : segregation) by[{a.material.size_ratio, a.material.density_ratio}].push_back(&a);
    for (const auto& [key, list] : by) {
      Json g = Json::object();
      std::vector<double> c, S, e, pp;
      const auto& m = list.front()->material;
      for (const auto* a : list) {
        const double l = ch.candidate.length == continuum::SegregationLength::d_small ? m.d_small : m.d_bar(a->c);
        const double sc = (1 - a->c) * a->gammadot * l;
        c.push_back(a->c);
        S.push_back(ch.segregation_part(*a) / sc);  // less the fitted gradient term: the drift w_s explains
        e.push_back(a->w_err / sc);
        pp.push_back(a->p);
      }
      std::vector<double> sorted = pp;
      std::sort(sorted.begin(), sorted.end());
      const double p_med = sorted[sorted.size() / 2];
      std::vector<double> cc, cs;
      for (int i = 0; i <= 50; ++i) {
        const double x = i / 50.0;
        const double l = ch.candidate.length == continuum::SegregationLength::d_small ? m.d_small : m.d_bar(x);
        cc.push_back(x);
        cs.push_back(sv.w_s(x, 1.0, p_med, m) / l);  // S(c) x weakening at the median pressure
      }
      g["size_ratio"] = Json(key.first);
      g["density_ratio"] = Json(key.second);
      g["c"] = vec(c);
      g["S"] = vec(S);
      g["S_err"] = vec(e);
      g["curve_c"] = vec(cc);
      g["curve_S"] = vec(cs);
      g["p_median"] = Json(p_med);
      groups.push_back(g);
    }
    s["groups"] = groups;
    s["law"] = ch.candidate.label();
    s["label"] = describe(ch.fit);
    Json table = Json::array();
    for (const auto& cf : segregation_fit.candidates) {
      Json t = Json::object();
      t["law"] = cf.candidate.label();
      t["ok"] = Json(cf.ok);
      if (cf.ok) t["aicc"] = Json(std::isfinite(cf.fit.aicc()) ? cf.fit.aicc() : cf.fit.aic());
      t["detail"] = cf.ok ? describe(cf.fit) : cf.rejected;
      table.push_back(t);
    }
    s["candidates"] = table;
    j["segregation"] = s;
  }
  if (viscosity_fit) {  // transverse forcing: gammadot_x against X = tau_xz / eta_secant, slope 1 / factor
    Json v = Json::object();
    std::vector<double> z, X, gd, gd_err;
    for (const auto& a : viscosity_fit->samples) {
      z.push_back(a.z);
      X.push_back(a.tau_xz / a.eta_secant);
      gd.push_back(a.gammadot_x);
      gd_err.push_back(a.gammadot_x_err);
    }
    v["z"] = vec(z);
    v["X"] = vec(X);
    v["gammadot_x"] = vec(gd);
    v["gammadot_x_err"] = vec(gd_err);
    v["factor"] = viscosity_fit->factor;
    v["factor_err"] = viscosity_fit->factor_err;
    j["viscosity"] = v;
  }
  return j;
}

std::string CalibrationReport::text() const {
  std::ostringstream os;
  os << "calibration from " << runs.size() << " DEM run(s)\n";
  if (fitted.count("rheology")) {
    os << "  " << describe(mu_of_i.fit) << "\n    I range [" << mu_of_i.I_min << ", " << mu_of_i.I_max << "]\n";
    for (const auto& g : phi_of_i) os << "  " << describe(g.fit) << "\n";
  }
  if (fitted.count("rheology") || fitted.count("packing")) os << "  " << describe(packing_fit.fit) << "\n";
  if (fitted.count("diffusion")) os << "  " << describe(kappa_x.fit) << "\n  " << describe(kappa_z.fit) << "\n";
  if (fitted.count("segregation")) os << "  segregation laws (AICc, smaller is better):\n";
  for (size_t i = 0; i < segregation_fit.candidates.size(); ++i) {
    const auto& cf = segregation_fit.candidates[i];
    os << "    " << (static_cast<int>(i) == segregation_fit.best ? "* " : "  ") << cf.candidate.label() << ": ";
    if (cf.ok)
      os << "AICc " << cf.fit.aicc() << "  " << describe(cf.fit) << "\n";
    else
      os << cf.rejected << "\n";
  }
  if (viscosity_fit)
    os << "  viscosity factor (transverse forcing) = " << viscosity_fit->factor << " +- " << viscosity_fit->factor_err
       << " (" << viscosity_fit->n << " layers, chi2/dof " << viscosity_fit->chi2_dof << ")\n";
  for (const auto& n : notes) os << "  note: " << n << "\n";
  return os.str();
}

bool plot_calibration(const std::string& fig_dir) {
  std::string py = "/usr/bin/python3";
  if (!fs::exists(py)) py = "python3";
  std::string script = std::string(GRANRT_SOURCE_DIR) + "/scripts/plot_calibration.py";
  if (const char* s = std::getenv("GRANRT_CALIBRATION_PLOT_SCRIPT")) script = s;
  if (!fs::exists(script)) {
    std::cerr << "granrt calibrate: figures skipped: plotting script " << script << " not found\n";
    return false;
  }
  const std::string probe = py + " -c 'import matplotlib' >/dev/null 2>&1";
  if (std::system(probe.c_str()) != 0) {
    std::cerr << "granrt calibrate: figures skipped: " << py << " lacks matplotlib (install python3-matplotlib)\n";
    return false;
  }
  const std::string cmd = py + " '" + script + "' '" + fig_dir + "' > '" + fig_dir + "/plot.log' 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    std::cerr << "granrt calibrate: figures failed; see " << fig_dir << "/plot.log\n";
    return false;
  }
  return true;
}

int run_calibrate(const std::vector<std::string>& dirs, const std::string& out, bool force) {
  return run_calibrate(dirs, out, force, CalibrationOptions{});
}

int run_calibrate(const std::vector<std::string>& dirs, const std::string& out, bool force, CalibrationOptions opt) {
  if (out.empty()) throw InputError("granrt calibrate: --out FILE.toml is required");
  if (dirs.empty()) throw InputError("granrt calibrate: no DEM run directory given (granrt calibrate RUN_DIR... --out FILE)");
  std::error_code ec;
  if (fs::exists(out, ec) && !force)
    throw InputError("granrt calibrate: '" + out + "' exists (use --force to replace it)");
  opt.name = fs::path(out).stem().string();
  CalibrationReport rep = calibrate_runs(dirs, opt);
  write_calibration(out, rep.results, rep.provenance);
  std::cout << rep.text() << "wrote " << out << "\n";
  const fs::path fig = fs::path(out).parent_path() / (fs::path(out).stem().string() + "-figures");
  fs::create_directories(fig, ec);
  if (ec) throw RunError("granrt calibrate: cannot create " + fig.string() + ": " + ec.message());
  try {
    Json j = rep.figures_json();
    check_finite(j);
    write_file_atomic((fig / "fits.json").string(), json_text(j));
  } catch (const std::logic_error& e) {  // a non-finite plot value: the calibration itself is written and valid
    std::cerr << "granrt calibrate: figures skipped: " << e.what() << "\n";
    return 0;
  }
  if (plot_calibration(fig.string())) std::cout << "figures in " << fig.string() << "\n";
  return 0;
}

}  // namespace granrt::calibration
