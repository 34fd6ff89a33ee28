// Segregation-law fits and model selection (see segregation_fit.hpp).
#include "granrt/calibration/segregation_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "granrt/continuum/closures/calibration_file.hpp"

namespace granrt::calibration {

using continuum::SegregationLaw;
using continuum::SegregationLength;
using continuum::SegregationVelocity;

std::string SegregationCandidate::label() const {
  return std::string(continuum::to_string(law)) + "/" + continuum::to_string(length) +
         (pressure_weakening ? (weaken_size_only ? "/pressure_size" : "/pressure") : "") +
         (inertial_dependence ? "/inertial" : "") + (column_si ? (column_si_rho ? "/column_si_rho" : "/column_si") : "") + (wall ? "/wall" : "") +
         (collective ? "/collective" : "");
}

static std::vector<std::string> parameter_names(const SegregationCandidate& c) {
  std::vector<std::string> n = {"C_size", "C_dens"};
  if (c.law == SegregationLaw::duan) {
    n.push_back("C_size_c");
    n.push_back("C_dens_c");
  }
  if (c.law == SegregationLaw::asymmetric) {
    n.push_back("beta_size");
    n.push_back("beta_dens");
  }
  if (c.pressure_weakening) n.push_back("C_p");
  if (c.inertial_dependence) n.push_back("n_I");
  if (c.column_si) n.push_back("C_SI");
  if (c.column_si && c.column_si_rho) n.push_back("C_SI_rho");
  if (c.wall) {
    n.push_back("C_wall");
    n.push_back("l_wall");
  }
  if (c.collective) n.push_back("kappa_collective");  // last: the calibration file's diffusion section
  return n;
}

static double kappa_collective_of(const SegregationCandidate& c, const Eigen::VectorXd& q) {
  return c.collective ? q[q.size() - 1] : 0.0;
}

// The drift's gradient term, kappa_collective gammadot d_bar^2 dc/dz (1 - c) (closures/diffusivity.hpp).
static double gradient_drift(double kappa_c, const SegregationSample& a) {
  if (kappa_c == 0.0) return 0.0;
  const double d = a.material.d_bar(a.c);
  return kappa_c * a.gammadot * d * d * a.dc_dz * (1.0 - a.c);
}

static SegregationVelocity make_closure(const SegregationCandidate& c, const Eigen::VectorXd& q) {
  SegregationVelocity s;
  s.law = c.law;
  s.length = c.length;
  s.pressure_weakening = c.pressure_weakening;
  s.weaken_size_only = c.pressure_weakening && c.weaken_size_only;
  s.C_size = q[0];
  s.C_dens = q[1];
  int j = 2;
  if (c.law == SegregationLaw::duan) {
    s.C_size_c = q[j++];
    s.C_dens_c = q[j++];
  } else {
    s.C_size_c = s.C_dens_c = 0;
  }
  if (c.law == SegregationLaw::asymmetric) {
    s.beta_size = q[j++];
    s.beta_dens = q[j++];
  }
  s.C_p = c.pressure_weakening ? q[j++] : 1.0;
  s.inertial_dependence = c.inertial_dependence;
  s.n_I = c.inertial_dependence ? q[j++] : 0.0;
  s.C_SI = c.column_si ? q[j++] : 0.0;
  s.C_SI_rho = c.column_si && c.column_si_rho ? q[j++] : 0.0;
  if (c.wall) {
    s.C_wall = q[j++];
    s.l_wall = q[j++];
  }
  return s;
}

SegregationVelocity SegregationCandidateFit::closure() const { return make_closure(candidate, fit.values); }
double SegregationCandidateFit::kappa_collective() const { return kappa_collective_of(candidate, fit.values); }
double SegregationCandidateFit::segregation_part(const SegregationSample& a) const {
  const SegregationVelocity sv = closure();
  const double column = candidate.column_si ? sv.column_drift(a.column_si, a.material) * (1.0 - a.c) : 0.0;
  const double wall = candidate.wall ? sv.wall_drift(a.height_above_base, a.material) * (1.0 - a.c) : 0.0;
  return a.w_rel + gradient_drift(kappa_collective(), a) - column - wall;
}

std::vector<SegregationCandidate> all_segregation_candidates(bool with_collective, bool with_column_si, bool with_wall) {
  std::vector<SegregationCandidate> out;
  for (auto law : {SegregationLaw::fan, SegregationLaw::duan, SegregationLaw::asymmetric})
    for (int pw = 0; pw < 3; ++pw)  // none, both terms, size term only
      for (auto len : {SegregationLength::d_small, SegregationLength::d_bar})
        for (bool inertial : {false, true})
          for (int column = 0; column < 3; ++column)  // none, one strength, strength growing with ln R_rho
            for (bool collective : {false, true})
              for (bool wall : {false, true})
                if ((!collective || with_collective) && (column == 0 || with_column_si) && (!wall || with_wall))
                  out.push_back({law, len, pw > 0, inertial, pw == 2, collective, column > 0, column == 2, wall});
  return out;
}

SegregationFit fit_segregation(const std::vector<SegregationSample>& samples,
                               const std::vector<SegregationCandidate>& candidates, const LeastSquaresOptions& opt) {
  const int n = static_cast<int>(samples.size());
  Eigen::VectorXd y(n), s(n);
  bool any_size = false, any_dens = false, every_gradient = true, every_column_si = true, every_height = true;
  double p_min = 1e300, p_max = 0;
  std::vector<double> density_ratios;  // distinct, for the column term's density-ratio slope
  for (int i = 0; i < n; ++i) {
    const auto& a = samples[static_cast<size_t>(i)];
    y[i] = a.w_rel;
    s[i] = a.w_err;
    any_size = any_size || std::abs(std::log(a.material.size_ratio)) > 1e-12;
    any_dens = any_dens || std::abs(std::log(a.material.density_ratio)) > 1e-12;
    p_min = std::min(p_min, a.p);
    p_max = std::max(p_max, a.p);
    every_gradient = every_gradient && std::isfinite(a.dc_dz);
    every_column_si = every_column_si && std::isfinite(a.column_si);
    every_height = every_height && std::isfinite(a.height_above_base);
    const double r = a.material.density_ratio;
    if (std::none_of(density_ratios.begin(), density_ratios.end(), [r](double q) { return std::abs(q - r) < 1e-9 * r; }))
      density_ratios.push_back(r);
  }
  SegregationFit out;
  std::string reasons;
  for (const auto& cand : candidates) {
    SegregationCandidateFit cf;
    cf.candidate = cand;
    const auto names = parameter_names(cand);
    const std::string what = "segregation " + cand.label();
    bool cp_unbounded = false;  // the fitted C_p lies past its admissible maximum
    try {
      if (!any_size)
        throw FitRejected("fit '" + what + "' rejected: C_size needs runs with size ratio R_d != 1 (none given)");
      if (!any_dens)
        throw FitRejected("fit '" + what +
                          "' rejected: C_dens needs runs with density ratio R_rho != 1 (every sample has R_rho = 1)");
      if (cand.collective && !every_gradient)
        throw FitRejected("fit '" + what +
                          "' rejected: the gradient term needs dc/dz at every sample (the layer samples carry it, the "
                          "per-cell drift does not)");
      if (cand.column_si && !every_column_si)
        throw FitRejected("fit '" + what +
                          "' rejected: the column term needs the column's SI at every sample (a layer sample carries it "
                          "where the run's SI series covers its interval; the per-cell drift does not)");
      if (cand.column_si_rho && density_ratios.size() < 2)
        throw FitRejected("fit '" + what +
                          "' rejected: the column term's density-ratio slope C_SI_rho needs runs at two or more density "
                          "ratios (all samples have R_rho = " + std::to_string(density_ratios.empty() ? 1.0 : density_ratios[0]) + ")");
      if (cand.wall && !every_height)
        throw FitRejected("fit '" + what +
                          "' rejected: the wall term needs the height above the base at every sample (the layer samples "
                          "carry it, the per-cell drift does not)");
      auto model = [&](const Eigen::VectorXd& q) -> Eigen::VectorXd {
        const SegregationVelocity sv = make_closure(cand, q);
        const double kc = kappa_collective_of(cand, q);
        Eigen::VectorXd m(n);
        for (int i = 0; i < n; ++i) {
          const auto& a = samples[static_cast<size_t>(i)];
          const double column = cand.column_si ? sv.column_drift(a.column_si, a.material) : 0.0;
          const double wall = cand.wall ? sv.wall_drift(a.height_above_base, a.material) : 0.0;
          m[i] = (sv.w_s(a.c, a.gammadot, a.p, a.material) + column + wall) * (1.0 - a.c) - gradient_drift(kc, a);
        }
        return m;
      };
      // Start: literature coefficients; C_p at the geometric middle of the pressure range
      // in units of rho_p g d (weakening matters only if the data span p ~ p_ref).
      // Asymmetry exponents from 0 (fan) and from a convex start.
      std::vector<Eigen::VectorXd> starts;
      for (double cp : {0.3, 3.0, 30.0}) {
        for (double beta : {0.0, 2.0}) {
          Eigen::VectorXd p0(static_cast<int>(names.size()));
          p0[0] = 0.26;
          p0[1] = 0.081;
          int j = 2;
          if (cand.law == SegregationLaw::duan) {
            p0[j++] = 0.0;
            p0[j++] = 0.0;
          }
          if (cand.law == SegregationLaw::asymmetric) {
            p0[j++] = beta;
            p0[j++] = beta;
          }
          if (cand.pressure_weakening) p0[j++] = cp;
          if (cand.inertial_dependence) p0[j++] = 0.0;
          if (cand.column_si) p0[j++] = 0.0;
          if (cand.column_si && cand.column_si_rho) p0[j++] = 0.0;
          if (cand.wall) {
            p0[j++] = 0.0;  // C_wall
            p0[j++] = 1.0;  // l_wall, d_small
          }
          if (cand.collective) p0[j++] = 0.0;
          starts.push_back(p0);
          if (cand.law != SegregationLaw::asymmetric) break;
        }
        if (!cand.pressure_weakening) break;
      }
      std::vector<bool> positive(names.size(), false);
      for (size_t j = 0; j < names.size(); ++j) positive[j] = names[j] == "C_p" || names[j] == "l_wall";
      cf.fit = weighted_least_squares_multistart(what, names, y, s, model, starts, positive, opt);
      // A law whose coefficients the calibration file cannot hold is not a usable result.
      std::string outside;
      for (size_t j = 0; j < names.size(); ++j)
        for (const auto& spec : continuum::calibration_entry_specs())
          if (spec.name == "segregation." + names[j] || spec.name == "diffusion." + names[j]) {
            const double v = cf.fit.values[static_cast<int>(j)];
            const bool lo = spec.min_inclusive ? v >= spec.min : v > spec.min;
            const bool hi = spec.max_inclusive ? v <= spec.max : v < spec.max;
            if (!lo || !hi) {
              cp_unbounded = cp_unbounded || (names[j] == "C_p" && !hi);
              std::ostringstream os;
              os << (outside.empty() ? "" : ", ") << names[j] << " = " << v << " +- " << cf.fit.std_errors[static_cast<int>(j)]
                 << " not in " << (spec.min_inclusive ? "[" : "(") << spec.min << ", " << spec.max
                 << (spec.max_inclusive ? "]" : ")");
              outside += os.str();
            }
          }
      if (!outside.empty())
        throw FitRejected("fit '" + what + "' rejected: coefficients outside the calibration file's admissible range (" +
                          outside + ")");
      cf.ok = true;
    } catch (const FitRejected& e) {
      cf.rejected = e.what();
      // C_p running to infinity shows as a vanishing sensitivity or, when the iteration stops
      // earlier on the flat chi2, as a C_p past its admissible maximum: either way w_s does not feel p.
      if (cand.pressure_weakening &&
          (cp_unbounded || cf.rejected.find("parameter 'C_p' (zero sensitivity)") != std::string::npos))
        cf.rejected = "fit '" + what +
                      "' rejected: no pressure weakening in the data (C_p runs to infinity: w_s does not depend on p "
                      "over the pressure range covered)";
      reasons += std::string("\n  ") + e.what();
    }
    out.candidates.push_back(std::move(cf));
  }
  // Selection: smallest AICc; among the laws within kAiccSupport of it (not distinguishable
  // by the data, Burnham & Anderson 2002) the one with the fewest parameters.
  auto score = [](const FitResult& f) { return std::isfinite(f.aicc()) ? f.aicc() : f.aic(); };
  double best = 1e300;
  for (const auto& cf : out.candidates)
    if (cf.ok) best = std::min(best, score(cf.fit));
  if (best >= 1e300) throw FitRejected("segregation: every law was rejected:" + reasons);
  for (size_t i = 0; i < out.candidates.size(); ++i) {
    const auto& cf = out.candidates[i];
    if (!cf.ok || score(cf.fit) > best + kAiccSupport) continue;
    if (out.best < 0) {
      out.best = static_cast<int>(i);
      continue;
    }
    const auto& cur = out.candidates[static_cast<size_t>(out.best)].fit;
    if (cf.fit.n_parameters < cur.n_parameters ||
        (cf.fit.n_parameters == cur.n_parameters && score(cf.fit) < score(cur)))
      out.best = static_cast<int>(i);
  }

  // Sign changes per material.
  const auto& ch = out.chosen();
  std::map<std::pair<double, double>, std::vector<const SegregationSample*>> by_material;
  for (const auto& a : samples) by_material[{a.material.size_ratio, a.material.density_ratio}].push_back(&a);
  for (const auto& [key, list] : by_material) {
    SignChange sc;
    sc.size_ratio = key.first;
    sc.density_ratio = key.second;
    const continuum::Material& m = list.front()->material;
    // Predicted: the first root of S(c) in (0, 1) (the length scale and the weakening are
    // positive factors), by a scan and bisection; fan has none unless S = 0 identically.
    auto c_star_of = [&](const Eigen::VectorXd& q) {
      const SegregationVelocity sv = make_closure(ch.candidate, q);
      constexpr int scan = 200;
      double a = 0.0, fa = sv.S(a, m);
      for (int k = 1; k <= scan; ++k) {
        const double b = static_cast<double>(k) / scan, fb = sv.S(b, m);
        if ((fa < 0) != (fb < 0) && fa != 0.0) {
          double lo = a, hi = b, flo = fa;
          for (int it = 0; it < 60; ++it) {
            const double mid = 0.5 * (lo + hi), fm = sv.S(mid, m);
            if ((fm < 0) == (flo < 0)) lo = mid, flo = fm;
            else hi = mid;
          }
          return 0.5 * (lo + hi);
        }
        a = b, fa = fb;
      }
      return std::numeric_limits<double>::quiet_NaN();
    };
    const double cs = c_star_of(ch.fit.values);
    if (ch.candidate.law != SegregationLaw::fan && cs > 0.0 && cs < 1.0) {
      sc.predicted = true;
      sc.c_star = cs;
      Eigen::VectorXd g(ch.fit.values.size());
      for (int j = 0; j < g.size(); ++j) {
        const double h = 1e-6 * std::max(std::abs(ch.fit.values[j]), 1e-3);
        Eigen::VectorXd qp = ch.fit.values, qm = ch.fit.values;
        qp[j] += h;
        qm[j] -= h;
        g[j] = (c_star_of(qp) - c_star_of(qm)) / (2 * h);
      }
      sc.c_star_err = std::sqrt(std::max(0.0, g.dot(ch.fit.covariance * g)));
    }
    // Measured: weighted mean of w_s = w_rel / ((1 - c) gammadot l) in 10 bins of c.
    constexpr int nb = 10;
    std::vector<double> sw(nb, 0), sww(nb, 0);
    for (const auto* a : list) {
      const double l = ch.candidate.length == SegregationLength::d_small ? m.d_small : m.d_bar(a->c);
      const double scale = (1.0 - a->c) * a->gammadot * l;
      if (!(scale > 0)) continue;
      const int b = std::clamp(static_cast<int>(a->c * nb), 0, nb - 1);
      const double wgt = scale * scale / (a->w_err * a->w_err);
      sw[static_cast<size_t>(b)] += wgt;
      sww[static_cast<size_t>(b)] += wgt * ch.segregation_part(*a) / scale;
    }
    double prev_c = -1, prev_v = 0;
    for (int b = 0; b < nb && !sc.measured; ++b) {
      if (sw[static_cast<size_t>(b)] <= 0) continue;
      const double v = sww[static_cast<size_t>(b)] / sw[static_cast<size_t>(b)], cc = (b + 0.5) / nb;
      if (prev_c >= 0 && ((prev_v > 0) != (v > 0))) {
        sc.measured = true;
        sc.c_measured = prev_c + (cc - prev_c) * prev_v / (prev_v - v);
      }
      prev_c = cc;
      prev_v = v;
    }
    out.sign_changes.push_back(sc);
  }
  return out;
}

}  // namespace granrt::calibration
