// mu(I) and phi(I, c) fits (see rheology_fit.hpp).
#include "granrt/calibration/rheology_fit.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace granrt::calibration {

double MuOfIFit::mu(double I) const {
  const double mu_s = fit.value("mu_s"), mu_2 = fit.value("mu_2"), I_0 = fit.value("I_0");
  return mu_s + (mu_2 - mu_s) / (I_0 / I + 1.0);
}

MuOfIFit fit_mu_of_i(const std::vector<RheologyPoint>& points, const LeastSquaresOptions& opt) {
  const int n = static_cast<int>(points.size());
  Eigen::VectorXd I(n), y(n), s(n);
  for (int i = 0; i < n; ++i) {
    const auto& p = points[static_cast<size_t>(i)];
    if (!(p.I > 0) || !std::isfinite(p.I))
      throw FitRejected("fit 'mu(I)' rejected: inertial number " + std::to_string(p.I) + " at " + p.origin +
                        " is not > 0 (a layer that does not shear)");
    I[i] = p.I;
    y[i] = p.mu;
    s[i] = p.mu_err;
  }
  auto model = [&](const Eigen::VectorXd& q) -> Eigen::VectorXd {
    return (q[0] + (q[1] - q[0]) / (q[2] / I.array() + 1.0)).matrix();
  };
  MuOfIFit out;
  if (n > 0) {
    out.I_min = I.minCoeff();
    out.I_max = I.maxCoeff();
  }
  std::vector<Eigen::VectorXd> starts;
  if (n > 0) {
    const double lo = y.minCoeff(), hi = y.maxCoeff();
    for (double I0 : {0.5 * out.I_min, std::sqrt(out.I_min * out.I_max), 2.0 * out.I_max, 0.3})
      for (double f : {0.8, 0.95}) {
        Eigen::VectorXd p0(3);
        p0 << f * lo, hi + 0.2 * std::max(hi - lo, 0.05), std::max(I0, 1e-4);
        starts.push_back(p0);
      }
  }
  out.fit = weighted_least_squares_multistart("mu(I)", {"mu_s", "mu_2", "I_0"}, y, s, model, starts,
                                              {true, false, true}, opt);
  if (!(out.fit.value("mu_2") > out.fit.value("mu_s"))) {
    std::ostringstream os;
    os << "fit 'mu(I)' rejected: mu_2 = " << out.fit.value("mu_2") << " <= mu_s = " << out.fit.value("mu_s")
       << " (mu does not increase with I over I in [" << out.I_min << ", " << out.I_max << "])";
    throw FitRejected(os.str());
  }
  return out;
}

std::vector<PhiOfIGroup> fit_phi_of_i(const std::vector<RheologyPoint>& points, const LeastSquaresOptions& opt) {
  std::map<double, std::vector<const RheologyPoint*>> groups;
  for (const auto& p : points) groups[std::round(p.c_group * 1e6) / 1e6].push_back(&p);
  std::vector<PhiOfIGroup> out;
  for (const auto& [c, pts] : groups) {
    const int n = static_cast<int>(pts.size());
    Eigen::VectorXd I(n), y(n), s(n);
    for (int i = 0; i < n; ++i) {
      I[i] = pts[static_cast<size_t>(i)]->I;
      y[i] = pts[static_cast<size_t>(i)]->phi;
      s[i] = pts[static_cast<size_t>(i)]->phi_err;
    }
    std::ostringstream name;
    name << "phi(I) at c = " << c;
    PhiOfIGroup g;
    g.c_group = c;
    g.I_min = n ? I.minCoeff() : 0;
    g.I_max = n ? I.maxCoeff() : 0;
    auto model = [&](const Eigen::VectorXd& q) -> Eigen::VectorXd { return (q[0] + q[1] * I.array()).matrix(); };
    Eigen::VectorXd p0(2);
    p0 << (n ? y.mean() : 0.6), 0.0;
    g.fit = weighted_least_squares(name.str(), {"phi_0", "phi_1"}, y, s, model, p0, {}, opt);
    out.push_back(std::move(g));
  }
  return out;
}

}  // namespace granrt::calibration
