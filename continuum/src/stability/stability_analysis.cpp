// Frozen-time stability of the evolving base column and the onset estimate (see stability_analysis.hpp).
#include "granrt/continuum/stability/stability_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "granrt/case.hpp"
#include "granrt/continuum/transport/initial_condition.hpp"
#include "granrt/continuum/stability/base_state.hpp"
#include "granrt/continuum/stability/column_model.hpp"
#include "granrt/errors.hpp"

namespace granrt::continuum::stability {

namespace {
StabilitySettings common_settings(const Case& c) {
  StabilitySettings s;
  s.dispersion.lambda_min_over_H = c.real("stability.lambda_min");
  s.dispersion.lambda_max_over_H = c.real("stability.lambda_max");
  s.dispersion.k_tolerance = c.real("stability.k_tolerance");
  s.dispersion.refine = true;
  s.freeze.cluster = c.flag("stability.cluster");
  s.t_end = c.real("run.t_end");
  s.noise_amplitude = c.str("stability.seed") == "grains"
                          ? grain_noise_mode_amplitude(c, load_calibration(c.str("continuum.calibration"))
                                                                .packing.phi(c.real("initial.large_fraction")))
                          : c.real("stability.noise_amplitude");
  s.onset_threshold = c.real("diagnostics.onset_threshold");
  s.accumulate_positive = c.str("stability.accumulation") == "positive";
  s.steady_tolerance = c.real("stability.steady_tolerance");
  s.onset_refine = static_cast<int>(c.integer("stability.onset_refine"));
  return s;
}
}  // namespace

StabilitySettings StabilitySettings::from_case(const Case& c) {
  StabilitySettings s = common_settings(c);
  s.freeze.n_cheb = static_cast<int>(c.integer("stability.n_cheb"));
  s.dispersion.n_k = static_cast<int>(c.integer("stability.n_k"));
  s.n_times = static_cast<int>(c.integer("stability.n_times"));
  s.base_nz = static_cast<int>(c.integer("stability.base_nz"));
  s.freeze.flow_nz = s.base_nz;
  return s;
}

StabilitySettings StabilitySettings::for_map(const Case& c) {
  StabilitySettings s = common_settings(c);
  s.freeze.n_cheb = static_cast<int>(c.integer("stability.map_n_cheb"));
  s.dispersion.n_k = static_cast<int>(c.integer("stability.map_n_k"));
  s.n_times = static_cast<int>(c.integer("stability.map_n_times"));
  s.base_nz = static_cast<int>(c.integer("stability.map_base_nz"));
  s.dispersion.k_tolerance = c.real("stability.map_k_tolerance");
  s.steady_tolerance = c.real("stability.map_steady_tolerance");
  s.freeze.flow_nz = s.base_nz;
  return s;
}

void StabilitySettings::validate() const {
  dispersion.validate();
  if (freeze.n_cheb < 8) throw InputError("stability.n_cheb = " + std::to_string(freeze.n_cheb) + ": at least 8");
  if (n_times < 1) throw InputError("stability.n_times must be >= 1");
  if (!(t_end > 0)) throw InputError("run.t_end must be > 0");
  if (!(noise_amplitude > 0)) throw InputError("stability.noise_amplitude must be > 0");
}

std::optional<double> onset_from_growth(const std::vector<double>& t, const std::vector<double>& sigma, double t_end,
                                        double target, bool positive_only, std::vector<double>* Gout) {
  const size_t n = t.size();
  auto sg = [&](size_t j) { return positive_only ? std::max(sigma[j], 0.0) : sigma[j]; };
  std::vector<double> G(n, 0.0);
  std::optional<double> onset;
  if (target <= 0) onset = t.front();
  if (n == 1) {
    if (!onset && sg(0) > 0 && target / sg(0) <= t_end) onset = target / sg(0);
  } else {
    for (size_t j = 0; j + 1 < n; ++j) {
      const double dt = t[j + 1] - t[j], sa = sg(j), sb = sg(j + 1);
      G[j + 1] = G[j] + 0.5 * (sa + sb) * dt;
      if (onset) continue;
      // G(t_j + tau) = G_j + sa tau + (sb - sa) tau^2 / (2 dt) = target, smallest tau in [0, dt].
      const double a = (sb - sa) / (2 * dt), b = sa, c = G[j] - target;
      std::vector<double> roots;
      if (std::abs(a) * dt < 1e-14 * (std::abs(b) + 1e-300)) {
        if (b != 0) roots.push_back(-c / b);
      } else {
        const double disc = b * b - 4 * a * c;
        if (disc >= 0) {
          const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
          if (q != 0) roots.push_back(c / q);
          roots.push_back(q / a);
        }
      }
      double best = 1e300;
      for (double r : roots)
        if (r >= -1e-12 * dt && r <= dt * (1 + 1e-12)) best = std::min(best, std::clamp(r, 0.0, dt));
      if (best < 1e300 && t[j] + best <= t_end) onset = t[j] + best;
    }
  }
  if (Gout) *Gout = G;
  return onset;
}

StabilityResult analyse_stability(const Case& c, const StabilitySettings& s, const AnalysisOptions& opt) {
  s.validate();
  const ColumnModel model = ColumnModel::from_case(c);
  BaseColumn column(c, model, s.base_nz);
  const double H = model.H, V0 = column.large_volume();
  std::vector<double> times;
  if (s.n_times == 1) times.push_back(0.0);
  for (int j = 0; s.n_times > 1 && j < s.n_times; ++j) times.push_back(s.t_end * j / (s.n_times - 1));

  StabilityResult r;
  for (int q = 0; q < opt.n_samples; ++q) r.z_samples.push_back(H * q / (opt.n_samples - 1));
  // The frozen-time analysis of the column's current state.
  auto analyse_now = [&](double t) {
    FrozenTimeResult f;
    f.t = t;
    f.si = column.segregation_index();
    const ColumnProfile prof = profile_from_cells(column.grid(), column.c());
    const FrozenProfiles fp = freeze_profiles(model, prof, f.t, s.freeze, &column.c());
    f.cheb_mapped = fp.grid.mapped();
    const PerturbationOperator op(fp);
    f.dispersion = dispersion(op, s.dispersion, H);
    if (opt.eigenfunctions) {
      f.mode = op.leading_mode(f.dispersion.k_max);
      const Eigen::MatrixXd I = fp.grid.interpolation(r.z_samples);
      auto put = [](const Eigen::VectorXd& v, std::vector<double>& out) { out.assign(v.data(), v.data() + v.size()); };
      put(I * fp.c, f.samples.c);
      put(I * fp.rho, f.samples.rho);
      put(I * fp.eta, f.samples.eta);
      put(I * fp.gammadot, f.samples.gammadot);
      put(I * f.mode->c_hat.real(), f.samples.c_re);
      put(I * f.mode->c_hat.imag(), f.samples.c_im);
      put(I * f.mode->psi_hat.real(), f.samples.psi_re);
      put(I * f.mode->psi_hat.imag(), f.samples.psi_im);
      put(I * f.mode->w_hat.real(), f.samples.w_re);
      put(I * f.mode->w_hat.imag(), f.samples.w_im);
    }
    return f;
  };
  std::vector<std::vector<double>> states;  // column state at each analysed frozen time
  std::vector<double> previous;
  for (size_t j = 0; j < times.size(); ++j) {
    column.advance(times[j]);
    // Steady base state (no cell moved by more than steady_tolerance since the last frozen time):
    // the frozen analysis would repeat itself to that accuracy, so the last result is reused and
    // the integration stops (most of the cost of a map point is this CFL-limited integration).
    double change = previous.empty() ? 1.0 : 0.0;
    for (size_t q = 0; q < previous.size(); ++q) change = std::max(change, std::abs(previous[q] - column.c()[q]));
    previous = column.c();
    if (change < s.steady_tolerance && !r.times.empty()) {
      for (size_t q = j; q < times.size(); ++q) {
        FrozenTimeResult f = r.times.back();
        f.t = times[q];
        r.times.push_back(std::move(f));
        states.push_back(column.c());
      }
      break;
    }
    r.times.push_back(analyse_now(times[j]));
    states.push_back(column.c());
    if (opt.on_time && !opt.on_time(j, times.size(), r.times.back())) {
      r.interrupted = true;
      break;
    }
  }
  r.base_volume_drift = V0 > 0 ? std::abs(column.large_volume() - V0) / V0 : 0.0;

  const double target = std::log(s.onset_threshold / s.noise_amplitude);
  const double t_stop = r.interrupted ? r.times.back().t : s.t_end;
  std::vector<double> tt, sg;
  auto onset_now = [&]() {
    tt.clear();
    sg.clear();
    for (const auto& f : r.times) {
      tt.push_back(f.t);
      sg.push_back(f.dispersion.sigma_max);
    }
    return onset_from_growth(tt, sg, t_stop, target, s.accumulate_positive, &r.accumulated);
  };
  r.onset_time_s = onset_now();
  // Refine the frozen-time interval that holds the onset: onset_refine extra frozen times,
  // integrated again from the stored state at its start (sigma_max and lambda_max can change
  // quickly while the layer forms; the map resolution has only a dozen frozen times).
  if (r.onset_time_s && s.onset_refine > 0 && !r.interrupted && tt.size() > 1) {
    size_t j = 0;
    while (j + 1 < tt.size() && tt[j + 1] < *r.onset_time_s) ++j;
    if (j + 1 < tt.size()) {
      const double ta = tt[j], tb = tt[j + 1];
      column.restart(ta, states[j]);
      std::vector<FrozenTimeResult> extra;
      for (int q = 1; q <= s.onset_refine; ++q) {
        const double t = ta + (tb - ta) * q / (s.onset_refine + 1);
        column.advance(t);
        extra.push_back(analyse_now(t));
      }
      r.times.insert(r.times.begin() + static_cast<std::ptrdiff_t>(j + 1), extra.begin(), extra.end());
      r.onset_time_s = onset_now();
    }
  }
  r.unstable = r.onset_time_s.has_value();
  size_t imax = 0;
  for (size_t j = 0; j < r.times.size(); ++j) {
    if (sg[j] > 0) r.linearly_unstable = true;
    if (sg[j] > sg[imax]) imax = j;
  }
  r.growth_rate_max = sg[imax];
  r.t_growth_rate_max = tt[imax];
  r.wavelength_at_max_growth_over_H = r.times[imax].dispersion.lambda_max_over_H;
  if (r.onset_time_s) {
    const double to = *r.onset_time_s;
    size_t j = 0;
    while (j + 1 < tt.size() && tt[j + 1] < to) ++j;
    if (j + 1 < tt.size()) {
      double w = (to - tt[j]) / (tt[j + 1] - tt[j]);
      // lambda_max of a decaying mode says nothing about the instability: use the growing end only.
      if (sg[j] <= 0) w = 1;
      if (sg[j + 1] <= 0) w = 0;
      r.wavelength_over_H = (1 - w) * r.times[j].dispersion.lambda_max_over_H + w * r.times[j + 1].dispersion.lambda_max_over_H;
    } else {
      r.wavelength_over_H = r.times[j].dispersion.lambda_max_over_H;
    }
  }
  return r;
}

}  // namespace granrt::continuum::stability
